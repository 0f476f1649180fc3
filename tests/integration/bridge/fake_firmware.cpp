#include "fake_firmware.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <chrono>
#include <cstring>

#include "mbot_protocol/frame.h"

namespace botlab::bridge::testing {

FakeFirmware::FakeFirmware(std::string device_path) : path_(std::move(device_path)) {
  mbot_parser_init(&parser_);
  char name[256];
  termios raw{};
  cfmakeraw(&raw);  // raw from the start: no echo of what the fake firmware writes
  if (openpty(&master_, &slave_, name, &raw, nullptr) != 0) {
    ADD_FAILURE() << "openpty failed: " << std::strerror(errno);
    return;
  }
  fcntl(master_, F_SETFL, fcntl(master_, F_GETFL) | O_NONBLOCK);
  unlink(path_.c_str());
  if (symlink(name, path_.c_str()) != 0) ADD_FAILURE() << "symlink failed: " << std::strerror(errno);
}

FakeFirmware::~FakeFirmware() { unplug(); }

void FakeFirmware::unplug() {
  if (master_ < 0) return;  // unplugged already: the path may belong to a new board by now
  close(master_);
  close(slave_);
  master_ = slave_ = -1;
  unlink(path_.c_str());
}

void FakeFirmware::write(const std::vector<uint8_t>& bytes) {
  size_t done = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (done < bytes.size() && std::chrono::steady_clock::now() < deadline) {
    const ssize_t n = ::write(master_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<size_t>(n);
    } else if (n < 0 && errno != EAGAIN && errno != EINTR) {
      break;
    } else {
      pollfd p{master_, POLLOUT, 0};
      poll(&p, 1, 10);
    }
  }
  ASSERT_EQ(done, bytes.size()) << "the fake firmware could not write to the link";
}

void FakeFirmware::send_frame(uint16_t topic, const std::vector<uint8_t>& payload) {
  std::vector<uint8_t> frame(MBOT_FRAME_BYTES(payload.size()));
  ASSERT_EQ(mbot_frame_encode(topic, payload.data(), payload.size(), frame.data(), frame.size()), frame.size());
  write(frame);
}

void FakeFirmware::pump() {
  if (master_ < 0) return;
  uint8_t buf[1024];
  for (;;) {
    const ssize_t n = ::read(master_, buf, sizeof buf);
    if (n <= 0) return;  // EAGAIN: nothing more; EIO: the bridge has not opened its side yet
    const uint8_t* p = buf;
    size_t left = static_cast<size_t>(n);
    size_t used = 0;
    mbot_frame_view_t f;
    while (mbot_parser_feed(&parser_, p, left, &used, &f)) {
      received_.push_back({f.topic, std::vector<uint8_t>(f.payload, f.payload + f.payload_len)});
      p += used;
      left -= used;
    }
  }
}

size_t FakeFirmware::count(uint16_t topic) const {
  size_t n = 0;
  for (const auto& f : received_) n += f.topic == topic ? 1 : 0;
  return n;
}

}  // namespace botlab::bridge::testing
