#include "sim/rplidar/pseudo_terminal.hpp"

#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace botlab::sim::rplidar {

PseudoTerminal::~PseudoTerminal() { close(); }

bool PseudoTerminal::open(const std::string& link_path, std::string* error) {
  close();
  char name[256];
  termios raw{};
  cfmakeraw(&raw);  // no echo of the device's bytes back to it
  if (openpty(&master_, &slave_, name, &raw, nullptr) != 0) {
    *error = std::string("openpty: ") + std::strerror(errno);
    master_ = slave_ = -1;
    return false;
  }
  fcntl(master_, F_SETFL, fcntl(master_, F_GETFL) | O_NONBLOCK);
  fcntl(master_, F_SETFD, FD_CLOEXEC);
  fcntl(slave_, F_SETFD, FD_CLOEXEC);
  path_ = name;
  link_ = link_path;
  if (!link_.empty()) {
    ::unlink(link_.c_str());
    if (::symlink(path_.c_str(), link_.c_str()) != 0) {
      *error = "symlink " + link_ + " -> " + path_ + ": " + std::strerror(errno);
      close();
      return false;
    }
  }
  return true;
}

void PseudoTerminal::close() {
  if (master_ < 0) return;
  if (!link_.empty()) ::unlink(link_.c_str());
  ::close(master_);
  ::close(slave_);
  master_ = slave_ = -1;
}

size_t PseudoTerminal::read_some(uint8_t* buf, size_t cap) {
  if (master_ < 0) return 0;
  const ssize_t n = ::read(master_, buf, cap);
  return n > 0 ? static_cast<size_t>(n) : 0;
}

size_t PseudoTerminal::write_some(const uint8_t* data, size_t len) {
  if (master_ < 0 || len == 0) return 0;
  const ssize_t n = ::write(master_, data, len);
  return n > 0 ? static_cast<size_t>(n) : 0;
}

}  // namespace botlab::sim::rplidar
