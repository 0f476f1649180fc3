/* mbot-uf2conv: firmware binary <-> UF2 for the RP2040 bootrom's drag-and-drop flashing.
 *
 *   mbot-uf2conv IN.bin OUT.uf2 [BASE]   convert (BASE default 0x10000000, the start of flash)
 *   mbot-uf2conv --check IN.uf2          verify every block rule of mbot_tools/uf2.h and print
 *                                        the block count, base address and payload size
 * Exit status 0 on success, 1 on a bad file, 2 on bad usage. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "file_io.h"
#include "mbot_tools/uf2.h"

static int usage(void) {
  fprintf(stderr, "usage: mbot-uf2conv IN.bin OUT.uf2 [BASE]\n       mbot-uf2conv --check IN.uf2\n");
  return 2;
}

static int check(const char *path) {
  uint8_t *uf2 = NULL;
  size_t size = 0u;
  if (!mbot_read_file(path, &uf2, &size)) return 1;
  const size_t cap = size / MBOT_UF2_BLOCK_SIZE * MBOT_UF2_PAYLOAD_SIZE + 1u;
  uint8_t *payload = malloc(cap);
  uint32_t base = 0u;
  size_t n = 0u;
  const mbot_uf2_status_t st =
      payload == NULL ? MBOT_UF2_NO_SPACE : mbot_uf2_decode(uf2, size, MBOT_UF2_FAMILY_RP2040, &base, payload, cap, &n);
  free(payload);
  free(uf2);
  if (st != MBOT_UF2_OK) {
    fprintf(stderr, "%s: %s\n", path, mbot_uf2_status_str(st));
    return 1;
  }
  printf("%s: %zu blocks, base 0x%08lx, %zu payload bytes, family 0x%08lx\n", path, n / MBOT_UF2_PAYLOAD_SIZE,
         (unsigned long)base, n, (unsigned long)MBOT_UF2_FAMILY_RP2040);
  return 0;
}

static int convert(const char *in_path, const char *out_path, const char *base_text) {
  char *end = NULL;
  const unsigned long base = strtoul(base_text, &end, 0);
  if (end == base_text || *end != '\0' || base > 0xFFFFFFFFul) {
    fprintf(stderr, "mbot-uf2conv: bad base address '%s'\n", base_text);
    return 2;
  }
  uint8_t *bin = NULL;
  size_t size = 0u;
  if (!mbot_read_file(in_path, &bin, &size)) return 1;
  const size_t cap = mbot_uf2_block_count(size) * MBOT_UF2_BLOCK_SIZE;
  uint8_t *uf2 = malloc(cap > 0u ? cap : 1u);
  size_t n = 0u;
  const mbot_uf2_status_t st = uf2 == NULL
                                   ? MBOT_UF2_NO_SPACE
                                   : mbot_uf2_encode(bin, size, (uint32_t)base, MBOT_UF2_FAMILY_RP2040, uf2, cap, &n);
  free(bin);
  int rc = 0;
  if (st != MBOT_UF2_OK) {
    fprintf(stderr, "%s: %s\n", in_path, mbot_uf2_status_str(st));
    rc = 1;
  } else if (!mbot_write_file(out_path, uf2, n)) {
    rc = 1;
  }
  free(uf2);
  return rc;
}

int main(int argc, char **argv) {
  if (argc == 3 && strcmp(argv[1], "--check") == 0) return check(argv[2]);
  if (argc == 3 || argc == 4) return convert(argv[1], argv[2], argc == 4 ? argv[3] : "0x10000000");
  return usage();
}
