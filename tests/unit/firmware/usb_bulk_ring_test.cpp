// The USB board layer's pure parts: the double-buffered bulk endpoint book-keeping (buffer order,
// PIDs, completion order, zero-length packets, OUT flow control) and the byte rings.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "mbot_usb/bulk.h"
#include "mbot_usb/ring.h"

namespace {

TEST(UsbBulk, DoubleBufferedArmsAlternatelyWithAlternatingPids) {
  mbot_usb_bulk_t b;
  mbot_usb_bulk_reset(&b, 2);
  uint8_t buf = 9, pid = 9;
  ASSERT_TRUE(mbot_usb_bulk_arm(&b, 64, &buf, &pid));
  EXPECT_EQ(buf, 0);
  EXPECT_EQ(pid, 0);
  ASSERT_TRUE(mbot_usb_bulk_arm(&b, 10, &buf, &pid));
  EXPECT_EQ(buf, 1);
  EXPECT_EQ(pid, 1);
  EXPECT_FALSE(mbot_usb_bulk_arm(&b, 10, &buf, &pid)) << "two buffers only";
  // The controller finishes buffer 0 first: buffer 1 showing done first is not taken.
  EXPECT_EQ(mbot_usb_bulk_take_done(&b, 0x1), -1);
  EXPECT_EQ(mbot_usb_bulk_take_done(&b, 0x2), 0);
  EXPECT_EQ(mbot_usb_bulk_take_done(&b, 0x2), -1) << "buffer 1 still available";
  ASSERT_TRUE(mbot_usb_bulk_arm(&b, 5, &buf, &pid));
  EXPECT_EQ(buf, 0);
  EXPECT_EQ(pid, 0);
  EXPECT_EQ(mbot_usb_bulk_take_done(&b, 0x0), 1);
  EXPECT_EQ(mbot_usb_bulk_take_done(&b, 0x0), 0);
  EXPECT_EQ(mbot_usb_bulk_take_done(&b, 0x0), -1) << "nothing armed";
}

TEST(UsbBulk, PidsContinueAcrossManyPacketsAndResetToData0) {
  mbot_usb_bulk_t b;
  mbot_usb_bulk_reset(&b, 2);
  std::vector<int> pids, buffers;
  for (int i = 0; i < 7; ++i) {
    uint8_t buf, pid;
    ASSERT_TRUE(mbot_usb_bulk_arm(&b, 64, &buf, &pid));
    pids.push_back(pid);
    buffers.push_back(buf);
    ASSERT_EQ(mbot_usb_bulk_take_done(&b, 0), buf);
  }
  EXPECT_EQ(pids, (std::vector<int>{0, 1, 0, 1, 0, 1, 0}));
  EXPECT_EQ(buffers, (std::vector<int>{0, 1, 0, 1, 0, 1, 0}));
  mbot_usb_bulk_reset(&b, 2);
  uint8_t buf, pid;
  ASSERT_TRUE(mbot_usb_bulk_arm(&b, 1, &buf, &pid));
  EXPECT_EQ(buf, 0);
  EXPECT_EQ(pid, 0);
}

TEST(UsbBulk, SingleBufferedUsesBufferZeroOnly) {
  mbot_usb_bulk_t b;
  mbot_usb_bulk_reset(&b, 1);
  uint8_t buf, pid;
  ASSERT_TRUE(mbot_usb_bulk_arm(&b, 3, &buf, &pid));
  EXPECT_FALSE(mbot_usb_bulk_can_arm(&b));
  EXPECT_EQ(mbot_usb_bulk_take_done(&b, 0), 0);
  ASSERT_TRUE(mbot_usb_bulk_arm(&b, 3, &buf, &pid));
  EXPECT_EQ(buf, 0);
  EXPECT_EQ(pid, 1);
}

TEST(UsbBulk, InPlanSendsAZeroLengthPacketAfterAFullOneThatEmptiedTheQueue) {
  mbot_usb_bulk_t b;
  mbot_usb_bulk_reset(&b, 2);
  uint16_t len = 99;
  EXPECT_FALSE(mbot_usb_bulk_in_plan(&b, 0, 64, &len)) << "nothing to send";
  ASSERT_TRUE(mbot_usb_bulk_in_plan(&b, 100, 64, &len));
  EXPECT_EQ(len, 64);
  uint8_t buf, pid;
  mbot_usb_bulk_arm(&b, len, &buf, &pid);
  ASSERT_TRUE(mbot_usb_bulk_in_plan(&b, 0, 64, &len));
  EXPECT_EQ(len, 0) << "ZLP ends the transfer";
  mbot_usb_bulk_arm(&b, len, &buf, &pid);
  EXPECT_FALSE(mbot_usb_bulk_in_plan(&b, 0, 64, &len)) << "both buffers out";
  mbot_usb_bulk_take_done(&b, 0);
  mbot_usb_bulk_take_done(&b, 0);
  EXPECT_FALSE(mbot_usb_bulk_in_plan(&b, 0, 64, &len)) << "one ZLP only";
  ASSERT_TRUE(mbot_usb_bulk_in_plan(&b, 10, 64, &len));
  EXPECT_EQ(len, 10);
}

TEST(UsbBulk, OutArmsOnlyWhileTheRingHoldsEveryArmedBuffer) {
  mbot_usb_bulk_t b;
  mbot_usb_bulk_reset(&b, 2);
  EXPECT_FALSE(mbot_usb_bulk_out_may_arm(&b, 63, 64));
  EXPECT_TRUE(mbot_usb_bulk_out_may_arm(&b, 64, 64));
  uint8_t buf, pid;
  mbot_usb_bulk_arm(&b, 64, &buf, &pid);
  EXPECT_FALSE(mbot_usb_bulk_out_may_arm(&b, 127, 64)) << "room for the armed one and one more";
  EXPECT_TRUE(mbot_usb_bulk_out_may_arm(&b, 128, 64));
  mbot_usb_bulk_arm(&b, 64, &buf, &pid);
  EXPECT_FALSE(mbot_usb_bulk_out_may_arm(&b, 4096, 64));
}

TEST(Ring, RefusesWholeWritesThatDoNotFitAndCountsThem) {
  uint8_t storage[8];
  mbot_ring_t r;
  ASSERT_TRUE(mbot_ring_init(&r, storage, 8));
  const uint8_t six[6] = {1, 2, 3, 4, 5, 6};
  ASSERT_TRUE(mbot_ring_write(&r, six, 6));
  EXPECT_FALSE(mbot_ring_write(&r, six, 3));
  EXPECT_EQ(r.refused_writes, 1u);
  EXPECT_EQ(r.refused_bytes, 3u);
  EXPECT_EQ(mbot_ring_used(&r), 6u) << "nothing of the refused write went in";
  ASSERT_TRUE(mbot_ring_write(&r, six, 2));
  EXPECT_EQ(mbot_ring_free(&r), 0u);
  uint8_t out[16];
  ASSERT_EQ(mbot_ring_read(&r, out, sizeof out), 8u);
  EXPECT_EQ(std::vector<uint8_t>(out, out + 8), (std::vector<uint8_t>{1, 2, 3, 4, 5, 6, 1, 2}));
}

TEST(Ring, KeepsOrderAcrossIndexWrap) {
  uint8_t storage[16];
  mbot_ring_t r;
  ASSERT_TRUE(mbot_ring_init(&r, storage, 16));
  r.head = r.tail = 0xFFFFFFF0u;  // indices about to wrap
  std::vector<uint8_t> got;
  uint8_t next = 0;
  for (int round = 0; round < 10; ++round) {
    uint8_t chunk[5];
    for (auto& c : chunk) c = next++;
    ASSERT_TRUE(mbot_ring_write(&r, chunk, 5));
    uint8_t out[4];
    const size_t n = mbot_ring_read(&r, out, 4);
    got.insert(got.end(), out, out + n);
  }
  uint8_t out[64];
  const size_t n = mbot_ring_read(&r, out, sizeof out);
  got.insert(got.end(), out, out + n);
  ASSERT_EQ(got.size(), 50u);
  for (size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i], uint8_t(i));
}

TEST(Ring, RejectsCapacitiesThatAreNotPowersOfTwo) {
  uint8_t storage[12];
  mbot_ring_t r;
  EXPECT_FALSE(mbot_ring_init(&r, storage, 12));
  EXPECT_FALSE(mbot_ring_write(&r, storage, 1));
  EXPECT_EQ(mbot_ring_free(&r), 0u);
  EXPECT_FALSE(mbot_ring_init(&r, nullptr, 8));
}

}  // namespace
