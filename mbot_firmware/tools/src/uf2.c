#include "mbot_tools/uf2.h"

#include <string.h>

#include "mbot_app/bytes.h"

const char *mbot_uf2_status_str(mbot_uf2_status_t status) {
  switch (status) {
    case MBOT_UF2_OK: return "ok";
    case MBOT_UF2_EMPTY: return "empty input";
    case MBOT_UF2_NO_SPACE: return "output buffer too small";
    case MBOT_UF2_BAD_ALIGNMENT: return "base address not 256-byte aligned";
    case MBOT_UF2_BAD_SIZE: return "file size not a multiple of 512";
    case MBOT_UF2_BAD_MAGIC: return "bad magic number";
    case MBOT_UF2_BAD_FAMILY: return "missing or wrong family id";
    case MBOT_UF2_BAD_PAYLOAD: return "payload size not 256";
    case MBOT_UF2_BAD_NUMBERING: return "block numbers not 0..count-1 in order";
    case MBOT_UF2_NOT_CONTIGUOUS: return "target addresses not contiguous";
  }
  return "unknown";
}

size_t mbot_uf2_block_count(size_t bin_size) { return (bin_size + MBOT_UF2_PAYLOAD_SIZE - 1u) / MBOT_UF2_PAYLOAD_SIZE; }

mbot_uf2_status_t mbot_uf2_encode(const uint8_t *bin, size_t bin_size, uint32_t base_addr, uint32_t family_id,
                                  uint8_t *out, size_t out_cap, size_t *out_size) {
  *out_size = 0u;
  if (bin_size == 0u) return MBOT_UF2_EMPTY;
  if (base_addr % MBOT_UF2_PAYLOAD_SIZE != 0u) return MBOT_UF2_BAD_ALIGNMENT;
  const size_t count = mbot_uf2_block_count(bin_size);
  if (out_cap / MBOT_UF2_BLOCK_SIZE < count) return MBOT_UF2_NO_SPACE;
  for (size_t i = 0; i < count; ++i) {
    uint8_t *b = out + i * MBOT_UF2_BLOCK_SIZE;
    memset(b, 0, MBOT_UF2_BLOCK_SIZE);
    mbot_put_u32le(b + 0, MBOT_UF2_MAGIC_START0);
    mbot_put_u32le(b + 4, MBOT_UF2_MAGIC_START1);
    mbot_put_u32le(b + 8, MBOT_UF2_FLAG_FAMILY_ID);
    mbot_put_u32le(b + 12, base_addr + (uint32_t)(i * MBOT_UF2_PAYLOAD_SIZE));
    mbot_put_u32le(b + 16, MBOT_UF2_PAYLOAD_SIZE);
    mbot_put_u32le(b + 20, (uint32_t)i);
    mbot_put_u32le(b + 24, (uint32_t)count);
    mbot_put_u32le(b + 28, family_id);
    const size_t offset = i * MBOT_UF2_PAYLOAD_SIZE;
    const size_t n = (bin_size - offset < MBOT_UF2_PAYLOAD_SIZE) ? bin_size - offset : MBOT_UF2_PAYLOAD_SIZE;
    memset(b + 32, 0xFF, MBOT_UF2_PAYLOAD_SIZE);
    memcpy(b + 32, bin + offset, n);
    mbot_put_u32le(b + 508, MBOT_UF2_MAGIC_END);
  }
  *out_size = count * MBOT_UF2_BLOCK_SIZE;
  return MBOT_UF2_OK;
}

mbot_uf2_status_t mbot_uf2_parse_block(const uint8_t *block, mbot_uf2_block_t *out) {
  if (mbot_get_u32le(block + 0) != MBOT_UF2_MAGIC_START0 || mbot_get_u32le(block + 4) != MBOT_UF2_MAGIC_START1 ||
      mbot_get_u32le(block + 508) != MBOT_UF2_MAGIC_END) {
    return MBOT_UF2_BAD_MAGIC;
  }
  out->flags = mbot_get_u32le(block + 8);
  out->target_addr = mbot_get_u32le(block + 12);
  out->payload_size = mbot_get_u32le(block + 16);
  out->block_no = mbot_get_u32le(block + 20);
  out->block_count = mbot_get_u32le(block + 24);
  out->family_id = mbot_get_u32le(block + 28);
  out->payload = block + 32;
  return MBOT_UF2_OK;
}

mbot_uf2_status_t mbot_uf2_decode(const uint8_t *uf2, size_t uf2_size, uint32_t family_id, uint32_t *base_addr,
                                  uint8_t *out, size_t out_cap, size_t *out_size) {
  *out_size = 0u;
  if (uf2_size == 0u) return MBOT_UF2_EMPTY;
  if (uf2_size % MBOT_UF2_BLOCK_SIZE != 0u) return MBOT_UF2_BAD_SIZE;
  const size_t count = uf2_size / MBOT_UF2_BLOCK_SIZE;
  if (out_cap / MBOT_UF2_PAYLOAD_SIZE < count) return MBOT_UF2_NO_SPACE;
  uint32_t base = 0u;
  for (size_t i = 0; i < count; ++i) {
    mbot_uf2_block_t blk;
    const mbot_uf2_status_t st = mbot_uf2_parse_block(uf2 + i * MBOT_UF2_BLOCK_SIZE, &blk);
    if (st != MBOT_UF2_OK) return st;
    if ((blk.flags & MBOT_UF2_FLAG_FAMILY_ID) == 0u || blk.family_id != family_id) {
      return MBOT_UF2_BAD_FAMILY;
    }
    if (blk.payload_size != MBOT_UF2_PAYLOAD_SIZE) return MBOT_UF2_BAD_PAYLOAD;
    if (blk.block_no != i || blk.block_count != count) return MBOT_UF2_BAD_NUMBERING;
    if (i == 0u) {
      if (blk.target_addr % MBOT_UF2_PAYLOAD_SIZE != 0u) return MBOT_UF2_BAD_ALIGNMENT;
      base = blk.target_addr;
    } else if (blk.target_addr != base + (uint32_t)(i * MBOT_UF2_PAYLOAD_SIZE)) {
      return MBOT_UF2_NOT_CONTIGUOUS;
    }
    memcpy(out + i * MBOT_UF2_PAYLOAD_SIZE, blk.payload, MBOT_UF2_PAYLOAD_SIZE);
  }
  *base_addr = base;
  *out_size = count * MBOT_UF2_PAYLOAD_SIZE;
  return MBOT_UF2_OK;
}
