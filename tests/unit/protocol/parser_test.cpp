// The streaming parser: frames out of byte streams however they are chunked, resynchronisation
// after garbage, truncation and bad checksums, and one counter per kind of error.
#include "mbot_protocol/parser.h"

#include <gtest/gtest.h>

#include "mbot_protocol/topics.h"
#include "protocol_test_support.hpp"

namespace {

using mbot_test::Bytes;
using mbot_test::make_frame;
using mbot_test::ParsedFrame;

// Payloads without 0xFF, so the only sync bytes in a stream are the ones a test puts there.
Bytes payload_of(size_t n, uint8_t seed) {
  Bytes p(n);
  for (size_t i = 0; i < n; ++i) p[i] = static_cast<uint8_t>((seed + 13 * i) % 0xF0);
  return p;
}

Bytes concat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

class Parser : public ::testing::Test {
 protected:
  void SetUp() override { mbot_parser_init(&parser_); }
  std::vector<ParsedFrame> feed(const Bytes& bytes) { return mbot_test::feed_all(parser_, bytes); }
  const mbot_parser_stats_t& stats() const { return parser_.stats; }
  mbot_parser_t parser_;
};

const ParsedFrame kOdom{MBOT_TOPIC_ODOMETRY, payload_of(20, 1)};
const ParsedFrame kImu{MBOT_TOPIC_IMU, payload_of(60, 2)};
const ParsedFrame kEnc{MBOT_TOPIC_ENCODERS, payload_of(36, 3)};

Bytes frame_of(const ParsedFrame& f) { return make_frame(f.topic, f.payload); }

TEST_F(Parser, ReturnsBackToBackFramesInOrder) {
  const auto frames = feed(concat({frame_of(kOdom), frame_of(kImu), frame_of(kEnc)}));
  EXPECT_EQ(frames, (std::vector<ParsedFrame>{kOdom, kImu, kEnc}));
  EXPECT_EQ(stats().frames, 3u);
  EXPECT_EQ(stats().skipped_bytes, 0u);
  EXPECT_EQ(mbot_parser_held_bytes(&parser_), 0u);
}

TEST_F(Parser, ByteAtATimeEqualsAllAtOnce) {
  const Bytes stream = concat({frame_of(kOdom), {1, 2, 0xFF}, frame_of(kImu), frame_of(kEnc)});
  mbot_parser_t bytewise;
  mbot_parser_init(&bytewise);
  EXPECT_EQ(mbot_test::feed_chunked(bytewise, stream, 1), feed(stream));
  EXPECT_EQ(bytewise.stats.skipped_bytes, stats().skipped_bytes);
}

TEST_F(Parser, ReturnsNothingUntilTheLastByte) {
  const Bytes f = frame_of(kOdom);
  EXPECT_TRUE(feed(Bytes(f.begin(), f.end() - 1)).empty());
  EXPECT_EQ(mbot_parser_held_bytes(&parser_), f.size() - 1);
  EXPECT_EQ(feed({f.back()}), (std::vector<ParsedFrame>{kOdom}));
}

TEST_F(Parser, SkipsGarbageAndCountsIt) {
  const Bytes garbage = {0x00, 0x12, 0xFE, 0xFE, 0x7F, 0x33};
  EXPECT_EQ(feed(concat({garbage, frame_of(kOdom)})), (std::vector<ParsedFrame>{kOdom}));
  EXPECT_EQ(stats().skipped_bytes, garbage.size());
  EXPECT_EQ(stats().bad_length_checksum + stats().oversize + stats().bad_payload_checksum, 0u);
}

TEST_F(Parser, FindsTheSyncAfterARepeated0xFF) {
  // 0xFF 0xFF 0xFE: the first 0xFF is not followed by 0xFE; the second starts the frame.
  EXPECT_EQ(feed(concat({{0xFF}, frame_of(kOdom)})), (std::vector<ParsedFrame>{kOdom}));
  EXPECT_EQ(stats().skipped_bytes, 1u);
  EXPECT_EQ(feed(concat({{0xFF, 0xFF, 0xFF, 0xFE, 0xFF}, frame_of(kImu)})), (std::vector<ParsedFrame>{kImu}));
  EXPECT_EQ(stats().skipped_bytes, 6u);
}

TEST_F(Parser, BadLengthChecksumIsCountedAndTheNextFrameParsed) {
  Bytes bad = frame_of(kImu);
  bad[4] ^= 0x01;
  EXPECT_EQ(feed(concat({bad, frame_of(kOdom)})), (std::vector<ParsedFrame>{kOdom}));
  EXPECT_EQ(stats().bad_length_checksum, 1u);
  EXPECT_EQ(stats().skipped_bytes, bad.size());
}

TEST_F(Parser, OversizeIsRejectedRightAfterTheLengthChecksum) {
  const uint16_t len = MBOT_FRAME_MAX_PAYLOAD_BYTES + 1;
  const Bytes len_bytes = {static_cast<uint8_t>(len & 0xFF), static_cast<uint8_t>(len >> 8)};
  const Bytes header = {0xFF, 0xFE, len_bytes[0], len_bytes[1], mbot_frame_checksum(len_bytes.data(), 2)};
  EXPECT_TRUE(feed(header).empty());
  EXPECT_EQ(stats().oversize, 1u);
  EXPECT_EQ(mbot_parser_held_bytes(&parser_), 0u) << "nothing of the header is kept waiting";
  EXPECT_EQ(feed(frame_of(kEnc)), (std::vector<ParsedFrame>{kEnc}));
  EXPECT_EQ(stats().skipped_bytes, header.size());
}

TEST_F(Parser, BadPayloadChecksumIsCountedAndTheNextFrameParsed) {
  Bytes bad = frame_of(kImu);
  bad.back() ^= 0x40;
  EXPECT_EQ(feed(concat({bad, frame_of(kOdom)})), (std::vector<ParsedFrame>{kOdom}));
  EXPECT_EQ(stats().bad_payload_checksum, 1u);
  EXPECT_EQ(stats().skipped_bytes, bad.size());
}

TEST_F(Parser, CorruptPayloadByteIsABadPayloadChecksum) {
  Bytes bad = frame_of(kEnc);
  bad[10] ^= 0x08;
  EXPECT_EQ(feed(concat({bad, frame_of(kEnc)})), (std::vector<ParsedFrame>{kEnc}));
  EXPECT_EQ(stats().bad_payload_checksum, 1u);
}

// A frame cut short anywhere, then a complete one: the cut frame's length makes the parser read
// into the good frame; when the cut frame fails, the good frame is found among the bytes it
// already read.
TEST_F(Parser, TruncatedFrameAtEveryLengthThenAGoodFrame) {
  const Bytes cut_from = frame_of(kImu);
  const Bytes good = frame_of(kImu);  // same length: the cut frame always ends inside it
  for (size_t keep = 1; keep < cut_from.size(); ++keep) {
    mbot_parser_init(&parser_);
    const Bytes stream = concat({Bytes(cut_from.begin(), cut_from.begin() + keep), good});
    EXPECT_EQ(feed(stream), (std::vector<ParsedFrame>{kImu})) << "kept " << keep << " bytes";
    EXPECT_EQ(mbot_parser_held_bytes(&parser_), 0u) << "kept " << keep << " bytes";
    EXPECT_EQ(stats().skipped_bytes, keep) << "kept " << keep << " bytes";
  }
}

// One rejection can uncover several frames; each further frame comes from a call with no new
// input, as the calling contract says.
TEST_F(Parser, FramesSwallowedByALongCandidateAllComeOut) {
  const Bytes long_frame = make_frame(MBOT_TOPIC_STATUS, payload_of(200, 9));
  const Bytes header(long_frame.begin(), long_frame.begin() + MBOT_FRAME_HEADER_BYTES);
  const Bytes inner = concat({frame_of(kOdom), frame_of(kEnc), frame_of(kOdom)});
  ASSERT_LT(inner.size(), 200u);
  const Bytes filler = payload_of(200 + 1 - inner.size(), 4);  // completes the bogus candidate
  EXPECT_TRUE(feed(concat({header, inner})).empty()) << "still inside the long candidate";

  size_t used = 0;
  mbot_frame_view_t view;
  ASSERT_TRUE(mbot_parser_feed(&parser_, filler.data(), filler.size(), &used, &view));
  EXPECT_EQ(view.topic, kOdom.topic);
  ASSERT_TRUE(mbot_parser_feed(&parser_, filler.data() + used, filler.size() - used, &used, &view));
  EXPECT_EQ(view.topic, kEnc.topic);
  EXPECT_EQ(used, 0u) << "found among held bytes";
  ASSERT_TRUE(mbot_parser_feed(&parser_, nullptr, 0, &used, &view));
  EXPECT_EQ(view.topic, kOdom.topic);
  EXPECT_FALSE(mbot_parser_feed(&parser_, nullptr, 0, &used, &view));
  EXPECT_EQ(stats().bad_payload_checksum, 1u);
  EXPECT_EQ(stats().frames, 3u);
}

TEST_F(Parser, UnknownTopicsAreReturnedAndCounted) {
  const ParsedFrame unknown{999, payload_of(5, 7)};
  ASSERT_FALSE(mbot_topic_is_known(999));
  EXPECT_EQ(feed(concat({frame_of(unknown), frame_of(kOdom)})), (std::vector<ParsedFrame>{unknown, kOdom}));
  EXPECT_EQ(stats().unknown_topic, 1u);
  EXPECT_EQ(stats().frames, 2u);
}

TEST_F(Parser, EveryFedByteIsAccountedFor) {
  Bytes bad = frame_of(kImu);
  bad[20] ^= 1;
  const Bytes stream = concat({{0x01, 0xFF}, frame_of(kOdom), bad, {0xFF, 0xFE, 0x00}, frame_of(kEnc), {0xFF, 0xFE}});
  const auto frames = feed(stream);
  size_t frame_bytes = 0;
  for (const auto& f : frames) frame_bytes += MBOT_FRAME_BYTES(f.payload.size());
  EXPECT_EQ(stats().bytes_in, stream.size());
  EXPECT_EQ(frame_bytes + stats().skipped_bytes + mbot_parser_held_bytes(&parser_), stream.size());
  EXPECT_EQ(mbot_parser_held_bytes(&parser_), 2u);
}

TEST_F(Parser, HoldsLessThanOneMaximalFrame) {
  const Bytes biggest = make_frame(MBOT_TOPIC_STATUS, payload_of(MBOT_FRAME_MAX_PAYLOAD_BYTES, 5));
  EXPECT_TRUE(feed(Bytes(biggest.begin(), biggest.end() - 1)).empty());
  EXPECT_EQ(mbot_parser_held_bytes(&parser_), MBOT_FRAME_MAX_BYTES - 1);
  // A wrong last byte: the whole candidate is rejected and re-examined, and none of it stays.
  EXPECT_TRUE(feed(Bytes{static_cast<uint8_t>(biggest.back() ^ 1)}).empty());
  EXPECT_EQ(mbot_parser_held_bytes(&parser_), 0u);
  EXPECT_EQ(feed(biggest).size(), 1u);
  EXPECT_EQ(stats().bad_payload_checksum, 1u);
  EXPECT_EQ(stats().skipped_bytes, MBOT_FRAME_MAX_BYTES);
}

TEST_F(Parser, DropHeldForgetsAFrameInProgressAndCountsIt) {
  const Bytes f = frame_of(kImu);
  EXPECT_TRUE(feed(Bytes(f.begin(), f.begin() + 30)).empty());
  mbot_parser_drop_held(&parser_);
  EXPECT_EQ(mbot_parser_held_bytes(&parser_), 0u);
  EXPECT_EQ(stats().skipped_bytes, 30u);
  EXPECT_EQ(feed(f), (std::vector<ParsedFrame>{kImu})) << "the rest of the old frame is gone";
}

TEST_F(Parser, RefusesNullArguments) {
  size_t used = 7;
  mbot_frame_view_t view;
  const Bytes f = frame_of(kOdom);
  EXPECT_FALSE(mbot_parser_feed(nullptr, f.data(), f.size(), &used, &view));
  EXPECT_EQ(used, 0u);
  EXPECT_FALSE(mbot_parser_feed(&parser_, f.data(), f.size(), &used, nullptr));
  EXPECT_FALSE(mbot_parser_feed(&parser_, f.data(), f.size(), nullptr, &view));
  EXPECT_EQ(stats().bytes_in, 0u);
  EXPECT_EQ(mbot_parser_held_bytes(nullptr), 0u);
}

}  // namespace
