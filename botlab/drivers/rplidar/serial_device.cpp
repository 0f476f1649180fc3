// termios2 (asm/termbits.h) sets any baud rate with BOTHER; it cannot be mixed with <termios.h>
// in one file, so this file uses only the kernel's definitions.
#include "botlab/drivers/rplidar/serial_device.hpp"

#include <asm/termbits.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

namespace botlab::rplidar {
namespace {

std::string describe(const std::string& what, int err) { return what + ": " + std::strerror(err); }

}  // namespace

SerialDevice::~SerialDevice() { close(); }

void SerialDevice::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool SerialDevice::open(const std::string& path, int baud, std::string* error) {
  close();
  if (baud <= 0) {
    *error = "baud rate must be > 0";
    return false;
  }
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    *error = describe("open " + path, errno);
    return false;
  }
  struct termios2 tio {};
  if (ioctl(fd, TCGETS2, &tio) != 0) {
    *error = describe(path + " is not a serial device (TCGETS2)", errno);
    ::close(fd);
    return false;
  }
  // Raw mode (what cfmakeraw does), 8N1, receiver on, modem status lines ignored, no flow control.
  tio.c_iflag &=
      ~static_cast<tcflag_t>(IGNBRK | BRKINT | PARMRK | ISTRIP | INLCR | IGNCR | ICRNL | IXON | IXOFF | IXANY);
  tio.c_oflag &= ~static_cast<tcflag_t>(OPOST);
  tio.c_lflag &= ~static_cast<tcflag_t>(ECHO | ECHONL | ICANON | ISIG | IEXTEN);
  tio.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS | CBAUD);
  tio.c_cflag |= CS8 | CREAD | CLOCAL | BOTHER;
  tio.c_ispeed = static_cast<speed_t>(baud);
  tio.c_ospeed = static_cast<speed_t>(baud);
  tio.c_cc[VMIN] = 1;  // with O_NONBLOCK: no data is EAGAIN, a read of 0 is a hang-up
  tio.c_cc[VTIME] = 0;
  if (ioctl(fd, TCSETS2, &tio) != 0) {
    *error = describe("configure " + path + " at " + std::to_string(baud) + " baud", errno);
    ::close(fd);
    return false;
  }
  ioctl(fd, TIOCEXCL);           // a second reader would split the byte stream
  ioctl(fd, TCFLSH, TCIOFLUSH);  // bytes from before this session are not ours
  fd_ = fd;
  return true;
}

IoResult SerialDevice::closed_because(const std::string& what, int err) {
  close();
  return {IoStatus::kClosed, 0, err == 0 ? what : describe(what, err)};
}

IoResult SerialDevice::read_some(uint8_t* buf, size_t cap) {
  if (fd_ < 0) return {IoStatus::kClosed, 0, "not open"};
  for (;;) {
    const ssize_t n = ::read(fd_, buf, cap);
    if (n > 0) return {IoStatus::kOk, static_cast<size_t>(n), ""};
    if (n == 0) return cap == 0 ? IoResult{} : closed_because("device hung up", 0);
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return {IoStatus::kWouldBlock, 0, ""};
    return closed_because("read", errno);
  }
}

IoResult SerialDevice::write_all(const uint8_t* data, size_t len, int timeout_ms) {
  if (fd_ < 0) return {IoStatus::kClosed, 0, "not open"};
  size_t done = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (done < len) {
    const ssize_t n = ::write(fd_, data + done, len - done);
    if (n > 0) {
      done += static_cast<size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) return closed_because("write", errno);
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return closed_because("write timed out", 0);
    pollfd p{fd_, POLLOUT, 0};
    poll(&p, 1, static_cast<int>(left.count()));
  }
  return {IoStatus::kOk, done, ""};
}

void SerialDevice::flush_input() {
  if (fd_ >= 0) ioctl(fd_, TCFLSH, TCIFLUSH);
}

bool SerialDevice::set_dtr(bool asserted, std::string* error) {
  if (fd_ < 0) {
    *error = "not open";
    return false;
  }
  int bits = TIOCM_DTR;
  if (ioctl(fd_, asserted ? TIOCMBIS : TIOCMBIC, &bits) != 0) {
    *error = describe(std::string(asserted ? "set" : "clear") + " DTR", errno);
    return false;
  }
  return true;
}

}  // namespace botlab::rplidar
