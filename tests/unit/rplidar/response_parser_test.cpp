// The RPLidar stream parser: answers after their descriptors, node and capsule streams in any
// chunking, resynchronisation after garbage and lost bytes with every dropped byte counted.
#include <gtest/gtest.h>

#include <random>

#include "botlab/drivers/rplidar/response_parser.hpp"
#include "stream_builder.hpp"

namespace botlab::rplidar {
namespace {

using testing::append;

template <class T>
std::vector<T> only(const std::vector<Response>& rs) {
  std::vector<T> out;
  for (const auto& r : rs) {
    if (const T* v = std::get_if<T>(&r)) out.push_back(*v);
  }
  return out;
}

std::vector<Response> feed_in_chunks(ResponseParser& p, const std::vector<uint8_t>& bytes, size_t chunk) {
  std::vector<Response> out;
  for (size_t i = 0; i < bytes.size(); i += chunk) {
    p.feed(bytes.data() + i, std::min(chunk, bytes.size() - i), out);
  }
  return out;
}

void expect_accounted(const ResponseParser& p) {
  const auto& s = p.stats();
  EXPECT_EQ(s.bytes, s.packet_bytes + s.skipped_bytes + s.unsolicited_bytes + s.abandoned_bytes + p.buffered());
}

TEST(RplidarParser, SingleAnswersAfterStaleBytes) {
  ResponseParser p;
  std::vector<uint8_t> bytes{0x11, 0xA5, 0x5A, 0x99};  // stale bytes, a false sync
  append(bytes, encode_descriptor(*standard_descriptor(data_type::kHealth)));
  append(bytes, encode_health({HealthStatus::kWarning, 0x0102}));
  for (size_t chunk : {1u, 2u, 3u, 100u}) {
    p.expect(data_type::kHealth);
    const auto out = feed_in_chunks(p, bytes, chunk);
    const auto health = only<DeviceHealth>(out);
    ASSERT_EQ(health.size(), 1u) << "chunk " << chunk;
    EXPECT_EQ(health[0].status, HealthStatus::kWarning);
    EXPECT_EQ(health[0].error_code, 0x0102);
    EXPECT_FALSE(p.expecting());
  }
  EXPECT_EQ(p.stats().skipped_bytes, 4u * 4u);
  expect_accounted(p);
}

TEST(RplidarParser, AnswerOfAnotherTypeIsNotTaken) {
  ResponseParser p;
  p.expect(data_type::kDeviceInfo);
  std::vector<uint8_t> bytes;
  append(bytes, encode_descriptor(*standard_descriptor(data_type::kHealth)));
  append(bytes, encode_health({}));
  std::vector<Response> out;
  p.feed(bytes.data(), bytes.size(), out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(p.stats().unexpected_descriptors, 1u);
  EXPECT_TRUE(p.expecting());
  expect_accounted(p);
}

TEST(RplidarParser, BytesWhileNothingIsExpectedAreUnsolicited) {
  ResponseParser p;
  const std::string banner = "RP LIDAR System.\r\nFirmware Ver 1.29\r\n";
  std::vector<Response> out;
  p.feed(reinterpret_cast<const uint8_t*>(banner.data()), banner.size(), out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(p.stats().unsolicited_bytes, banner.size());
  expect_accounted(p);
}

TEST(RplidarParser, NodeStreamInAnyChunking) {
  const auto nodes = testing::scan_nodes(0, 1000, 360);
  std::vector<uint8_t> bytes;
  append(bytes, encode_descriptor(*standard_descriptor(data_type::kMeasurement)));
  const auto body = testing::node_bytes(nodes);
  bytes.insert(bytes.end(), body.begin(), body.end());
  for (size_t chunk : {1u, 4u, 5u, 7u, 64u, 5000u}) {
    ResponseParser p;
    p.expect(data_type::kMeasurement);
    const auto all = feed_in_chunks(p, bytes, chunk);
    EXPECT_EQ(only<Descriptor>(all).size(), 1u);
    const auto got = only<NodePacket>(all);
    ASSERT_EQ(got.size(), nodes.size()) << "chunk " << chunk;
    for (size_t i = 0; i < nodes.size(); ++i) {
      EXPECT_EQ(got[i].node, nodes[i]) << i;
      EXPECT_EQ(got[i].contiguous, i > 0);
    }
    EXPECT_EQ(p.stats().skipped_bytes, 0u);
    EXPECT_EQ(p.stats().losses(), 0u);
    expect_accounted(p);
  }
}

TEST(RplidarParser, NodesResynchroniseAfterGarbageAndCountIt) {
  const auto nodes = testing::scan_nodes(0, 600, 360);
  const auto body = testing::node_bytes(nodes);
  std::vector<uint8_t> bytes;
  append(bytes, encode_descriptor(*standard_descriptor(data_type::kMeasurement)));
  bytes.insert(bytes.end(), body.begin(), body.begin() + 5 * 200);
  std::mt19937 rng(7);
  std::vector<uint8_t> garbage(333);
  for (auto& g : garbage) g = static_cast<uint8_t>(rng());
  bytes.insert(bytes.end(), garbage.begin(), garbage.end());
  bytes.insert(bytes.end(), body.begin() + 5 * 200, body.end());

  ResponseParser p;
  p.expect(data_type::kMeasurement);
  const auto got = only<NodePacket>(feed_in_chunks(p, bytes, 17));
  // Every node before the garbage, none invented, and the stream taken up again within a few
  // nodes of its end.
  ASSERT_GE(got.size(), 600u - 4u);
  size_t j = 0;
  for (const auto& g : got) {
    while (j < nodes.size() && !(nodes[j] == g.node)) ++j;
    ASSERT_LT(j, nodes.size()) << "a node that was never sent";
  }
  EXPECT_EQ(got.back().node, nodes.back());
  EXPECT_GE(p.stats().losses(), 1u);
  EXPECT_GE(p.stats().resyncs, 1u);
  EXPECT_GE(p.stats().skipped_bytes, 300u);
  EXPECT_LE(p.stats().skipped_bytes, 333u + 20u);
  size_t breaks = 0;
  for (size_t i = 1; i < got.size(); ++i) breaks += got[i].contiguous ? 0 : 1;
  EXPECT_EQ(breaks, p.stats().resyncs);  // each resync starts a new contiguous run
  expect_accounted(p);
}

TEST(RplidarParser, NodesResynchroniseAfterLostBytes) {
  const auto nodes = testing::scan_nodes(0, 400, 360);
  auto body = testing::node_bytes(nodes);
  body.erase(body.begin() + 5 * 100 + 2, body.begin() + 5 * 100 + 5);  // 3 bytes of node 100
  ResponseParser p;
  p.expect(data_type::kMeasurement);
  std::vector<uint8_t> bytes;
  append(bytes, encode_descriptor(*standard_descriptor(data_type::kMeasurement)));
  bytes.insert(bytes.end(), body.begin(), body.end());
  const auto got = only<NodePacket>(feed_in_chunks(p, bytes, 64));
  ASSERT_GE(got.size(), 399u - 3u);
  for (size_t i = 0; i < 100; ++i) EXPECT_EQ(got[i].node, nodes[i]);
  EXPECT_EQ(got.back().node, nodes.back());
  EXPECT_FALSE(got[100].contiguous);
  EXPECT_GE(p.stats().skipped_bytes, 2u);
  expect_accounted(p);
}

std::vector<uint8_t> capsule_stream(int count, int per_turn) {
  std::vector<uint8_t> bytes;
  append(bytes, encode_descriptor(*standard_descriptor(data_type::kCapsule)));
  for (int c = 0; c < count; ++c) append(bytes, encode_capsule(testing::express_capsule(c, per_turn)));
  return bytes;
}

TEST(RplidarParser, CapsuleStreamResynchronisesAfterChecksumErrorAndGarbage) {
  auto bytes = capsule_stream(40, 400);
  const size_t capsule10 = kDescriptorBytes + 10 * kCapsuleBytes;
  bytes[capsule10 + 30] ^= 0x40;  // capsule 10: checksum error
  const size_t capsule20 = kDescriptorBytes + 20 * kCapsuleBytes;
  const std::vector<uint8_t> garbage{0xA3, 0x51, 0x00, 0xA5, 0x5A, 0x12, 0x34};
  bytes.insert(bytes.begin() + static_cast<long>(capsule20), garbage.begin(), garbage.end());
  ResponseParser p;
  p.expect(data_type::kCapsule);
  const auto got = only<CapsulePacket>(feed_in_chunks(p, bytes, 100));
  ASSERT_EQ(got.size(), 39u);  // all but capsule 10
  EXPECT_EQ(got[10].capsule.start_angle_q6, testing::express_capsule(11, 400).start_angle_q6);
  EXPECT_FALSE(got[10].contiguous);
  EXPECT_FALSE(got[19].contiguous);  // capsule 20, after the garbage
  EXPECT_TRUE(got[20].contiguous);
  // The garbage begins with valid sync nibbles (A3 51), so it fails the checksum too.
  EXPECT_EQ(p.stats().capsule_checksum_failures, 2u);
  EXPECT_EQ(p.stats().capsule_sync_failures, 0u);
  EXPECT_EQ(p.stats().skipped_bytes, kCapsuleBytes + garbage.size());
  EXPECT_EQ(p.stats().resyncs, 2u);
  expect_accounted(p);
}

TEST(RplidarParser, ExpectAbandonsWhatWasHeld) {
  auto bytes = capsule_stream(3, 400);
  bytes.resize(bytes.size() - 10);
  ResponseParser p;
  p.expect(data_type::kCapsule);
  std::vector<Response> out;
  p.feed(bytes.data(), bytes.size(), out);
  EXPECT_EQ(p.buffered(), kCapsuleBytes - 10);
  p.expect(data_type::kHealth);
  EXPECT_EQ(p.stats().abandoned_bytes, kCapsuleBytes - 10);
  expect_accounted(p);
}

TEST(RplidarParserOptions, CheckNamesTheField) {
  ResponseParserOptions o;
  o.resync_nodes = 1;
  try {
    o.check();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("resync_nodes"), std::string::npos);
  }
}

}  // namespace
}  // namespace botlab::rplidar
