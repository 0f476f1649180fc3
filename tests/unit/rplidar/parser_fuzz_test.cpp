// Seeded random-corpus fuzzing of the RPLidar parsers (the CI compiler is GCC, which has no
// libFuzzer; libfuzzer_target.cpp is the Clang variant). Millions of bytes, random and mutated
// from valid streams, go through the request parser, the response parser in every state and the
// assembler: nothing may crash, every byte must be accounted for, and what comes out must obey
// the protocol's limits.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "botlab/drivers/rplidar/response_parser.hpp"
#include "botlab/drivers/rplidar/scan_assembler.hpp"
#include "stream_builder.hpp"

namespace botlab::rplidar {
namespace {

using testing::append;

constexpr double kTwoPi = 2 * 3.14159265358979323846;

std::vector<uint8_t> valid_stream(std::mt19937_64& rng) {
  std::vector<uint8_t> bytes;
  const int kind = static_cast<int>(rng() % 3);
  if (kind == 0) {
    append(bytes, encode_descriptor(*standard_descriptor(data_type::kMeasurement)));
    const auto body = testing::node_bytes(
        testing::scan_nodes(static_cast<int>(rng() % 1000), 1500, 180 + static_cast<int>(rng() % 400)));
    bytes.insert(bytes.end(), body.begin(), body.end());
  } else if (kind == 1) {
    append(bytes, encode_descriptor(*standard_descriptor(data_type::kCapsule)));
    const int per_turn = 300 + static_cast<int>(rng() % 500);
    for (int c = 0; c < 80; ++c) append(bytes, encode_capsule(testing::express_capsule(c, per_turn)));
  } else {
    append(bytes, encode_descriptor(*standard_descriptor(data_type::kHealth)));
    append(bytes, encode_health({static_cast<HealthStatus>(rng() % 3), static_cast<uint16_t>(rng())}));
  }
  return bytes;
}

// Flips bits, drops, duplicates and inserts bytes: what a noisy line does.
void mutate(std::vector<uint8_t>& bytes, std::mt19937_64& rng) {
  const int edits = 1 + static_cast<int>(rng() % 20);
  for (int e = 0; e < edits && !bytes.empty(); ++e) {
    const size_t at = rng() % bytes.size();
    switch (rng() % 4) {
      case 0: bytes[at] ^= static_cast<uint8_t>(1u << (rng() % 8)); break;
      case 1:
        bytes.erase(bytes.begin() + static_cast<long>(at),
                    bytes.begin() + static_cast<long>(std::min(bytes.size(), at + 1 + rng() % 7)));
        break;
      case 2: bytes.insert(bytes.begin() + static_cast<long>(at), bytes[at]); break;
      default: bytes.insert(bytes.begin() + static_cast<long>(at), static_cast<uint8_t>(rng())); break;
    }
  }
}

struct FuzzTotals {
  uint64_t bytes = 0;
  uint64_t packets = 0;
  uint64_t revolutions = 0;
};

void run_case(const std::vector<uint8_t>& bytes, std::mt19937_64& rng, FuzzTotals& totals) {
  ResponseParser parser;
  static const uint8_t kTypes[] = {data_type::kMeasurement, data_type::kCapsule,    data_type::kHealth,
                                   data_type::kDeviceInfo,  data_type::kSampleRate, data_type::kAccBoardFlag};
  parser.expect(kTypes[rng() % 6]);
  ScanAssembler assembler(AssemblerOptions{static_cast<double>(100 + rng() % 900)});
  std::vector<Response> out;
  std::vector<Revolution> revs;
  TimestampUs now = 1'000'000;
  size_t i = 0;
  while (i < bytes.size()) {
    const size_t n = std::min(bytes.size() - i, 1 + static_cast<size_t>(rng() % 300));
    out.clear();
    parser.feed(bytes.data() + i, n, out);
    i += n;
    now += static_cast<TimestampUs>(rng() % 5000);
    for (const auto& r : out) {
      if (const auto* node = std::get_if<NodePacket>(&r)) {
        ASSERT_LE(node->node.angle_q6, kFullTurnQ6);
        ASSERT_LE(node->node.quality, 63);
        assembler.add_node(*node, now, revs);
      } else if (const auto* cap = std::get_if<CapsulePacket>(&r)) {
        ASSERT_LE(cap->capsule.start_angle_q6, kFullTurnQ6);
        assembler.add_capsule(*cap, now, revs);
      }
    }
    totals.packets += out.size();
    if (rng() % 50 == 0) parser.expect(kTypes[rng() % 6]);  // the driver asks again mid-stream
  }
  const auto& s = parser.stats();
  ASSERT_EQ(s.bytes, bytes.size());
  ASSERT_EQ(s.bytes, s.packet_bytes + s.skipped_bytes + s.unsolicited_bytes + s.abandoned_bytes + parser.buffered());
  ASSERT_LE(s.resyncs, s.losses() + s.descriptors);
  for (const auto& rev : revs) {
    ASSERT_FALSE(rev.rays.empty());
    for (const auto& ray : rev.rays) {
      ASSERT_TRUE(ray.angle_rad >= 0 && ray.angle_rad < kTwoPi + 1e-9) << ray.angle_rad;
      ASSERT_TRUE(std::isfinite(ray.range_m) && ray.range_m >= 0 && ray.range_m < 16.5f);
    }
  }
  totals.bytes += bytes.size();
  totals.revolutions += revs.size();
}

TEST(RplidarParserFuzz, RandomAndMutatedStreamsNeverBreakTheParsers) {
  std::mt19937_64 rng(20261220);
  FuzzTotals totals;
  RequestParser requests;
  std::vector<Request> request_out;
  for (int iteration = 0; totals.bytes < 16'000'000; ++iteration) {
    std::vector<uint8_t> bytes;
    if (iteration % 3 == 0) {
      bytes.resize(1 + rng() % 4000);
      for (auto& b : bytes) b = static_cast<uint8_t>(rng());
      // Sprinkle sync bytes, so descriptor and capsule hunting sees near misses.
      for (size_t k = 0; k + 1 < bytes.size(); k += 1 + rng() % 50) {
        bytes[k] = rng() % 2 ? 0xA5 : static_cast<uint8_t>(0xA0 | (rng() & 0x0F));
        if (rng() % 2) bytes[k + 1] = rng() % 2 ? 0x5A : static_cast<uint8_t>(0x50 | (rng() & 0x0F));
      }
    } else {
      bytes = valid_stream(rng);
      mutate(bytes, rng);
    }
    run_case(bytes, rng, totals);
    if (HasFatalFailure()) return;
    request_out.clear();
    requests.feed(bytes.data(), bytes.size(), request_out);
    for (const auto& r : request_out) {
      ASSERT_TRUE(r.command < 0x80 ? r.payload.empty() : r.payload.size() <= 255);
    }
  }
  const auto& rs = requests.stats();
  EXPECT_EQ(rs.bytes, totals.bytes);
  EXPECT_LE(rs.skipped_bytes, rs.bytes);
  // The corpus reached the interesting states: packets were parsed and turns assembled.
  EXPECT_GT(totals.packets, 10'000u);
  EXPECT_GT(totals.revolutions, 100u);
  std::printf("fuzz: %llu bytes, %llu packets, %llu revolutions, %llu requests\n",
              static_cast<unsigned long long>(totals.bytes), static_cast<unsigned long long>(totals.packets),
              static_cast<unsigned long long>(totals.revolutions), static_cast<unsigned long long>(rs.requests));
}

}  // namespace
}  // namespace botlab::rplidar
