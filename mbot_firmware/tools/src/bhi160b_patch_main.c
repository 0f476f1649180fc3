/* mbot-bhi160b-patch: the BHI160B RAM patch blob the firmware links (mbot_firmware/rp2040).
 *
 *   mbot-bhi160b-patch convert IN OUT.bin   IN: Bosch's patch as a C array (the stock MBot
 *                                           firmware's BHI160B_fw.h) or the raw image (.fw,
 *                                           recognised by its first bytes 2A 65); the header
 *                                           is checked (mbot_app/bhi160b_protocol.h) and the
 *                                           image written raw to OUT.bin, with a summary
 *   mbot-bhi160b-patch none OUT.bin         an empty blob: the firmware reports the BHI160B
 *                                           "not loaded (no patch in this build)"
 *   mbot-bhi160b-patch make-test OUT.bin PAYLOAD_BYTES SEED [--bad-crc]
 *                                           a made-up image for the PIL tests (never Bosch's)
 * Exit status 0 on success, 1 on a bad file, 2 on bad usage. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "file_io.h"
#include "mbot_app/bhi160b_protocol.h"
#include "mbot_tools/bhi160b_image.h"

#define MAX_PATCH_BYTES (256u * 1024u)

static int usage(void) {
  fprintf(stderr,
          "usage: mbot-bhi160b-patch convert IN(.h|.fw) OUT.bin\n"
          "       mbot-bhi160b-patch none OUT.bin\n"
          "       mbot-bhi160b-patch make-test OUT.bin PAYLOAD_BYTES SEED [--bad-crc]\n");
  return 2;
}

static int convert(const char *in_path, const char *out_path) {
  uint8_t *raw = NULL;
  size_t size = 0u;
  if (!mbot_read_file(in_path, &raw, &size)) return 1;
  uint8_t *image = raw;
  size_t len = size;
  uint8_t *parsed = NULL;
  const bool binary = size >= 2u && raw[0] == MBOT_BHI160B_PATCH_MAGIC0 && raw[1] == MBOT_BHI160B_PATCH_MAGIC1;
  if (!binary) {
    parsed = malloc(MAX_PATCH_BYTES);
    char error[160];
    if (parsed == NULL ||
        !mbot_c_array_parse((const char *)raw, size, parsed, MAX_PATCH_BYTES, &len, error, sizeof error)) {
      fprintf(stderr, "%s: not a BHI160B patch image nor a C array of one: %s\n", in_path,
              parsed == NULL ? "out of memory" : error);
      free(parsed);
      free(raw);
      return 1;
    }
    image = parsed;
  }
  mbot_bhi160b_patch_t patch;
  const mbot_bhi160b_patch_status_t st = mbot_bhi160b_patch_parse(image, len, &patch);
  int rc = 0;
  if (st != MBOT_BHI160B_PATCH_OK) {
    fprintf(stderr, "%s: BHI160B patch refused: %s (%zu bytes)\n", in_path, mbot_bhi160b_patch_status_str(st), len);
    rc = 1;
  } else if (!mbot_write_file(out_path, image, len)) {
    rc = 1;
  } else {
    printf("BHI160B patch %s (%s): %zu bytes, payload %zu, header CRC 0x%08lx, ROM %s\n", in_path,
           binary ? "raw image" : "C array", len, patch.payload_bytes, (unsigned long)patch.crc,
           patch.expected_rom == MBOT_BHI160B_ROM_DI03   ? "DI03 (BHI160B)"
           : patch.expected_rom == MBOT_BHI160B_ROM_DI01 ? "DI01 (BHI160)"
                                                         : "any");
  }
  free(parsed);
  free(raw);
  return rc;
}

int main(int argc, char **argv) {
  if (argc == 4 && strcmp(argv[1], "convert") == 0) return convert(argv[2], argv[3]);
  if (argc == 3 && strcmp(argv[1], "none") == 0) {
    return mbot_write_file(argv[2], (const uint8_t *)"", 0u) ? 0 : 1;
  }
  if ((argc == 5 || argc == 6) && strcmp(argv[1], "make-test") == 0) {
    const bool bad = argc == 6 && strcmp(argv[5], "--bad-crc") == 0;
    if (argc == 6 && !bad) return usage();
    char *end = NULL;
    const unsigned long payload = strtoul(argv[3], &end, 0);
    if (*end != '\0' || payload == 0u || payload % 4u != 0u || payload > MAX_PATCH_BYTES) {
      fprintf(stderr, "mbot-bhi160b-patch: PAYLOAD_BYTES must be a positive multiple of 4\n");
      return 2;
    }
    const unsigned long seed = strtoul(argv[4], &end, 0);
    if (*end != '\0') return usage();
    uint8_t *image = malloc(16u + payload);
    if (image == NULL) return 1;
    const bool ok =
        mbot_bhi160b_test_image(payload, (uint32_t)seed, bad, image) && mbot_write_file(argv[2], image, 16u + payload);
    free(image);
    return ok ? 0 : 1;
  }
  return usage();
}
