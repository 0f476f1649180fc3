// The display check that runs before any GUI toolkit is touched.
#include <gtest/gtest.h>

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstring>
#include <string>

#include "botlab/viewer/display_check.hpp"

namespace botlab::viewer {
namespace {

TEST(DisplayCheck, NoVariablesMeansNoDisplay) {
  const auto p = display_problem(nullptr, nullptr);
  ASSERT_TRUE(p);
  EXPECT_NE(p->find("neither DISPLAY nor WAYLAND_DISPLAY"), std::string::npos) << *p;
  EXPECT_TRUE(display_problem("", ""));
}

TEST(DisplayCheck, WaylandAloneIsAccepted) { EXPECT_FALSE(display_problem(nullptr, "wayland-0")); }

TEST(DisplayCheck, MalformedDisplayIsAProblem) {
  for (const char* bad : {"nonsense", ":", ":x", "host:", ":1x"}) {
    const auto p = display_problem(bad, nullptr);
    ASSERT_TRUE(p) << bad;
    EXPECT_NE(p->find("not of the form"), std::string::npos) << *p;
  }
}

TEST(DisplayCheck, DisplayWithoutAServerIsAProblemNamingTheSocket) {
  const auto p = display_problem(":54321", nullptr);
  ASSERT_TRUE(p);
  EXPECT_NE(p->find("/tmp/.X11-unix/X54321"), std::string::npos) << *p;
  EXPECT_TRUE(display_problem("127.0.0.1:54321.0", nullptr));  // nothing listens on TCP 6000 + 54321
}

TEST(DisplayCheck, AListeningXSocketIsAccepted) {
  // An abstract-namespace socket where an X server would listen for display N.
  const int n = 50000 + static_cast<int>(::getpid() % 9000);
  const std::string name = "/tmp/.X11-unix/X" + std::to_string(n);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path + 1, name.data(), name.size());
  const auto len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + 1 + name.size());
  ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&addr), len), 0) << std::strerror(errno);
  ASSERT_EQ(::listen(fd, 4), 0);
  const std::string display = ":" + std::to_string(n) + ".0";
  EXPECT_FALSE(display_problem(display.c_str(), nullptr));
  EXPECT_FALSE(display_problem(("unix" + display).c_str(), nullptr));
  ::close(fd);
}

}  // namespace
}  // namespace botlab::viewer
