// BHI160B host-interface logic (mbot_app/bhi160b_protocol.h, bhi160b.h) against a fake chip that
// keeps the registers, receives the patch on the upload port, computes its upload CRC and serves
// FIFO transfers through the 50-byte window. The fake's CRC is CRC-32 (zlib's) of the payload in
// file order: a stand-in, since the driver only compares the chip's value with the header's.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <deque>
#include <map>
#include <random>
#include <vector>

#include "mbot_app/bhi160b.h"

namespace {

uint32_t crc32_zlib(const uint8_t* p, size_t n) {
  uint32_t crc = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) {
    crc ^= p[i];
    for (int b = 0; b < 8; ++b) crc = (crc & 1u) ? (crc >> 1) ^ 0xEDB88320u : crc >> 1;
  }
  return ~crc;
}

// A made-up patch: header (magic, DI03 flags, CRC) + payload_bytes of seeded content.
std::vector<uint8_t> make_patch(size_t payload_bytes, uint32_t seed, bool bad_crc = false) {
  std::mt19937 rng(seed);
  std::vector<uint8_t> img(16 + payload_bytes);
  img[0] = 0x2A;
  img[1] = 0x65;
  img[2] = 0x00;
  img[3] = 0x18;  // flags bits 12:11 = 3: DI03
  for (size_t i = 16; i < img.size(); ++i) img[i] = static_cast<uint8_t>(rng());
  uint32_t crc = crc32_zlib(img.data() + 16, payload_bytes);
  if (bad_crc) crc ^= 0x00010000u;
  for (int i = 0; i < 4; ++i) img[4 + i] = static_cast<uint8_t>(crc >> (8 * i));
  return img;
}

void put16(std::vector<uint8_t>& v, int16_t x) {
  v.push_back(static_cast<uint8_t>(x & 0xFF));
  v.push_back(static_cast<uint8_t>((static_cast<uint16_t>(x) >> 8) & 0xFF));
}

std::vector<uint8_t> vector_event(uint8_t id, int16_t x, int16_t y, int16_t z) {
  std::vector<uint8_t> e{id};
  put16(e, x);
  put16(e, y);
  put16(e, z);
  e.push_back(3);  // status: high accuracy
  return e;
}

struct FakeBhi {
  uint8_t product_id = 0x83;
  uint16_t rom = 0x2DAD;
  bool start_on_run = true;  // sends "initialized" when the CPU is started
  bool ack_params = true;
  int nack_upload_write = -1;  // NACK the n-th write to the upload port
  std::array<uint8_t, 256> regs{};
  std::vector<uint8_t> received;  // upload port bytes, bus order
  int upload_writes = 0;
  bool reset_requested = false;
  bool cpu_started = false;
  std::deque<uint8_t> fifo;
  std::vector<uint8_t> transfer;
  size_t transfer_read = 0;
  size_t page = 0;
  std::map<uint8_t, std::array<uint8_t, 8>> sensor_params;
  std::vector<std::pair<uint8_t, size_t>> reads;

  uint32_t upload_crc() const {
    std::vector<uint8_t> file(received.size());
    for (size_t w = 0; w + 4 <= received.size(); w += 4)
      for (size_t k = 0; k < 4; ++k) file[w + k] = received[w + 3 - k];
    return crc32_zlib(file.data(), file.size());
  }
  void push(const std::vector<uint8_t>& e) { fifo.insert(fifo.end(), e.begin(), e.end()); }
  bool int_level() const { return !fifo.empty(); }

  bool write(uint8_t reg, const uint8_t* d, size_t n) {
    if (reg == 0x96) {
      if (upload_writes++ == nack_upload_write) return false;
      received.insert(received.end(), d, d + n);
      return true;
    }
    for (size_t i = 0; i < n; ++i) store(static_cast<uint8_t>(reg + i), d[i]);
    return true;
  }
  void store(uint8_t reg, uint8_t v) {
    regs[reg] = v;
    if (reg == 0x9B && v == 1) reset_requested = true;
    if (reg == 0x34 && (v & 1) && !cpu_started) {
      cpu_started = true;
      if (start_on_run) push({254, 16, 0, 0});
    }
    if (reg == 0x64) {
      if (v & 0x80) {
        if (regs[0x54] == 3) {
          std::array<uint8_t, 8> p{};
          std::memcpy(p.data(), &regs[0x5C], 8);
          sensor_params[static_cast<uint8_t>((v & 0x7F) - 0x40)] = p;
        }
        regs[0x3A] = ack_params ? v : 0;
      } else {
        regs[0x3A] = 0;
      }
    }
  }
  bool read(uint8_t reg, uint8_t* out, size_t n) {
    reads.emplace_back(reg, n);
    if (reg == 0x38 && transfer_read >= transfer.size()) {
      transfer.assign(fifo.begin(), fifo.end());
      fifo.clear();
      transfer_read = 0;
      page = 0;
    }
    for (size_t i = 0; i < n; ++i) out[i] = load(static_cast<uint8_t>(reg + i));
    return true;
  }
  uint8_t load(uint8_t reg) {
    if (reg < 50) {
      const size_t at = page * 50 + reg;
      const uint8_t v = at < transfer.size() ? transfer[at] : 0;
      transfer_read = std::max(transfer_read, at + 1);
      if (reg == 49) ++page;
      return v;
    }
    const size_t left = transfer.size() - std::min(transfer_read, transfer.size());
    switch (reg) {
      case 0x38: return static_cast<uint8_t>(left & 0xFF);
      case 0x39: return static_cast<uint8_t>(left >> 8);
      case 0x70: return static_cast<uint8_t>(rom & 0xFF);
      case 0x71: return static_cast<uint8_t>(rom >> 8);
      case 0x90: return product_id;
      case 0x97:
      case 0x98:
      case 0x99:
      case 0x9A: return static_cast<uint8_t>(upload_crc() >> (8 * (reg - 0x97)));
      default: return regs[reg];
    }
  }
};

mbot_bhi160b_bus_t bus_of(FakeBhi& chip) {
  mbot_bhi160b_bus_t bus;
  bus.ctx = &chip;
  bus.write = [](void* c, uint8_t r, const uint8_t* d, size_t n) { return static_cast<FakeBhi*>(c)->write(r, d, n); };
  bus.read = [](void* c, uint8_t r, uint8_t* o, size_t n) { return static_cast<FakeBhi*>(c)->read(r, o, n); };
  bus.int_asserted = [](void* c) { return static_cast<FakeBhi*>(c)->int_level(); };
  bus.delay_us = [](void*, uint32_t) {};
  return bus;
}

TEST(Bhi160bPatch, AcceptsAWellFormedHeaderAndNamesEachDefect) {
  auto img = make_patch(64, 1);
  mbot_bhi160b_patch_t p;
  ASSERT_EQ(mbot_bhi160b_patch_parse(img.data(), img.size(), &p), MBOT_BHI160B_PATCH_OK);
  EXPECT_EQ(p.payload_bytes, 64u);
  EXPECT_EQ(p.expected_rom, MBOT_BHI160B_ROM_DI03);
  EXPECT_EQ(p.crc, crc32_zlib(img.data() + 16, 64));

  EXPECT_EQ(mbot_bhi160b_patch_parse(nullptr, 0, &p), MBOT_BHI160B_PATCH_EMPTY);
  EXPECT_EQ(mbot_bhi160b_patch_parse(img.data(), 19, &p), MBOT_BHI160B_PATCH_TOO_SHORT);
  auto bad = img;
  bad[1] = 0x66;
  EXPECT_EQ(mbot_bhi160b_patch_parse(bad.data(), bad.size(), &p), MBOT_BHI160B_PATCH_BAD_MAGIC);
  EXPECT_EQ(mbot_bhi160b_patch_parse(img.data(), img.size() - 1, &p), MBOT_BHI160B_PATCH_BAD_LENGTH);
  bad = img;
  bad[3] = 0x10;  // bits 12:11 = 2: DI02
  EXPECT_EQ(mbot_bhi160b_patch_parse(bad.data(), bad.size(), &p), MBOT_BHI160B_PATCH_UNSUPPORTED_ROM);
  bad[3] = 0x00;  // any ROM
  ASSERT_EQ(mbot_bhi160b_patch_parse(bad.data(), bad.size(), &p), MBOT_BHI160B_PATCH_OK);
  EXPECT_EQ(p.expected_rom, 0u);
}

TEST(Bhi160bPatch, BusBytesReverseEveryWord) {
  auto img = make_patch(40, 2);
  mbot_bhi160b_patch_t p;
  ASSERT_EQ(mbot_bhi160b_patch_parse(img.data(), img.size(), &p), MBOT_BHI160B_PATCH_OK);
  uint8_t out[64];
  ASSERT_EQ(mbot_bhi160b_patch_bus_bytes(&p, 8, out, 18), 16u);  // whole words only
  for (size_t i = 0; i < 16; ++i) EXPECT_EQ(out[i], img[16 + 8 + (i / 4) * 4 + 3 - i % 4]);
  EXPECT_EQ(mbot_bhi160b_patch_bus_bytes(&p, 40, out, 64), 0u);
  EXPECT_EQ(mbot_bhi160b_patch_bus_bytes(&p, 2, out, 64), 0u);
}

TEST(Bhi160bParse, EventsOfEveryKnownSizeAndTheScale) {
  std::vector<uint8_t> s{0};  // padding
  auto g = vector_event(4, 100, -200, 32767);
  auto a = vector_event(1, 0, 0, 8192);
  s.insert(s.end(), g.begin(), g.end());
  s.insert(s.end(), {252, 0x10, 0x27});  // timestamp LSW
  s.insert(s.end(), {254, 12, 4, 0});    // meta: FIFO overflow
  s.insert(s.end(), a.begin(), a.end());
  auto gw = vector_event(36, 10, 20, 30);  // gyro, wake-up FIFO
  s.insert(s.end(), gw.begin(), gw.end());
  std::vector<uint8_t> q(11, 0);
  q[0] = 15;  // game rotation vector
  s.insert(s.end(), q.begin(), q.end());
  mbot_bhi160b_events_t ev{};
  size_t used = 0;
  EXPECT_EQ(mbot_bhi160b_parse(s.data(), s.size(), &ev, &used), MBOT_BHI160B_PARSE_ALL);
  EXPECT_EQ(used, s.size());
  EXPECT_EQ(ev.gyro_count, 2u);
  EXPECT_EQ(ev.gyro_sum[2], 32767 + 30);
  EXPECT_EQ(ev.accel_count, 1u);
  EXPECT_EQ(ev.timestamp_events, 1u);
  EXPECT_EQ(ev.meta_events, 1u);
  EXPECT_EQ(ev.fifo_overflows, 1u);
  EXPECT_EQ(ev.other_events, 1u);
  EXPECT_EQ(ev.padding_bytes, 1u);
  // Full scale is the dynamic range: 8192 of 32768 at 4 g is 1 g; 32768 at 500 dps is 500 dps.
  EXPECT_NEAR(mbot_bhi160b_accel_mps2(8192.0f, 4), 9.80665f, 1e-5f);
  EXPECT_NEAR(mbot_bhi160b_gyro_radps(32768.0f, 500), 500.0f * 3.14159265f / 180.0f, 1e-5f);
}

TEST(Bhi160bParse, CutEventsAndUnknownIdsStopWithoutMisparsing) {
  auto g = vector_event(4, 1, 2, 3);
  mbot_bhi160b_events_t ev{};
  size_t used = 0;
  for (size_t cut = 1; cut < g.size(); ++cut) {
    EXPECT_EQ(mbot_bhi160b_parse(g.data(), cut, &ev, &used), MBOT_BHI160B_PARSE_INCOMPLETE);
    EXPECT_EQ(used, 0u);
  }
  EXPECT_EQ(ev.gyro_count, 0u);
  std::vector<uint8_t> s = g;
  s.push_back(99);  // no known size
  s.insert(s.end(), g.begin(), g.end());
  EXPECT_EQ(mbot_bhi160b_parse(s.data(), s.size(), &ev, &used), MBOT_BHI160B_PARSE_UNKNOWN_ID);
  EXPECT_EQ(used, g.size());
  EXPECT_EQ(ev.gyro_count, 1u);
}

class Bhi160bStart : public ::testing::Test {
 protected:
  FakeBhi chip;
  mbot_bhi160b_bus_t bus = bus_of(chip);
  mbot_bhi160b_t dev{};
};

TEST_F(Bhi160bStart, UploadsThePayloadWordReversedChecksTheCrcAndConfigures) {
  auto img = make_patch(1000, 3);
  ASSERT_EQ(mbot_bhi160b_start(&dev, &bus, img.data(), img.size(), nullptr), MBOT_BHI160B_OK);
  EXPECT_TRUE(chip.reset_requested);
  EXPECT_TRUE(chip.cpu_started);
  ASSERT_EQ(chip.received.size(), 1000u);
  for (size_t i = 0; i < 1000; ++i) ASSERT_EQ(chip.received[i], img[16 + (i / 4) * 4 + 3 - i % 4]);
  EXPECT_EQ(dev.crc_chip, dev.crc_expected);
  ASSERT_EQ(chip.sensor_params.count(1), 1u);
  ASSERT_EQ(chip.sensor_params.count(4), 1u);
  const auto& gyro = chip.sensor_params[4];
  EXPECT_EQ(gyro[0] | (gyro[1] << 8), 100);  // Hz
  EXPECT_EQ(gyro[6] | (gyro[7] << 8), 500);  // dps
  const auto& accel = chip.sensor_params[1];
  EXPECT_EQ(accel[6] | (accel[7] << 8), 4);  // g
  EXPECT_EQ(chip.regs[0x64], 0u);            // request cleared after the acknowledge
}

TEST_F(Bhi160bStart, ABadCrcNeverStartsTheCpu) {
  auto img = make_patch(256, 4, /*bad_crc=*/true);
  EXPECT_EQ(mbot_bhi160b_start(&dev, &bus, img.data(), img.size(), nullptr), MBOT_BHI160B_CRC_MISMATCH);
  EXPECT_EQ(chip.received.size(), 256u);
  EXPECT_FALSE(chip.cpu_started);
  EXPECT_EQ(chip.regs[0x34], 0u);
  EXPECT_NE(dev.crc_chip, dev.crc_expected);
  mbot_board_imu_t s;
  EXPECT_FALSE(mbot_bhi160b_poll(&dev));
  EXPECT_FALSE(mbot_bhi160b_sample(&dev, &s));
}

TEST_F(Bhi160bStart, RefusalsBeforeAnyUpload) {
  EXPECT_EQ(mbot_bhi160b_start(&dev, &bus, nullptr, 0, nullptr), MBOT_BHI160B_NO_PATCH);
  auto img = make_patch(64, 5);
  img[0] = 0;
  EXPECT_EQ(mbot_bhi160b_start(&dev, &bus, img.data(), img.size(), nullptr), MBOT_BHI160B_PATCH_INVALID);
  img = make_patch(64, 5);
  chip.rom = MBOT_BHI160B_ROM_DI01;
  EXPECT_EQ(mbot_bhi160b_start(&dev, &bus, img.data(), img.size(), nullptr), MBOT_BHI160B_ROM_MISMATCH);
  chip.product_id = 0x81;
  EXPECT_EQ(mbot_bhi160b_start(&dev, &bus, img.data(), img.size(), nullptr), MBOT_BHI160B_NOT_FOUND);
  EXPECT_TRUE(chip.received.empty());
  EXPECT_FALSE(chip.reset_requested);
}

TEST_F(Bhi160bStart, FailuresAfterTheUploadAreNamed) {
  auto img = make_patch(128, 6);
  chip.nack_upload_write = 2;
  EXPECT_EQ(mbot_bhi160b_start(&dev, &bus, img.data(), img.size(), nullptr), MBOT_BHI160B_BUS_ERROR);
  FakeBhi silent;
  silent.start_on_run = false;
  mbot_bhi160b_bus_t b2 = bus_of(silent);
  EXPECT_EQ(mbot_bhi160b_start(&dev, &b2, img.data(), img.size(), nullptr), MBOT_BHI160B_NOT_STARTED);
  FakeBhi deaf;
  deaf.ack_params = false;
  mbot_bhi160b_bus_t b3 = bus_of(deaf);
  EXPECT_EQ(mbot_bhi160b_start(&dev, &b3, img.data(), img.size(), nullptr), MBOT_BHI160B_CONFIG_FAILED);
}

TEST_F(Bhi160bStart, PollsReadTheWindowBoundedAndSamplesAverage) {
  auto img = make_patch(64, 7);
  mbot_bhi160b_config_t cfg = mbot_bhi160b_default_config();
  cfg.max_bytes_per_poll = 60;
  ASSERT_EQ(mbot_bhi160b_start(&dev, &bus, img.data(), img.size(), &cfg), MBOT_BHI160B_OK);
  mbot_board_imu_t s{};
  EXPECT_FALSE(mbot_bhi160b_sample(&dev, &s));  // nothing yet
  // 15 gyro events (120 bytes): a transfer read across three windows, in two polls.
  for (int i = 0; i < 15; ++i) chip.push(vector_event(4, 0, 0, static_cast<int16_t>(100 * i)));
  chip.reads.clear();
  ASSERT_TRUE(mbot_bhi160b_poll(&dev));
  EXPECT_EQ(dev.transfer_left, 60u);
  size_t window_bytes = 0;
  for (auto [reg, n] : chip.reads) {
    if (reg < 50) {
      EXPECT_LE(reg + n, 50u);
      window_bytes += n;
    }
  }
  EXPECT_EQ(window_bytes, 60u);
  ASSERT_TRUE(mbot_bhi160b_poll(&dev));
  EXPECT_EQ(dev.transfer_left, 0u);
  ASSERT_TRUE(mbot_bhi160b_sample(&dev, &s));
  const float mean_raw = 100.0f * 7.0f;  // mean of 0, 100, ..., 1400
  EXPECT_NEAR(s.gyro_radps[2], mbot_bhi160b_gyro_radps(mean_raw, 500), 1e-6f);
  EXPECT_EQ(dev.stats.events.gyro_count, 15u);
  // No new events: the previous sample stands for stale_polls polls, then is refused.
  for (uint16_t i = 0; i < cfg.stale_polls; ++i) {
    ASSERT_TRUE(mbot_bhi160b_poll(&dev));
    EXPECT_TRUE(mbot_bhi160b_sample(&dev, &s));
  }
  ASSERT_TRUE(mbot_bhi160b_poll(&dev));
  EXPECT_FALSE(mbot_bhi160b_sample(&dev, &s));
}

TEST_F(Bhi160bStart, AnUnknownIdDropsTheRestOfItsTransferOnly) {
  auto img = make_patch(64, 9);
  ASSERT_EQ(mbot_bhi160b_start(&dev, &bus, img.data(), img.size(), nullptr), MBOT_BHI160B_OK);
  chip.push(vector_event(4, 0, 0, 1000));
  chip.push({99, 1, 2, 3});                // no known size: the rest cannot be parsed
  chip.push(vector_event(4, 0, 0, 5000));  // lost with it
  ASSERT_TRUE(mbot_bhi160b_poll(&dev));
  EXPECT_EQ(dev.transfer_left, 0u);  // the transfer is still read to its end
  EXPECT_EQ(dev.stats.unknown_id_stops, 1u);
  mbot_board_imu_t s{};
  ASSERT_TRUE(mbot_bhi160b_sample(&dev, &s));
  EXPECT_NEAR(s.gyro_radps[2], mbot_bhi160b_gyro_radps(1000.0f, 500), 1e-6f);
  chip.push(vector_event(4, 0, 0, 2000));  // the next transfer parses normally
  ASSERT_TRUE(mbot_bhi160b_poll(&dev));
  ASSERT_TRUE(mbot_bhi160b_sample(&dev, &s));
  EXPECT_NEAR(s.gyro_radps[2], mbot_bhi160b_gyro_radps(2000.0f, 500), 1e-6f);
  EXPECT_EQ(dev.stats.events.gyro_count, 2u);
}

TEST_F(Bhi160bStart, SameEventsWhateverTheReadBudget) {
  auto img = make_patch(64, 8);
  std::vector<std::vector<uint8_t>> events;
  std::mt19937 rng(8);
  for (int i = 0; i < 40; ++i) {
    const auto v = [&] { return static_cast<int16_t>(rng() % 20000) - 10000; };
    events.push_back(vector_event(i % 3 == 0 ? 1 : 4, v(), v(), v()));
    if (i % 5 == 0) events.push_back({252, static_cast<uint8_t>(i), 0});
  }
  mbot_bhi160b_events_t reference{};
  bool first = true;
  for (uint16_t budget : {1, 7, 13, 50, 51, 200, 1000}) {
    FakeBhi c;
    mbot_bhi160b_bus_t b = bus_of(c);
    mbot_bhi160b_config_t cfg = mbot_bhi160b_default_config();
    cfg.max_bytes_per_poll = budget;
    ASSERT_EQ(mbot_bhi160b_start(&dev, &b, img.data(), img.size(), &cfg), MBOT_BHI160B_OK);
    for (auto& e : events) c.push(e);
    for (int i = 0; i < 2000 && (c.int_level() || dev.transfer_left > 0); ++i) ASSERT_TRUE(mbot_bhi160b_poll(&dev));
    const auto& got = dev.stats.events;
    if (first) {
      reference = got;
      first = false;
      EXPECT_EQ(got.gyro_count + got.accel_count, 40u);
      EXPECT_EQ(got.timestamp_events, 8u);
    }
    EXPECT_EQ(std::memcmp(&got, &reference, sizeof got), 0) << "budget " << budget;
    EXPECT_EQ(dev.stats.unknown_id_stops, 0u);
  }
}

}  // namespace
