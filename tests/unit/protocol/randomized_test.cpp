// Randomized tests of the parser, seeded (MBOT_PROTOCOL_TEST_SEED overrides the default seed):
// a million random and mutated byte streams checked against every promise of parser.h
// (check_parser_promises), and long streams of valid frames with garbage between them, from
// which the frames must come out.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <random>

#include "mbot_protocol/frame.h"
#include "mbot_protocol/messages.h"
#include "mbot_protocol/topics.h"
#include "protocol_test_support.hpp"

namespace {

using mbot_test::Bytes;
using mbot_test::ParsedFrame;

// Streams per randomized test: a million in all. Under a sanitizer every byte costs 10-20x
// and memory errors show at a tenth of the count, so sanitizer builds run a tenth.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define MBOT_TEST_UNDER_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define MBOT_TEST_UNDER_SANITIZER 1
#endif
#endif
#ifdef MBOT_TEST_UNDER_SANITIZER
constexpr int kStreams = 50'000;
#else
constexpr int kStreams = 500'000;
#endif

uint64_t test_seed() {
  const char* env = std::getenv("MBOT_PROTOCOL_TEST_SEED");
  return env ? std::strtoull(env, nullptr, 0) : 20261213u;
}

struct TopicSize {
  uint16_t topic;
  size_t bytes;
};

const TopicSize kTopics[] = {
    {MBOT_TOPIC_TIMESYNC, MBOT_MSG_TIMESYNC_BYTES},
    {MBOT_TOPIC_ODOMETRY, MBOT_MSG_ODOMETRY_BYTES},
    {MBOT_TOPIC_RESET_ODOMETRY, MBOT_MSG_RESET_ODOMETRY_BYTES},
    {MBOT_TOPIC_VELOCITY_CMD, MBOT_MSG_VELOCITY_CMD_BYTES},
    {MBOT_TOPIC_IMU, MBOT_MSG_IMU_BYTES},
    {MBOT_TOPIC_ENCODERS, MBOT_MSG_ENCODERS_BYTES},
    {MBOT_TOPIC_WHEEL_DUTY_CMD, MBOT_MSG_WHEEL_DUTY_CMD_BYTES},
    {MBOT_TOPIC_WHEEL_SPEED_CMD, MBOT_MSG_WHEEL_SPEED_CMD_BYTES},
    {MBOT_TOPIC_CALIB_REQUEST, MBOT_MSG_CALIB_REQUEST_BYTES},
    {MBOT_TOPIC_CALIB_DATA, MBOT_MSG_CALIB_DATA_BYTES},
    {MBOT_TOPIC_CALIB_WRITE, MBOT_MSG_CALIB_WRITE_BYTES},
    {MBOT_TOPIC_CALIB_RUN, MBOT_MSG_CALIB_REQUEST_BYTES},
    {MBOT_TOPIC_STATUS, MBOT_MSG_STATUS_BYTES},
    {MBOT_TOPIC_BOOT_BANNER, MBOT_MSG_BOOT_BANNER_BYTES},
};

class Gen {
 public:
  explicit Gen(uint64_t seed) : rng_(seed) {}
  size_t below(size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng_); }
  bool chance(double p) { return std::bernoulli_distribution(p)(rng_); }

  // Bytes biased towards the ones the parser cares about: sync bytes, small lengths.
  uint8_t byte() {
    switch (below(8)) {
      case 0: return 0xFF;
      case 1: return 0xFE;
      case 2: return static_cast<uint8_t>(below(4));
      default: return static_cast<uint8_t>(below(256));
    }
  }
  Bytes bytes(size_t n) {
    Bytes b(n);
    for (auto& x : b) x = byte();
    return b;
  }

  // A frame of a protocol topic with a payload of its size (decodable or not), or now and
  // then of an unknown topic and any length.
  ParsedFrame frame() {
    if (chance(0.1)) return {static_cast<uint16_t>(400 + below(60000)), bytes(below(64))};
    const TopicSize& t = kTopics[below(std::size(kTopics))];
    Bytes payload(t.bytes);
    for (auto& x : payload) x = static_cast<uint8_t>(below(256));
    return {t.topic, payload};
  }

  // A header with a valid length checksum and any length, oversize ones included.
  Bytes header() {
    const size_t len = below(2) ? below(64) : below(MBOT_FRAME_MAX_PAYLOAD_BYTES + 100);
    const Bytes l = {static_cast<uint8_t>(len & 0xFF), static_cast<uint8_t>(len >> 8)};
    return {0xFF, 0xFE, l[0], l[1], mbot_frame_checksum(l.data(), 2), byte(), byte()};
  }

  // One damaged copy of a frame: a flipped bit, a replaced, dropped, inserted or duplicated
  // byte, or a cut.
  Bytes mutate(Bytes f) {
    const size_t at = below(f.size());
    switch (below(6)) {
      case 0: f[at] ^= static_cast<uint8_t>(1u << below(8)); break;
      case 1: f[at] = static_cast<uint8_t>(f[at] + 1 + below(255)); break;
      case 2: f.erase(f.begin() + static_cast<long>(at)); break;
      case 3: f.insert(f.begin() + static_cast<long>(at), byte()); break;
      case 4: f.insert(f.begin() + static_cast<long>(at), f[at]); break;
      default: f.resize(at); break;
    }
    return f;
  }

 private:
  std::mt19937_64 rng_;
};

void append(Bytes& out, const Bytes& b) { out.insert(out.end(), b.begin(), b.end()); }

// Short streams of everything the parser must survive: random bytes, headers with valid length
// checksums (oversize too), whole, damaged and truncated frames.
Bytes random_stream(Gen& g) {
  Bytes s;
  const size_t target = 1 + g.below(96);
  while (s.size() < target) {
    switch (g.below(5)) {
      case 0: append(s, g.bytes(1 + g.below(8))); break;
      case 1: append(s, g.header()); break;
      case 2: {
        const auto f = g.frame();
        append(s, mbot_test::make_frame(f.topic, f.payload));
        break;
      }
      case 3: {
        const auto f = g.frame();
        append(s, g.mutate(mbot_test::make_frame(f.topic, f.payload)));
        break;
      }
      default: {
        const auto f = g.frame();
        const Bytes whole = mbot_test::make_frame(f.topic, f.payload);
        append(s, Bytes(whole.begin(), whole.begin() + static_cast<long>(g.below(whole.size()))));
        break;
      }
    }
  }
  return s;
}

// A frame cut short holds the frames after it until enough bytes follow to prove it bad (its
// declared length). Where all frames must come out, zero bytes (never a sync) follow until the
// parser holds nothing, as a live link's continuing traffic would.
std::vector<ParsedFrame> feed_and_flush(const Bytes& s, size_t chunk) {
  mbot_parser_t parser;
  mbot_parser_init(&parser);
  auto frames = mbot_test::feed_chunked(parser, s, chunk);
  const Bytes zeros(16, 0x00);
  while (mbot_parser_held_bytes(&parser) > 0) {
    for (auto& f : mbot_test::feed_all(parser, zeros)) frames.push_back(std::move(f));
  }
  return frames;
}

// How many frames of want are missing from got, matching in order (extras in got allowed).
size_t missing(const std::vector<ParsedFrame>& want, const std::vector<ParsedFrame>& got) {
  size_t i = 0;
  for (const auto& f : got) {
    if (i < want.size() && f == want[i]) ++i;
  }
  return want.size() - i;
}

void add(mbot_parser_stats_t& total, const mbot_parser_stats_t& s) {
  total.bytes_in += s.bytes_in;
  total.frames += s.frames;
  total.skipped_bytes += s.skipped_bytes;
  total.bad_length_checksum += s.bad_length_checksum;
  total.oversize += s.oversize;
  total.bad_payload_checksum += s.bad_payload_checksum;
  total.unknown_topic += s.unknown_topic;
}

TEST(ParserRandomized, RandomStreamsKeepEveryPromise) {
  const uint64_t seed = test_seed();
  Gen g(seed);
  mbot_parser_stats_t total{};
  for (int i = 0; i < kStreams; ++i) {
    const Bytes s = random_stream(g);
    mbot_parser_stats_t stats;
    const std::string broken = mbot_test::check_parser_promises(s.data(), s.size(), &stats);
    ASSERT_EQ(broken, "") << "seed " << seed << ", stream " << i;
    add(total, stats);
  }
  // The generator reaches every path of the parser.
  EXPECT_GT(total.frames, 0u);
  EXPECT_GT(total.skipped_bytes, 0u);
  EXPECT_GT(total.bad_length_checksum, 0u);
  EXPECT_GT(total.oversize, 0u);
  EXPECT_GT(total.bad_payload_checksum, 0u);
  EXPECT_GT(total.unknown_topic, 0u);
}

// Valid frames, some damaged: the undamaged ones come out, in order, except where the 8-bit
// payload checksum is fooled. A frame cut short (or missing a byte) reads into the next frame;
// its checksum byte then comes from that frame and matches with probability 1/256, and the
// parser returns the bogus frame and loses the one it swallowed. That is the frame format's
// limit, not the parser's, so the test bounds the loss at twice that rate per damaged frame.
TEST(ParserRandomized, MutatedStreamsLoseOnlyWhatTheChecksumCannotCatch) {
  const uint64_t seed = test_seed() + 1;
  Gen g(seed);
  size_t damaged = 0;
  size_t intact_total = 0;
  size_t intact_lost = 0;
  for (int i = 0; i < kStreams; ++i) {
    Bytes s;
    std::vector<ParsedFrame> intact;
    const size_t n = 1 + g.below(4);
    for (size_t k = 0; k < n; ++k) {
      const auto f = g.frame();
      const Bytes bytes = mbot_test::make_frame(f.topic, f.payload);
      if (g.chance(0.4)) {
        append(s, g.mutate(bytes));
        ++damaged;
      } else {
        append(s, bytes);
        intact.push_back(f);
      }
    }
    ASSERT_EQ(mbot_test::check_parser_promises(s.data(), s.size()), "") << "seed " << seed << ", stream " << i;
    intact_total += intact.size();
    intact_lost += missing(intact, feed_and_flush(s, 0));
  }
  std::printf("mutated streams: %zu damaged frames, %zu of %zu intact frames lost\n", damaged, intact_lost,
              intact_total);
  EXPECT_LE(intact_lost, damaged / 128) << "seed " << seed;
}

// Garbage between frames costs a frame only if the garbage holds a header with a passing length
// checksum whose payload checksum also passes over the bytes that follow: about one in 2^16
// candidate headers, themselves rare. The bound is loose; a parser that failed to look for
// frames inside rejected candidates would lose thousands here.
TEST(ParserRandomized, FramesWithGarbageBetweenComeOut) {
  const uint64_t seed = test_seed() + 2;
  Gen g(seed);
  size_t sent_total = 0;
  size_t lost = 0;
  size_t extra = 0;
  for (int i = 0; i < 2000; ++i) {
    Bytes s;
    std::vector<ParsedFrame> sent;
    for (int k = 0; k < 50; ++k) {
      append(s, g.bytes(g.below(24)));
      sent.push_back(g.frame());
      append(s, mbot_test::make_frame(sent.back().topic, sent.back().payload));
    }
    const auto got = feed_and_flush(s, 1 + g.below(64));
    const size_t m = missing(sent, got);
    lost += m;
    extra += got.size() + m - sent.size();
    sent_total += sent.size();
  }
  std::printf("garbage between frames: %zu of %zu frames lost, %zu bogus frames\n", lost, sent_total, extra);
  EXPECT_LE(lost, sent_total / 10'000) << "seed " << seed;
  EXPECT_LE(extra, sent_total / 10'000) << "seed " << seed;
}

// With garbage that holds no 0xFF no false frame can start in it: the frames come out exactly,
// and exactly the garbage is skipped.
TEST(ParserRandomized, GarbageWithoutSyncBytesIsSkippedExactly) {
  const uint64_t seed = test_seed() + 3;
  Gen g(seed);
  for (int i = 0; i < 2000; ++i) {
    Bytes s;
    std::vector<ParsedFrame> sent;
    size_t garbage = 0;
    for (int k = 0; k < 50; ++k) {
      Bytes junk = g.bytes(g.below(24));
      for (auto& b : junk) b = b == 0xFF ? 0x00 : b;
      garbage += junk.size();
      append(s, junk);
      sent.push_back(g.frame());
      append(s, mbot_test::make_frame(sent.back().topic, sent.back().payload));
    }
    mbot_parser_t parser;
    mbot_parser_init(&parser);
    ASSERT_EQ(mbot_test::feed_chunked(parser, s, 1 + g.below(64)), sent) << "seed " << seed << ", stream " << i;
    ASSERT_EQ(parser.stats.skipped_bytes, garbage) << "seed " << seed << ", stream " << i;
  }
}

}  // namespace
