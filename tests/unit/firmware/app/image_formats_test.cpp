// The firmware image formats: CRC-32/MPEG-2, the boot2 CRC patch, and UF2 (structure checked
// field by field, and a round trip of an odd-sized binary).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <random>
#include <algorithm>
#include <string>
#include <vector>

#include "mbot_app/bytes.h"
#include "mbot_app/crc32.h"
#include "mbot_app/bhi160b_protocol.h"
#include "mbot_tools/bhi160b_image.h"
#include "mbot_tools/boot2.h"
#include "mbot_tools/uf2.h"

namespace {

// Reference CRC written from the parameters alone (bit at a time over the message as one
// polynomial), independent of the table-free implementation under test.
uint32_t reference_crc(const std::vector<uint8_t>& bytes) {
  uint32_t crc = 0xFFFFFFFFu;
  for (uint8_t b : bytes) {
    for (int bit = 7; bit >= 0; --bit) {
      const bool in = ((b >> bit) & 1u) != 0u;
      const bool top = (crc & 0x80000000u) != 0u;
      crc <<= 1;
      if (in != top) crc ^= 0x04C11DB7u;
    }
  }
  return crc;
}

std::vector<uint8_t> random_bytes(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<uint8_t> v(n);
  for (auto& b : v) b = static_cast<uint8_t>(rng());
  return v;
}

TEST(Crc32, MatchesTheCatalogueCheckValue) {
  const char* check = "123456789";
  EXPECT_EQ(mbot_crc32(reinterpret_cast<const uint8_t*>(check), 9), 0x0376E6E7u);
}

TEST(Crc32, EqualsTheReferenceAndComposesIncrementally) {
  for (uint32_t seed = 1; seed <= 20; ++seed) {
    const auto data = random_bytes(seed * 13, seed);
    const uint32_t whole = mbot_crc32(data.data(), data.size());
    EXPECT_EQ(whole, reference_crc(data));
    const size_t cut = data.size() / 3;
    const uint32_t first = mbot_crc32_update(MBOT_CRC32_INIT, data.data(), cut);
    EXPECT_EQ(mbot_crc32_update(first, data.data() + cut, data.size() - cut), whole);
  }
}

TEST(Boot2, PatchAppendsTheBootromCrcAndPadsWithZero) {
  const auto code = random_bytes(40, 7);
  uint8_t image[MBOT_BOOT2_SIZE];
  ASSERT_TRUE(mbot_boot2_patch(code.data(), code.size(), image));
  EXPECT_EQ(0, std::memcmp(image, code.data(), code.size()));
  for (size_t i = code.size(); i < MBOT_BOOT2_CODE_MAX; ++i) EXPECT_EQ(image[i], 0u) << i;
  const std::vector<uint8_t> first252(image, image + MBOT_BOOT2_CODE_MAX);
  EXPECT_EQ(mbot_get_u32le(image + MBOT_BOOT2_CODE_MAX), reference_crc(first252));
  EXPECT_TRUE(mbot_boot2_check(image));
}

TEST(Boot2, CheckFailsOnAnySingleBitFlipAndPatchRefusesOversizeCode) {
  const auto code = random_bytes(252, 9);
  uint8_t image[MBOT_BOOT2_SIZE];
  ASSERT_TRUE(mbot_boot2_patch(code.data(), code.size(), image));
  for (size_t bit = 0; bit < 8u * MBOT_BOOT2_SIZE; bit += 37) {
    uint8_t damaged[MBOT_BOOT2_SIZE];
    std::memcpy(damaged, image, sizeof damaged);
    damaged[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
    EXPECT_FALSE(mbot_boot2_check(damaged)) << "bit " << bit;
  }
  const auto too_long = random_bytes(253, 3);
  uint8_t untouched[MBOT_BOOT2_SIZE] = {0x5A};
  EXPECT_FALSE(mbot_boot2_patch(too_long.data(), too_long.size(), untouched));
  EXPECT_EQ(untouched[0], 0x5Au);
}

TEST(Uf2, EveryBlockHasTheRp2040Layout) {
  const auto bin = random_bytes(1000, 11);  // 4 blocks, the last one partly used
  const size_t count = mbot_uf2_block_count(bin.size());
  ASSERT_EQ(count, 4u);
  std::vector<uint8_t> uf2(count * MBOT_UF2_BLOCK_SIZE);
  size_t n = 0;
  ASSERT_EQ(mbot_uf2_encode(bin.data(), bin.size(), MBOT_UF2_RP2040_FLASH_BASE, MBOT_UF2_FAMILY_RP2040, uf2.data(),
                            uf2.size(), &n),
            MBOT_UF2_OK);
  ASSERT_EQ(n, uf2.size());
  for (size_t i = 0; i < count; ++i) {
    const uint8_t* b = uf2.data() + i * MBOT_UF2_BLOCK_SIZE;
    EXPECT_EQ(mbot_get_u32le(b + 0), 0x0A324655u);
    EXPECT_EQ(mbot_get_u32le(b + 4), 0x9E5D5157u);
    EXPECT_EQ(mbot_get_u32le(b + 8), 0x00002000u);  // family id present, nothing else
    EXPECT_EQ(mbot_get_u32le(b + 12), 0x10000000u + 256u * i);
    EXPECT_EQ(mbot_get_u32le(b + 16), 256u);
    EXPECT_EQ(mbot_get_u32le(b + 20), i);
    EXPECT_EQ(mbot_get_u32le(b + 24), count);
    EXPECT_EQ(mbot_get_u32le(b + 28), 0xE48BFF56u);
    EXPECT_EQ(mbot_get_u32le(b + 508), 0x0AB16F30u);
    for (size_t k = 32 + 256; k < 508; ++k) EXPECT_EQ(b[k], 0u) << "unused data byte " << k;
    const size_t used = std::min<size_t>(256, bin.size() - i * 256);
    EXPECT_EQ(0, std::memcmp(b + 32, bin.data() + i * 256, used));
    for (size_t k = used; k < 256; ++k) EXPECT_EQ(b[32 + k], 0xFFu) << "padding " << k;
  }
}

TEST(Uf2, RoundTripsABinary) {
  const auto bin = random_bytes(34567, 5);
  std::vector<uint8_t> uf2(mbot_uf2_block_count(bin.size()) * MBOT_UF2_BLOCK_SIZE);
  size_t n = 0;
  ASSERT_EQ(mbot_uf2_encode(bin.data(), bin.size(), MBOT_UF2_RP2040_FLASH_BASE, MBOT_UF2_FAMILY_RP2040, uf2.data(),
                            uf2.size(), &n),
            MBOT_UF2_OK);
  std::vector<uint8_t> back(uf2.size() / 2);
  uint32_t base = 0;
  size_t got = 0;
  ASSERT_EQ(mbot_uf2_decode(uf2.data(), n, MBOT_UF2_FAMILY_RP2040, &base, back.data(), back.size(), &got), MBOT_UF2_OK);
  EXPECT_EQ(base, MBOT_UF2_RP2040_FLASH_BASE);
  ASSERT_GE(got, bin.size());
  EXPECT_EQ(0, std::memcmp(back.data(), bin.data(), bin.size()));
}

TEST(Uf2, DecodeRejectsEachBrokenRule) {
  const auto bin = random_bytes(600, 2);
  std::vector<uint8_t> good(3 * MBOT_UF2_BLOCK_SIZE);
  size_t n = 0;
  ASSERT_EQ(mbot_uf2_encode(bin.data(), bin.size(), MBOT_UF2_RP2040_FLASH_BASE, MBOT_UF2_FAMILY_RP2040, good.data(),
                            good.size(), &n),
            MBOT_UF2_OK);
  std::vector<uint8_t> out(1024);
  uint32_t base = 0;
  size_t got = 0;
  auto decode = [&](std::vector<uint8_t> f) {
    return mbot_uf2_decode(f.data(), f.size(), MBOT_UF2_FAMILY_RP2040, &base, out.data(), out.size(), &got);
  };
  auto with_word = [&](size_t block, size_t offset, uint32_t v) {
    auto f = good;
    mbot_put_u32le(f.data() + block * 512 + offset, v);
    return f;
  };
  EXPECT_EQ(decode(with_word(1, 0, 0)), MBOT_UF2_BAD_MAGIC);
  EXPECT_EQ(decode(with_word(2, 508, 0)), MBOT_UF2_BAD_MAGIC);
  EXPECT_EQ(decode(with_word(0, 28, 0x12345678u)), MBOT_UF2_BAD_FAMILY);
  EXPECT_EQ(decode(with_word(0, 8, 0)), MBOT_UF2_BAD_FAMILY);
  EXPECT_EQ(decode(with_word(1, 16, 476)), MBOT_UF2_BAD_PAYLOAD);
  EXPECT_EQ(decode(with_word(2, 20, 1)), MBOT_UF2_BAD_NUMBERING);
  EXPECT_EQ(decode(with_word(1, 24, 4)), MBOT_UF2_BAD_NUMBERING);
  EXPECT_EQ(decode(with_word(2, 12, 0x10001000u)), MBOT_UF2_NOT_CONTIGUOUS);
  auto truncated = good;
  truncated.pop_back();
  EXPECT_EQ(decode(truncated), MBOT_UF2_BAD_SIZE);
  uint8_t small[512];
  EXPECT_EQ(mbot_uf2_encode(bin.data(), bin.size(), 0x10000080u, MBOT_UF2_FAMILY_RP2040, small, sizeof small, &n),
            MBOT_UF2_BAD_ALIGNMENT);
  EXPECT_EQ(mbot_uf2_encode(bin.data(), bin.size(), MBOT_UF2_RP2040_FLASH_BASE, MBOT_UF2_FAMILY_RP2040, small,
                            sizeof small, &n),
            MBOT_UF2_NO_SPACE);
}

TEST(CArray, ReadsBoschStyleArraysWithCommentsAndSuffixes) {
  const std::string text =
      "/* BHI160B firmware */\n#include <stdint.h>\n"
      "const uint8_t bhy1_fw[] __attribute__((aligned(4))) = { // the image\n"
      "  0x2a, 0x65, /* magic */ 0X00,\n  255u, 7, 010,\n};\n";
  uint8_t out[16];
  size_t n = 0;
  char err[128];
  ASSERT_TRUE(mbot_c_array_parse(text.data(), text.size(), out, sizeof out, &n, err, sizeof err)) << err;
  const std::vector<uint8_t> want = {0x2a, 0x65, 0x00, 255, 7, 8};
  EXPECT_EQ(std::vector<uint8_t>(out, out + n), want);
}

TEST(CArray, NamesTheLineOfEachError) {
  const struct {
    std::string text;
    std::string message;
  } cases[] = {
      {"int a;\n", "line 2: no '{'"},
      {"x = {\n 1,\n 256 };", "line 3: value above 255"},
      {"x = {\n 1 2 };", "line 2: expected ',' or '}'"},
      {"x = {\n 1,\n zz };", "line 3: expected a byte value"},
      {"x = { 1, /* open\n", "line 1: unterminated comment"},
      {"x = { 1, 2", "line 1: end of file before '}'"},
  };
  for (const auto& c : cases) {
    uint8_t out[8];
    size_t n = 0;
    char err[128] = "";
    EXPECT_FALSE(mbot_c_array_parse(c.text.data(), c.text.size(), out, sizeof out, &n, err, sizeof err));
    EXPECT_EQ(std::string(err).rfind(c.message, 0), 0u) << err;
  }
  uint8_t small[2];
  size_t n = 0;
  char err[128];
  EXPECT_FALSE(mbot_c_array_parse("{1,2,3}", 7, small, sizeof small, &n, err, sizeof err));
}

TEST(Bhi160bTestImage, HasAValidHeaderAndTheModelsCrc) {
  const uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(mbot_crc32_zlib(check, sizeof check), 0xCBF43926u);  // the catalogue check value
  std::vector<uint8_t> img(16 + 400), bad(16 + 400);
  ASSERT_TRUE(mbot_bhi160b_test_image(400, 7, false, img.data()));
  ASSERT_TRUE(mbot_bhi160b_test_image(400, 7, true, bad.data()));
  mbot_bhi160b_patch_t p;
  ASSERT_EQ(mbot_bhi160b_patch_parse(img.data(), img.size(), &p), MBOT_BHI160B_PATCH_OK);
  EXPECT_EQ(p.expected_rom, MBOT_BHI160B_ROM_DI03);
  EXPECT_EQ(p.crc, mbot_crc32_zlib(img.data() + 16, 400));
  ASSERT_EQ(mbot_bhi160b_patch_parse(bad.data(), bad.size(), &p), MBOT_BHI160B_PATCH_OK);
  EXPECT_NE(p.crc, mbot_crc32_zlib(bad.data() + 16, 400));
  EXPECT_TRUE(std::equal(img.begin() + 16, img.end(), bad.begin() + 16));  // same content
  EXPECT_FALSE(mbot_bhi160b_test_image(401, 7, false, img.data()));
}

}  // namespace
