// finish_lcm_delivery: a program that publishes a burst and exits must not lose it. The hub here
// is a minimal LCM tcpq server on 127.0.0.1 (the protocol of LCM 1.3's lcm_tcpq.c, as in
// tests/pil/harness/lib/lcm_hub.mjs) that keeps sending the client messages it never reads, the
// situation in which closing the socket makes the kernel reset the connection and discard the
// client's unsent data.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstring>
#include <future>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "botlab/messages/lcm_delivery.hpp"

namespace botlab {
namespace {

constexpr uint32_t kMagicServer = 0x287617fa;
constexpr uint32_t kMagicClient = 0x287617fb;
constexpr uint32_t kPublish = 1;

void put_u32(std::vector<uint8_t>& out, uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<uint8_t>(v >> shift));
}

uint32_t get_u32(const std::vector<uint8_t>& in, std::size_t at) {
  return (uint32_t{in[at]} << 24) | (uint32_t{in[at + 1]} << 16) | (uint32_t{in[at + 2]} << 8) | in[at + 3];
}

struct HubResult {
  int publishes = 0;       // complete PUBLISH messages from the client
  bool clean_end = false;  // end of file, not a reset
  std::string error;
};

// Accepts one client; answers its greeting; sends it `noise_bytes` of PUBLISH messages while
// reading what it sends, until end of file or an error; then closes.
HubResult serve_one(int listener, std::size_t noise_bytes) {
  HubResult r;
  const int fd = accept(listener, nullptr, nullptr);
  if (fd < 0) {
    r.error = "accept failed";
    return r;
  }
  std::vector<uint8_t> noise;
  const std::string channel = "NOISE";
  const std::vector<uint8_t> payload(1000, 0x55);
  while (noise.size() < noise_bytes) {
    put_u32(noise, kPublish);
    put_u32(noise, static_cast<uint32_t>(channel.size()));
    noise.insert(noise.end(), channel.begin(), channel.end());
    put_u32(noise, static_cast<uint32_t>(payload.size()));
    noise.insert(noise.end(), payload.begin(), payload.end());
  }
  std::vector<uint8_t> in;
  std::size_t parsed = 0, sent = 0;
  bool greeted = false;
  for (;;) {
    pollfd p{fd, POLLIN, 0};
    if (greeted && sent < noise.size()) p.events |= POLLOUT;
    if (poll(&p, 1, 10000) <= 0) {
      r.error = "hub: nothing happened for 10 s";
      break;
    }
    if (p.revents & POLLOUT) {
      const ssize_t n = send(fd, noise.data() + sent, noise.size() - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n > 0) sent += static_cast<std::size_t>(n);
    }
    if (p.revents & (POLLIN | POLLHUP | POLLERR)) {
      uint8_t buffer[65536];
      const ssize_t n = recv(fd, buffer, sizeof(buffer), MSG_DONTWAIT);
      if (n == 0) {
        r.clean_end = true;
        break;
      }
      if (n < 0) {
        if (errno == EAGAIN) continue;
        r.error = std::string("hub: recv: ") + std::strerror(errno);
        break;
      }
      in.insert(in.end(), buffer, buffer + n);
    }
    if (!greeted && in.size() >= 8) {
      if (get_u32(in, 0) != kMagicClient) {
        r.error = "hub: not an LCM client";
        break;
      }
      std::vector<uint8_t> reply;
      put_u32(reply, kMagicServer);
      put_u32(reply, 0x0100);
      if (send(fd, reply.data(), reply.size(), MSG_NOSIGNAL) != 8) break;
      greeted = true;
      parsed = 8;
    }
    // Count complete messages: SUBSCRIBE/UNSUBSCRIBE (type, length, channel) and PUBLISH.
    while (greeted && in.size() - parsed >= 8) {
      const uint32_t type = get_u32(in, parsed);
      const uint32_t channel_len = get_u32(in, parsed + 4);
      std::size_t need = 8 + channel_len;
      if (type == kPublish) {
        if (in.size() - parsed < need + 4) break;
        need += 4 + get_u32(in, parsed + need);
      }
      if (in.size() - parsed < need) break;
      if (type == kPublish) ++r.publishes;
      parsed += need;
    }
  }
  close(fd);
  return r;
}

TEST(LcmDelivery, MemqHasNothingToDeliver) {
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  const LcmDelivery d = finish_lcm_delivery(lcm);
  EXPECT_FALSE(d.stream);
  EXPECT_FALSE(d.delivered);
  EXPECT_TRUE(d.problem.empty());
}

TEST(LcmDelivery, ABurstPublishedJustBeforeExitReachesATcpqHubThatKeepsSending) {
  const int listener = socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(listener, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(listener, reinterpret_cast<sockaddr*>(&address), sizeof(address)), 0);
  ASSERT_EQ(listen(listener, 1), 0);
  socklen_t length = sizeof(address);
  ASSERT_EQ(getsockname(listener, reinterpret_cast<sockaddr*>(&address), &length), 0);
  const int port = ntohs(address.sin_port);
  // 4 MB for the client to leave unread: more than the kernel buffers on both sides hold.
  auto hub = std::async(std::launch::async, serve_one, listener, std::size_t{4} << 20);

  constexpr int kBurst = 3000;
  LcmDelivery d;
  {
    lcm::LCM lcm("tcpq://127.0.0.1:" + std::to_string(port));
    ASSERT_TRUE(lcm.good());
    const std::vector<uint8_t> command(24, 0x11);  // an mbot_motor_command_t's size
    for (int i = 0; i < kBurst; ++i) {
      ASSERT_EQ(lcm.publish("MBOT_MOTOR_COMMAND", command.data(), static_cast<unsigned int>(command.size())), 0);
    }
    d = finish_lcm_delivery(lcm, std::chrono::milliseconds(10000));
  }  // lcm_destroy closes the socket here, as a program's exit does
  const HubResult r = hub.get();
  close(listener);
  EXPECT_TRUE(d.stream);
  EXPECT_TRUE(d.delivered) << d.problem;
  EXPECT_GT(d.discarded_bytes, 0u);  // the hub's unread messages were read, not left for a reset
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_TRUE(r.clean_end);
  EXPECT_EQ(r.publishes, kBurst);
}

}  // namespace
}  // namespace botlab
