#pragma once
// The lidar's serial device: a USB serial adapter (/dev/ttyUSB0) or, in tests, a pseudo-terminal.
// Raw 8N1, no flow control, non-blocking, exclusive, at any baud rate (termios2, so the A2's
// 256000 works as well as the A1's 115200), with the DTR line under control (the A1's adapter
// drives the motor enable from it). "The device went away" is a state, not an error to die of.
#include <cstddef>
#include <cstdint>
#include <string>

namespace botlab::rplidar {

enum class IoStatus {
  kOk,          // bytes moved (possibly 0)
  kWouldBlock,  // nothing to read / no room to write now
  kClosed       // the device is gone (unplugged, hung up); the port is closed
};

struct IoResult {
  IoStatus status = IoStatus::kOk;
  size_t bytes = 0;
  std::string error;  // why, for kClosed
};

class SerialDevice {
 public:
  SerialDevice() = default;
  SerialDevice(const SerialDevice&) = delete;
  SerialDevice& operator=(const SerialDevice&) = delete;
  ~SerialDevice();

  // Opens path raw at `baud` (> 0) both ways, non-blocking, exclusive, input and output flushed.
  // False with a message in *error when it cannot be opened, is not a terminal, or refuses the
  // rate. A symlink is resolved again at every open. Closes a port already open first.
  bool open(const std::string& path, int baud, std::string* error);
  void close();
  bool is_open() const { return fd_ >= 0; }
  int fd() const { return fd_; }

  IoResult read_some(uint8_t* buf, size_t cap);
  // Writes all of data within timeout_ms (the requests are a few bytes); kClosed on failure.
  IoResult write_all(const uint8_t* data, size_t len, int timeout_ms = 200);
  // Discards bytes received but not read yet.
  void flush_input();

  // Asserts (true) or clears (false) DTR. False with *error where the device has no modem
  // lines (a pseudo-terminal) or the ioctl fails.
  bool set_dtr(bool asserted, std::string* error);

 private:
  IoResult closed_because(const std::string& what, int err);
  int fd_ = -1;
};

}  // namespace botlab::rplidar
