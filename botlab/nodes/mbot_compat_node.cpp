#include "botlab/nodes/mbot_compat_node.hpp"

#include <algorithm>
#include <stdexcept>

#include "botlab/compat/mbot_channels.hpp"
#include "botlab/messages/channels.hpp"
#include "botlab/messages/message_types.hpp"
#include "lcmtypes/exploration_status_t.hpp"
#include "lcmtypes/mbot_encoder_t.hpp"
#include "lcmtypes/mbot_imu_t.hpp"
#include "lcmtypes/mbot_motor_command_t.hpp"
#include "lcmtypes/odometry_t.hpp"
#include "lcmtypes/reset_odometry_t.hpp"
#include "mbot_lcm_msgs/exploration_status_t.hpp"
#include "mbot_lcm_msgs/mbot_encoders_t.hpp"
#include "mbot_lcm_msgs/mbot_imu_t.hpp"
#include "mbot_lcm_msgs/pose2D_t.hpp"
#include "mbot_lcm_msgs/twist2D_t.hpp"

namespace botlab {
namespace {

// ---- field copies between the LCM types and botlab/compat's plain structs ----

template <class T, std::size_t N>
std::array<T, N> array_of(const T (&values)[N]) {
  std::array<T, N> out;
  std::copy(values, values + N, out.begin());
  return out;
}

template <class T, std::size_t N>
void copy_into(const std::array<T, N>& values, T (&out)[N]) {
  std::copy(values.begin(), values.end(), out);
}

compat::MbotEncoders plain(const mbot_lcm_msgs::mbot_encoders_t& m) {
  return {m.utime, array_of(m.ticks), array_of(m.delta_ticks), m.delta_time};
}
mbot_lcm_msgs::mbot_encoders_t to_lcm(const compat::MbotEncoders& p) {
  mbot_lcm_msgs::mbot_encoders_t m{};
  m.utime = p.utime;
  copy_into(p.ticks, m.ticks);
  copy_into(p.delta_ticks, m.delta_ticks);
  m.delta_time = p.delta_time_us;
  return m;
}
compat::BotlabEncoders plain(const lcmtypes::mbot_encoder_t& m) {
  return {m.utime, m.leftticks, m.rightticks, m.left_delta, m.right_delta};
}
lcmtypes::mbot_encoder_t to_lcm(const compat::BotlabEncoders& p) {
  lcmtypes::mbot_encoder_t m{};
  m.utime = p.utime;
  m.leftticks = p.left_ticks;
  m.rightticks = p.right_ticks;
  m.left_delta = p.left_delta;
  m.right_delta = p.right_delta;
  return m;
}

compat::MbotImu plain(const mbot_lcm_msgs::mbot_imu_t& m) {
  return {m.utime,         array_of(m.gyro),       array_of(m.accel),
          array_of(m.mag), array_of(m.angles_rpy), array_of(m.angles_quat),
          m.temp};
}
mbot_lcm_msgs::mbot_imu_t to_lcm(const compat::MbotImu& p) {
  mbot_lcm_msgs::mbot_imu_t m{};
  m.utime = p.utime;
  copy_into(p.gyro_radps, m.gyro);
  copy_into(p.accel_mps2, m.accel);
  copy_into(p.mag_ut, m.mag);
  copy_into(p.angles_rpy_rad, m.angles_rpy);
  copy_into(p.quaternion_wxyz, m.angles_quat);
  m.temp = p.temp_c;
  return m;
}
compat::BotlabImu plain(const lcmtypes::mbot_imu_t& m) {
  return {m.utime, array_of(m.gyro), array_of(m.accel), array_of(m.mag), array_of(m.tb_angles), m.temp};
}
lcmtypes::mbot_imu_t to_lcm(const compat::BotlabImu& p) {
  lcmtypes::mbot_imu_t m{};
  m.utime = p.utime;
  copy_into(p.gyro_dps, m.gyro);
  copy_into(p.accel_mps2, m.accel);
  copy_into(p.mag_ut, m.mag);
  copy_into(p.tait_bryan_rad, m.tb_angles);
  m.temp = p.temp_c;
  return m;
}

compat::MbotTwist2D plain(const mbot_lcm_msgs::twist2D_t& m) { return {m.utime, m.vx, m.vy, m.wz}; }
mbot_lcm_msgs::twist2D_t to_lcm(const compat::MbotTwist2D& p) {
  mbot_lcm_msgs::twist2D_t m{};
  m.utime = p.utime;
  m.vx = p.vx_mps;
  m.vy = p.vy_mps;
  m.wz = p.wz_radps;
  return m;
}
compat::BotlabMotorCommand plain(const lcmtypes::mbot_motor_command_t& m) { return {m.utime, m.trans_v, m.angular_v}; }
lcmtypes::mbot_motor_command_t to_lcm(const compat::BotlabMotorCommand& p) {
  lcmtypes::mbot_motor_command_t m{};
  m.utime = p.utime;
  m.trans_v = p.trans_v_mps;
  m.angular_v = p.angular_v_radps;
  return m;
}

compat::MbotExplorationStatus plain(const mbot_lcm_msgs::exploration_status_t& m) {
  return {m.utime, m.state, m.status};
}
mbot_lcm_msgs::exploration_status_t to_lcm(const compat::MbotExplorationStatus& p) {
  mbot_lcm_msgs::exploration_status_t m{};
  m.utime = p.utime;
  m.state = p.state;
  m.status = p.status;
  return m;
}
compat::BotlabExplorationStatus plain(const lcmtypes::exploration_status_t& m) {
  return {m.utime, m.team_number, m.state, m.status};
}
lcmtypes::exploration_status_t to_lcm(const compat::BotlabExplorationStatus& p) {
  lcmtypes::exploration_status_t m{};
  m.utime = p.utime;
  m.team_number = p.team_number;
  m.state = p.state;
  m.status = p.status;
  return m;
}

compat::MbotPose2D plain(const mbot_lcm_msgs::pose2D_t& m) { return {m.utime, m.x, m.y, m.theta}; }
mbot_lcm_msgs::pose2D_t to_lcm(const compat::MbotPose2D& p) {
  mbot_lcm_msgs::pose2D_t m{};
  m.utime = p.utime;
  m.x = p.x_m;
  m.y = p.y_m;
  m.theta = p.theta_rad;
  return m;
}
compat::BotlabOdometryReset plain(const lcmtypes::reset_odometry_t& m) { return {m.x, m.y, m.theta}; }
lcmtypes::reset_odometry_t to_lcm(const compat::BotlabOdometryReset& p) {
  lcmtypes::reset_odometry_t m{};
  m.x = p.x_m;
  m.y = p.y_m;
  m.theta = p.theta_rad;
  return m;
}

uint64_t fingerprint_of(int64_t hash) { return static_cast<uint64_t>(hash); }

}  // namespace

CompatDirection parse_compat_direction(const std::string& text) {
  if (text == "botlab") return CompatDirection::kToBotlab;
  if (text == "mbot") return CompatDirection::kToMbot;
  if (text == "both") return CompatDirection::kBoth;
  throw std::invalid_argument("--to must be botlab, mbot or both, not '" + text + "'");
}

const char* to_string(CompatDirection direction) {
  switch (direction) {
    case CompatDirection::kToBotlab: return "botlab";
    case CompatDirection::kToMbot: return "mbot";
    case CompatDirection::kBoth: return "both";
  }
  return "?";
}

void MbotCompatNodeOptions::check() const {
  translation.check();
  if (echo_capacity == 0) throw std::invalid_argument("echo_capacity must be positive");
}

using Outcome = MbotCompatNode::Outcome;

// Decodes In, runs the plain translation on it, encodes its result: the shape every route shares.
template <class In, class Translate>
static Outcome translate_with(const std::vector<uint8_t>& data, TimestampUs receive_time_us,
                              const Translate& translate) {
  Outcome o;
  const std::optional<In> in = decode_message<In>(data);
  if (!in) return o;  // kUndecodable
  const auto t = translate(*in, receive_time_us);
  o.note = t.note;
  if (!t.message) {
    o.kind = Outcome::Kind::kRefused;
    return o;
  }
  o.kind = Outcome::Kind::kTranslated;
  o.data = encode_message(to_lcm(*t.message));
  return o;
}

// MBOT_ODOMETRY and ODOMETRY carry the same bytes: checked to decode as In, then copied.
template <class In>
static Outcome copy_when_decodes(const std::vector<uint8_t>& data, TimestampUs) {
  Outcome o;
  if (decode_message<In>(data)) {
    o.kind = Outcome::Kind::kTranslated;
    o.data = data;
  }
  return o;
}

void MbotCompatNode::add_route(const std::string& in_channel, uint64_t in_fingerprint, const std::string& in_type,
                               const std::string& out_channel, const std::string& out_type, Translation run) {
  routes_.push_back({in_channel, in_fingerprint, out_channel, std::move(run)});
  CompatRouteStats s;
  s.from_channel = in_channel;
  s.from_type = in_type;
  s.to_channel = out_channel;
  s.to_type = out_type;
  stats_.push_back(s);
}

// A route that decodes In and translates it with `translate(const In&, TimestampUs receive_time_us)`.
template <class In, class Translate>
void MbotCompatNode::add_translation(const std::string& in_channel, const std::string& in_type,
                                     const std::string& out_channel, const std::string& out_type, Translate translate) {
  add_route(in_channel, fingerprint_of(In::getHash()), in_type, out_channel, out_type,
            [translate](const std::vector<uint8_t>& data, TimestampUs receive_time_us) {
              return translate_with<In>(data, receive_time_us, translate);
            });
}

template <class In>
void MbotCompatNode::add_copy(const std::string& in_channel, const std::string& in_type, const std::string& out_channel,
                              const std::string& out_type) {
  add_route(in_channel, fingerprint_of(In::getHash()), in_type, out_channel, out_type, &copy_when_decodes<In>);
}

MbotCompatNode::MbotCompatNode(MbotCompatNodeOptions options)
    : options_((options.check(), std::move(options))), echo_(options_.echo_capacity) {
  namespace b = botlab::channels;
  namespace m = botlab::mbot_channels;
  const bool to_botlab = options_.to != CompatDirection::kToMbot;
  const bool to_mbot = options_.to != CompatDirection::kToBotlab;
  const compat::CompatOptions& t = options_.translation;  // the node's own copy: lives as long as the routes
  // Type names as botlab-log shows them: the current set's qualified by its package.
  if (to_botlab) {
    add_copy<mbot_lcm_msgs::pose2D_t>(m::kOdometry, "mbot_lcm_msgs.pose2D_t", b::kOdometry, "odometry_t");
    add_translation<mbot_lcm_msgs::twist2D_t>(
        m::kVelocityCommand, "mbot_lcm_msgs.twist2D_t", b::kMotorCommand, "mbot_motor_command_t",
        [](const auto& in, TimestampUs) { return compat::velocity_to_botlab(plain(in)); });
    add_translation<mbot_lcm_msgs::mbot_encoders_t>(
        m::kEncoders, "mbot_lcm_msgs.mbot_encoders_t", b::kEncoders, "mbot_encoder_t",
        [&t](const auto& in, TimestampUs) { return compat::encoders_to_botlab(plain(in), t); });
    add_translation<mbot_lcm_msgs::mbot_imu_t>(
        m::kImu, "mbot_lcm_msgs.mbot_imu_t", b::kImu, "mbot_imu_t",
        [&t](const auto& in, TimestampUs) { return compat::imu_to_botlab(plain(in), t); });
    add_translation<mbot_lcm_msgs::exploration_status_t>(
        b::kExplorationStatus, "mbot_lcm_msgs.exploration_status_t", b::kExplorationStatus, "exploration_status_t",
        [&t](const auto& in, TimestampUs) { return compat::exploration_to_botlab(plain(in), t); });
    add_translation<mbot_lcm_msgs::pose2D_t>(
        m::kOdometryReset, "mbot_lcm_msgs.pose2D_t", b::kResetOdometry, "reset_odometry_t",
        [](const auto& in, TimestampUs) { return compat::odometry_reset_to_botlab(plain(in)); });
  }
  if (to_mbot) {
    add_copy<lcmtypes::odometry_t>(b::kOdometry, "odometry_t", m::kOdometry, "mbot_lcm_msgs.pose2D_t");
    add_translation<lcmtypes::mbot_motor_command_t>(
        b::kMotorCommand, "mbot_motor_command_t", m::kVelocityCommand, "mbot_lcm_msgs.twist2D_t",
        [](const auto& in, TimestampUs) { return compat::velocity_to_mbot(plain(in)); });
    compat::DeltaTimeTracker& delta_time = encoder_delta_time_;
    add_translation<lcmtypes::mbot_encoder_t>(
        b::kEncoders, "mbot_encoder_t", m::kEncoders, "mbot_lcm_msgs.mbot_encoders_t",
        [&t, &delta_time](const auto& in, TimestampUs) { return compat::encoders_to_mbot(plain(in), t, delta_time); });
    add_translation<lcmtypes::mbot_imu_t>(b::kImu, "mbot_imu_t", m::kImu, "mbot_lcm_msgs.mbot_imu_t",
                                          [](const auto& in, TimestampUs) { return compat::imu_to_mbot(plain(in)); });
    add_translation<lcmtypes::exploration_status_t>(
        b::kExplorationStatus, "exploration_status_t", b::kExplorationStatus, "mbot_lcm_msgs.exploration_status_t",
        [](const auto& in, TimestampUs) { return compat::exploration_to_mbot(plain(in)); });
    add_translation<lcmtypes::reset_odometry_t>(b::kResetOdometry, "reset_odometry_t", m::kOdometryReset,
                                                "mbot_lcm_msgs.pose2D_t",
                                                [](const auto& in, TimestampUs receive_time_us) {
                                                  return compat::odometry_reset_to_mbot(plain(in), receive_time_us);
                                                });
  }
}

std::vector<std::string> MbotCompatNode::input_channels() const {
  std::vector<std::string> channels;
  for (const Route& r : routes_) {
    if (std::find(channels.begin(), channels.end(), r.in_channel) == channels.end()) channels.push_back(r.in_channel);
  }
  return channels;
}

std::vector<NodeMessage> MbotCompatNode::handle(const std::string& channel, const std::vector<uint8_t>& data,
                                                TimestampUs receive_time_us) {
  std::vector<NodeMessage> out;
  ++counters_.received;
  if (echo_.take_echo(channel, data)) {
    ++counters_.echoes_dropped;
    return out;
  }
  const std::optional<uint64_t> fingerprint = read_fingerprint(data);
  bool routed = false;
  for (std::size_t i = 0; i < routes_.size(); ++i) {
    const Route& r = routes_[i];
    if (r.in_channel != channel || !fingerprint || r.in_fingerprint != *fingerprint) continue;
    routed = true;
    CompatRouteStats& s = stats_[i];
    Outcome o = r.run(data, receive_time_us);
    if (!o.note.empty()) s.last_note = o.note;
    switch (o.kind) {
      case Outcome::Kind::kUndecodable:
        ++s.undecodable;
        s.last_note = "bytes do not decode as " + s.from_type;
        break;
      case Outcome::Kind::kRefused: ++s.refused; break;
      case Outcome::Kind::kTranslated:
        ++s.translated;
        if (!o.note.empty()) ++s.lossy;
        echo_.published(r.out_channel, o.data);
        out.push_back({r.out_channel, std::move(o.data)});
        break;
    }
  }
  if (!routed) ++counters_.other_types;
  return out;
}

}  // namespace botlab
