/* UF2, the USB flashing format of the RP2040 bootrom's mass-storage mode (datasheet 2.8.4,
 * "USB Mass Storage Interface"; format by Microsoft, github.com/microsoft/uf2).
 *
 * A UF2 file is a sequence of independent 512-byte blocks, all fields little-endian:
 *   offset  0  magic start 0   0x0A324655 ("UF2\n")
 *   offset  4  magic start 1   0x9E5D5157
 *   offset  8  flags           0x00002000 = "family id present" (the only flag written here)
 *   offset 12  target address  flash address of this block's payload
 *   offset 16  payload size    256 (the RP2040 bootrom accepts only 256)
 *   offset 20  block number    0 .. count-1, in file order
 *   offset 24  block count     total blocks in the file
 *   offset 28  family id       0xE48BFF56 for the RP2040
 *   offset 32  payload         476 bytes, the first payload size of them used, rest zero
 *   offset 508 magic end       0x0AB16F30
 * The RP2040 bootrom needs each payload 256-byte aligned and in flash. */
#ifndef MBOT_TOOLS_UF2_H
#define MBOT_TOOLS_UF2_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define MBOT_UF2_BLOCK_SIZE 512u
#define MBOT_UF2_PAYLOAD_SIZE 256u
#define MBOT_UF2_DATA_FIELD_SIZE 476u
#define MBOT_UF2_MAGIC_START0 0x0A324655u
#define MBOT_UF2_MAGIC_START1 0x9E5D5157u
#define MBOT_UF2_MAGIC_END 0x0AB16F30u
#define MBOT_UF2_FLAG_FAMILY_ID 0x00002000u
#define MBOT_UF2_FAMILY_RP2040 0xE48BFF56u
#define MBOT_UF2_RP2040_FLASH_BASE 0x10000000u

typedef enum mbot_uf2_status {
  MBOT_UF2_OK = 0,
  MBOT_UF2_EMPTY = 1,         /* nothing to convert, or a file with no blocks */
  MBOT_UF2_NO_SPACE = 2,      /* output buffer too small */
  MBOT_UF2_BAD_ALIGNMENT = 3, /* base address not 256-byte aligned */
  MBOT_UF2_BAD_SIZE = 4,      /* file length not a multiple of 512 */
  MBOT_UF2_BAD_MAGIC = 5,
  MBOT_UF2_BAD_FAMILY = 6,    /* family flag missing or another family id */
  MBOT_UF2_BAD_PAYLOAD = 7,   /* payload size not 256 */
  MBOT_UF2_BAD_NUMBERING = 8, /* block numbers not 0..count-1 in order, or counts differ */
  MBOT_UF2_NOT_CONTIGUOUS = 9 /* target addresses not base + 256 * block number */
} mbot_uf2_status_t;

const char *mbot_uf2_status_str(mbot_uf2_status_t status);

/* Blocks needed for a binary of bin_size bytes: ceil(bin_size / 256). */
size_t mbot_uf2_block_count(size_t bin_size);

/* Converts bin[0..bin_size) to be flashed at base_addr into out (capacity out_cap bytes, at
 * least 512 * mbot_uf2_block_count(bin_size)); the last payload is padded with 0xFF (erased
 * flash). *out_size receives the bytes written. */
mbot_uf2_status_t mbot_uf2_encode(const uint8_t *bin, size_t bin_size, uint32_t base_addr, uint32_t family_id,
                                  uint8_t *out, size_t out_cap, size_t *out_size);

/* The fields of one block (header, as laid out above). */
typedef struct mbot_uf2_block {
  uint32_t flags;
  uint32_t target_addr;
  uint32_t payload_size;
  uint32_t block_no;
  uint32_t block_count;
  uint32_t family_id;
  const uint8_t *payload; /* points into the block */
} mbot_uf2_block_t;

/* Checks the three magic numbers and reads the header of block[0..512). */
mbot_uf2_status_t mbot_uf2_parse_block(const uint8_t *block, mbot_uf2_block_t *out);

/* Checks a whole file as this project writes it (every rule above: sizes, magics, family,
 * numbering, contiguous 256-byte payloads) and copies the payloads, in order, to out (capacity
 * out_cap). *base_addr receives block 0's target address and *out_size the payload bytes. */
mbot_uf2_status_t mbot_uf2_decode(const uint8_t *uf2, size_t uf2_size, uint32_t family_id, uint32_t *base_addr,
                                  uint8_t *out, size_t out_cap, size_t *out_size);

#ifdef __cplusplus
}
#endif

#endif
