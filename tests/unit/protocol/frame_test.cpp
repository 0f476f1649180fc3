// Frame encoding: the exact bytes of the public MBot frame format, with the length and topic
// split into bytes correctly where the public encoder's `x % 255` breaks (255 and up).
#include "mbot_protocol/frame.h"

#include <gtest/gtest.h>

#include "mbot_protocol/parser.h"
#include "protocol_test_support.hpp"

namespace {

using mbot_test::Bytes;

TEST(FrameChecksum, Is255MinusTheSumModulo256) {
  EXPECT_EQ(mbot_frame_checksum(nullptr, 0), 255);
  const Bytes a = {1, 2, 3};
  EXPECT_EQ(mbot_frame_checksum(a.data(), a.size()), 249);
  const Bytes wraps = {0xFF, 0x01};  // sum 256 -> 0
  EXPECT_EQ(mbot_frame_checksum(wraps.data(), wraps.size()), 255);
  const Bytes all = {0xFF, 0x00};
  EXPECT_EQ(mbot_frame_checksum(all.data(), all.size()), 0);
}

TEST(FrameEncode, WritesThePublicLayout) {
  const Bytes payload = {0x10, 0x20, 0x30};
  const Bytes frame = mbot_test::make_frame(210, payload);
  // sync, len 3 (lo, hi), 255 - 3, topic 210 (lo, hi), payload, 255 - (210 + 0x60) % 256
  const Bytes expected = {0xFF, 0xFE, 0x03, 0x00, 252, 210, 0x00, 0x10, 0x20, 0x30, 205};
  EXPECT_EQ(frame, expected);
}

// The public encoder computes the low byte as x % 255: 255 -> 0x00, 256 -> 0x01, 511 -> 0x01.
// The right split is x & 0xFF, x >> 8.
struct SplitCase {
  uint16_t value;
  uint8_t lo;
  uint8_t hi;
  uint8_t length_checksum;
};

class ByteSplit : public ::testing::TestWithParam<SplitCase> {};

TEST_P(ByteSplit, LengthAndTopicAreSplitAsAndAndShift) {
  const SplitCase c = GetParam();
  ASSERT_NE(c.value % 255, c.lo) << "this case is one the public encoder gets wrong";
  Bytes payload(c.value);
  for (size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<uint8_t>(i * 7 + 1);
  const Bytes frame = mbot_test::make_frame(c.value, payload);
  ASSERT_EQ(frame.size(), payload.size() + MBOT_FRAME_OVERHEAD_BYTES);
  EXPECT_EQ(frame[2], c.lo);
  EXPECT_EQ(frame[3], c.hi);
  EXPECT_EQ(frame[4], c.length_checksum);
  EXPECT_EQ(frame[5], c.lo);
  EXPECT_EQ(frame[6], c.hi);

  // And the parser reads the same numbers back.
  mbot_parser_t parser;
  mbot_parser_init(&parser);
  const auto frames = mbot_test::feed_all(parser, frame);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].topic, c.value);
  EXPECT_EQ(frames[0].payload, payload);
  EXPECT_EQ(parser.stats.skipped_bytes, 0u);
}

INSTANTIATE_TEST_SUITE_P(At255_256_511, ByteSplit,
                         ::testing::Values(SplitCase{255, 0xFF, 0x00, 0x00}, SplitCase{256, 0x00, 0x01, 0xFE},
                                           // 511: the length checksum is 0xFF, a sync byte
                                           SplitCase{511, 0xFF, 0x01, 0xFF}));

TEST(FrameEncode, CarriesEmptyAndMaximalPayloads) {
  EXPECT_EQ(mbot_test::make_frame(201, {}).size(), MBOT_FRAME_OVERHEAD_BYTES);
  EXPECT_EQ(mbot_test::make_frame(201, Bytes(MBOT_FRAME_MAX_PAYLOAD_BYTES, 0xAB)).size(), MBOT_FRAME_MAX_BYTES);
}

TEST(FrameEncode, RefusesWithoutWriting) {
  const Bytes payload(10, 0x55);
  Bytes out(MBOT_FRAME_BYTES(payload.size()), 0x00);
  const Bytes untouched = out;
  EXPECT_EQ(mbot_frame_encode(1, payload.data(), payload.size(), out.data(), out.size() - 1), 0u);
  EXPECT_EQ(mbot_frame_encode(1, nullptr, payload.size(), out.data(), out.size()), 0u);
  EXPECT_EQ(mbot_frame_encode(1, payload.data(), payload.size(), nullptr, out.size()), 0u);
  EXPECT_EQ(out, untouched);
  Bytes big(MBOT_FRAME_MAX_PAYLOAD_BYTES + 1);
  Bytes big_out(MBOT_FRAME_BYTES(big.size()));
  EXPECT_EQ(mbot_frame_encode(1, big.data(), big.size(), big_out.data(), big_out.size()), 0u);
  EXPECT_EQ(mbot_frame_encode(1, nullptr, 0, out.data(), out.size()), MBOT_FRAME_OVERHEAD_BYTES);
}

TEST(FrameEncode, FramesInPlace) {
  const Bytes payload = {9, 8, 7, 6, 5, 0xFF, 0xFE};
  Bytes buf(MBOT_FRAME_BYTES(payload.size()));
  std::copy(payload.begin(), payload.end(), buf.begin() + MBOT_FRAME_HEADER_BYTES);
  ASSERT_EQ(mbot_frame_encode(300, buf.data() + MBOT_FRAME_HEADER_BYTES, payload.size(), buf.data(), buf.size()),
            buf.size());
  EXPECT_EQ(buf, mbot_test::make_frame(300, payload));
}

}  // namespace
