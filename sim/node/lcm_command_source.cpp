#include "sim/node/lcm_command_source.hpp"

#include <stdexcept>

#include <lcm/lcm-cpp.hpp>

#include "lcmtypes/mbot_motor_command_t.hpp"
#include "sim/node/sim_messages.hpp"

namespace botlab::sim {

LcmCommandSource::LcmCommandSource(lcm::LCM& lcm, const std::string& channel) : lcm_(lcm.getUnderlyingLCM()) {
  if (lcm_ != nullptr) {
    subscription_ = lcm_subscribe(lcm_, channel.c_str(), &LcmCommandSource::on_message, this);
  }
  if (subscription_ == nullptr) throw std::runtime_error("cannot subscribe to " + channel);
}

LcmCommandSource::~LcmCommandSource() { lcm_unsubscribe(lcm_, subscription_); }

void LcmCommandSource::on_message(const lcm_recv_buf_t* buffer, const char*, void* self) {
  auto* source = static_cast<LcmCommandSource*>(self);
  lcmtypes::mbot_motor_command_t msg;
  if (msg.decode(buffer->data, 0, static_cast<int>(buffer->data_size)) != static_cast<int>(buffer->data_size)) {
    ++source->undecodable_;
    return;
  }
  source->arrived_->push_back(from_motor_command_message(msg, source->now_us_));
}

void LcmCommandSource::poll(TimestampUs now_us, std::vector<MotorCommand>& arrived) {
  now_us_ = now_us;
  arrived_ = &arrived;
  while (lcm_handle_timeout(lcm_, 0) > 0) {}
  arrived_ = nullptr;
}

}  // namespace botlab::sim
