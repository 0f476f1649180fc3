#pragma once
// The emulated device's end of a pseudo-terminal: the host program opens the terminal side by
// its path (/dev/pts/N) or through a symlink that stands for a udev name (/dev/rplidar). Closing
// it closes both sides and removes the symlink: to the host, the device was unplugged; opening
// again makes a new terminal, as a replugged USB adapter gets a new device.
#include <cstddef>
#include <cstdint>
#include <string>

namespace botlab::sim::rplidar {

class PseudoTerminal {
 public:
  PseudoTerminal() = default;
  PseudoTerminal(const PseudoTerminal&) = delete;
  PseudoTerminal& operator=(const PseudoTerminal&) = delete;
  ~PseudoTerminal();

  // Opens a raw pseudo-terminal; with a non-empty link_path, (re)creates that symlink to it.
  bool open(const std::string& link_path, std::string* error);
  void close();
  bool is_open() const { return master_ >= 0; }
  int fd() const { return master_; }
  const std::string& path() const { return path_; }  // the terminal side, /dev/pts/N

  // What the host wrote (non-blocking; 0 when nothing). Never fails: the host not having the
  // terminal open is not an error for the device.
  size_t read_some(uint8_t* buf, size_t cap);
  // As much as the terminal takes now (non-blocking).
  size_t write_some(const uint8_t* data, size_t len);

 private:
  int master_ = -1;
  int slave_ = -1;
  std::string path_;
  std::string link_;
};

}  // namespace botlab::sim::rplidar
