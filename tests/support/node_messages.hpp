#pragma once
// Node tests' messages: what a node's handle() takes (encoded LCM messages) and the lookup of one
// channel among what it returned.
#include <string>
#include <vector>

#include "botlab/common/pose2.hpp"
#include "botlab/messages/conversions.hpp"
#include "botlab/messages/message_types.hpp"
#include "botlab/nodes/node.hpp"
#include "lcmtypes/odometry_t.hpp"

namespace botlab::test {

// odometry_t at utime t [us]: x, y [m] and theta [rad] of `pose`, the other fields 0.
inline std::vector<uint8_t> odometry_bytes(TimestampUs t, const Pose2& pose) {
  lcmtypes::odometry_t m{};
  m.utime = t;
  m.x = static_cast<float>(pose.x);
  m.y = static_cast<float>(pose.y);
  m.theta = static_cast<float>(pose.theta);
  return encode_message(m);
}

// pose_xyt_t (SLAM_POSE's type) at utime t [us].
inline std::vector<uint8_t> pose_bytes(TimestampUs t, const Pose2& pose) {
  return encode_message(to_pose_message({t, pose}));
}

// The first message on `channel` among `out`; nullptr when there is none.
inline const NodeMessage* find_message(const std::vector<NodeMessage>& out, const std::string& channel) {
  for (const NodeMessage& m : out) {
    if (m.channel == channel) return &m;
  }
  return nullptr;
}

}  // namespace botlab::test
