/* mbot-boot2-patch: turns the raw boot2 code into the 256-byte image the RP2040 bootrom accepts.
 *
 *   mbot-boot2-patch IN.bin OUT.bin    pad IN (at most 252 bytes) with zeros to 252 bytes and
 *                                      append the CRC-32/MPEG-2 of those 252 bytes
 * Exit status 0 on success, 1 if IN is too long or unreadable, 2 on bad usage. */
#include <stdio.h>
#include <stdlib.h>

#include "file_io.h"
#include "mbot_tools/boot2.h"

int main(int argc, char **argv) {
  if (argc != 3) {
    fprintf(stderr, "usage: mbot-boot2-patch IN.bin OUT.bin\n");
    return 2;
  }
  uint8_t *code = NULL;
  size_t size = 0u;
  if (!mbot_read_file(argv[1], &code, &size)) return 1;
  uint8_t image[MBOT_BOOT2_SIZE];
  const bool ok = mbot_boot2_patch(code, size, image);
  free(code);
  if (!ok) {
    fprintf(stderr, "%s: %zu bytes of boot2 code, at most %u fit\n", argv[1], size, (unsigned)MBOT_BOOT2_CODE_MAX);
    return 1;
  }
  return mbot_write_file(argv[2], image, sizeof image) ? 0 : 1;
}
