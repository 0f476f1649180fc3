#include "botlab/messages/lcm_delivery.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <lcm/lcm-cpp.hpp>

namespace botlab {

LcmDelivery finish_lcm_delivery(lcm::LCM& lcm, std::chrono::milliseconds timeout) {
  LcmDelivery out;
  const int fd = lcm.getFileno();
  int type = 0;
  socklen_t length = sizeof(type);
  if (fd < 0 || getsockopt(fd, SOL_SOCKET, SO_TYPE, &type, &length) != 0 || type != SOCK_STREAM) return out;
  out.stream = true;
  if (shutdown(fd, SHUT_WR) != 0) {
    out.problem = std::string("shutdown: ") + std::strerror(errno);
    return out;
  }
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + timeout;
  char buffer[4096];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (left.count() <= 0) {
      out.problem = "the hub did not close the connection within " + std::to_string(timeout.count()) + " ms";
      return out;
    }
    pollfd p{fd, POLLIN, 0};
    const int ready = poll(&p, 1, static_cast<int>(left.count()));
    if (ready < 0) {
      if (errno == EINTR) continue;
      out.problem = std::string("poll: ") + std::strerror(errno);
      return out;
    }
    if (ready == 0) continue;
    const ssize_t n = recv(fd, buffer, sizeof(buffer), 0);
    if (n == 0) {
      out.delivered = true;
      return out;
    }
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      out.problem = std::string("recv: ") + std::strerror(errno);
      return out;
    }
    out.discarded_bytes += static_cast<uint64_t>(n);
  }
}

}  // namespace botlab
