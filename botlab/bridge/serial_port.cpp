#include "botlab/bridge/serial_port.hpp"

#include <fcntl.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <optional>

namespace botlab::bridge {
namespace {

std::optional<speed_t> termios_speed(int baud) {
  switch (baud) {
    case 50: return B50;
    case 75: return B75;
    case 110: return B110;
    case 134: return B134;
    case 150: return B150;
    case 200: return B200;
    case 300: return B300;
    case 600: return B600;
    case 1200: return B1200;
    case 1800: return B1800;
    case 2400: return B2400;
    case 4800: return B4800;
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 576000: return B576000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 1152000: return B1152000;
    case 1500000: return B1500000;
    case 2000000: return B2000000;
    case 2500000: return B2500000;
    case 3000000: return B3000000;
    case 3500000: return B3500000;
    case 4000000: return B4000000;
    default: return std::nullopt;
  }
}

std::string describe(const std::string& what, int err) { return what + ": " + std::strerror(err); }

}  // namespace

bool is_supported_baud(int baud) { return termios_speed(baud).has_value(); }

SerialPort::~SerialPort() { close(); }

void SerialPort::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool SerialPort::open(const std::string& path, int baud, std::string* error) {
  close();
  const auto speed = termios_speed(baud);
  if (!speed) {
    *error = "unsupported baud rate " + std::to_string(baud);
    return false;
  }
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    *error = describe("open " + path, errno);
    return false;
  }
  termios tio{};
  if (tcgetattr(fd, &tio) != 0) {
    *error = describe(path + " is not a serial device (tcgetattr)", errno);
    ::close(fd);
    return false;
  }
  cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;  // ignore modem lines, enable the receiver
  tio.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS | CSTOPB);
  tio.c_cc[VMIN] = 1;  // with O_NONBLOCK: "no data" is EAGAIN, and a read of 0 means hang-up
  tio.c_cc[VTIME] = 0;
  if (cfsetispeed(&tio, *speed) != 0 || cfsetospeed(&tio, *speed) != 0 || tcsetattr(fd, TCSANOW, &tio) != 0) {
    *error = describe("configure " + path, errno);
    ::close(fd);
    return false;
  }
  // A second bridge on the same port would split the byte stream between the two. (Root may
  // still open it: TIOCEXCL does not bind CAP_SYS_ADMIN.)
  ioctl(fd, TIOCEXCL);
  tcflush(fd, TCIOFLUSH);  // bytes from before this session are not ours to parse
  fd_ = fd;
  return true;
}

IoResult SerialPort::closed_because(const char* what, int err) {
  close();
  return {IoStatus::kClosed, 0, err == 0 ? std::string(what) : describe(what, err)};
}

IoResult SerialPort::read_some(uint8_t* buf, size_t cap) {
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

IoResult SerialPort::write_some(const uint8_t* data, size_t len) {
  if (fd_ < 0) return {IoStatus::kClosed, 0, "not open"};
  if (len == 0) return {};
  for (;;) {
    const ssize_t n = ::write(fd_, data, len);
    if (n >= 0) return {IoStatus::kOk, static_cast<size_t>(n), ""};
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return {IoStatus::kWouldBlock, 0, ""};
    return closed_because("write", errno);
  }
}

}  // namespace botlab::bridge
