#include "botlab/viewer/display_check.hpp"

#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <cstring>

#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

namespace botlab::viewer {
namespace {

// Connects a fresh socket to `addr` within timeout_ms; true on success.
bool try_connect(int family, int type, const sockaddr* addr, socklen_t len, int timeout_ms) {
  const int fd = ::socket(family, type | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) return false;
  bool ok = ::connect(fd, addr, len) == 0;
  if (!ok && errno == EINPROGRESS) {
    pollfd p{fd, POLLOUT, 0};
    if (::poll(&p, 1, timeout_ms) == 1) {
      int err = 0;
      socklen_t err_len = sizeof(err);
      ok = ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &err_len) == 0 && err == 0;
    }
  }
  ::close(fd);
  return ok;
}

bool unix_socket_accepts(const std::string& path, bool abstract_namespace) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  const std::size_t offset = abstract_namespace ? 1 : 0;  // abstract names start with a NUL byte
  if (path.size() + offset >= sizeof(addr.sun_path)) return false;
  std::memcpy(addr.sun_path + offset, path.data(), path.size());
  const auto len =
      static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + offset + path.size() + (abstract_namespace ? 0 : 1));
  return try_connect(AF_UNIX, SOCK_STREAM, reinterpret_cast<const sockaddr*>(&addr), len, 1000);
}

bool tcp_accepts(const std::string& host, int port) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  if (::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &found) != 0) return false;
  bool ok = false;
  for (addrinfo* a = found; a && !ok; a = a->ai_next) {
    ok = try_connect(a->ai_family, a->ai_socktype, a->ai_addr, a->ai_addrlen, 1000);
  }
  ::freeaddrinfo(found);
  return ok;
}

}  // namespace

std::optional<std::string> display_problem(const char* display, const char* wayland_display) {
  const std::string x = display ? display : "";
  if (!x.empty()) {
    const std::size_t colon = x.rfind(':');
    const std::string host = colon == std::string::npos ? "" : x.substr(0, colon);
    const std::string rest = colon == std::string::npos ? "" : x.substr(colon + 1);
    char* end = nullptr;
    const long number = rest.empty() ? -1 : std::strtol(rest.c_str(), &end, 10);
    if (colon == std::string::npos || number < 0 || number > 60000 || end == rest.c_str() ||
        (*end != '\0' && *end != '.')) {
      return "DISPLAY='" + x + "' is not of the form [host]:N[.S]";
    }
    if (host.empty() || host == "unix") {
      const std::string socket = "/tmp/.X11-unix/X" + std::to_string(number);
      if (unix_socket_accepts(socket, false) || unix_socket_accepts(socket, true)) return std::nullopt;
      return "no X server answers on DISPLAY='" + x + "' (" + socket + ")";
    }
    if (tcp_accepts(host, 6000 + static_cast<int>(number))) return std::nullopt;
    return "no X server answers on DISPLAY='" + x + "' (" + host + " port " + std::to_string(6000 + number) + ")";
  }
  if (wayland_display && *wayland_display) return std::nullopt;
  return std::string("no display: neither DISPLAY nor WAYLAND_DISPLAY is set");
}

std::optional<std::string> display_problem() {
  return display_problem(std::getenv("DISPLAY"), std::getenv("WAYLAND_DISPLAY"));
}

}  // namespace botlab::viewer
