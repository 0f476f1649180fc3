// EchoFilter: each remembered copy is recognised once, by channel and bytes.
#include <gtest/gtest.h>

#include <stdexcept>

#include "botlab/compat/echo_filter.hpp"

namespace botlab::compat {
namespace {

TEST(CompatEchoFilter, EachPublishedCopyIsRecognisedOnceOnItsOwnChannel) {
  EchoFilter f;
  const std::vector<uint8_t> a{1, 2, 3}, b{1, 2, 4};
  f.published("ODOMETRY", a);
  f.published("ODOMETRY", a);
  EXPECT_FALSE(f.take_echo("MBOT_ODOMETRY", a));  // other channel
  EXPECT_FALSE(f.take_echo("ODOMETRY", b));       // other bytes
  EXPECT_TRUE(f.take_echo("ODOMETRY", a));
  EXPECT_TRUE(f.take_echo("ODOMETRY", a));
  EXPECT_FALSE(f.take_echo("ODOMETRY", a));  // both copies heard
  EXPECT_EQ(f.remembered(), 0u);
}

TEST(CompatEchoFilter, TheOldestIsForgottenAtCapacity) {
  EchoFilter f(2);
  f.published("C", {1});
  f.published("C", {2});
  f.published("C", {3});
  EXPECT_EQ(f.remembered(), 2u);
  EXPECT_EQ(f.forgotten_unheard(), 1u);
  EXPECT_FALSE(f.take_echo("C", {1}));
  EXPECT_TRUE(f.take_echo("C", {3}));
  EXPECT_THROW(EchoFilter(0), std::invalid_argument);
}

TEST(CompatEchoFilter, HashIsFnv1a) {
  EXPECT_EQ(fnv1a_64({}), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a_64({'a'}), 0xaf63dc4c8601ec8cULL);  // the published FNV-1a 64 test vector for "a"
}

}  // namespace
}  // namespace botlab::compat
