#include "botlab/drivers/rplidar/response_parser.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace botlab::rplidar {
namespace {

uint16_t to_q6(double deg) { return static_cast<uint16_t>(std::lround(deg * 64.0)); }

}  // namespace

void ResponseParserOptions::check() const {
  const auto require = [](bool ok, const char* field, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("rplidar parser options: ") + field + " " + what);
  };
  require(std::isfinite(max_node_step_deg) && max_node_step_deg > 0 && max_node_step_deg < 180, "max_node_step_deg",
          "must be in (0, 180)");
  require(std::isfinite(max_node_backstep_deg) && max_node_backstep_deg >= 0 && max_node_backstep_deg < 180,
          "max_node_backstep_deg", "must be in [0, 180)");
  require(resync_nodes >= 2 && resync_nodes <= 64, "resync_nodes", "must be in 2..64");
  require(std::isfinite(max_capsule_step_deg) && max_capsule_step_deg > 0 && max_capsule_step_deg < 360,
          "max_capsule_step_deg", "must be in (0, 360)");
}

ResponseParser::ResponseParser(ResponseParserOptions options) : options_(options) {
  options_.check();
  max_step_q6_ = to_q6(options_.max_node_step_deg);
  max_backstep_q6_ = to_q6(options_.max_node_backstep_deg);
  max_capsule_step_q6_ = to_q6(options_.max_capsule_step_deg);
}

void ResponseParser::expect(uint8_t type) {
  reset();
  state_ = State::kAwaitDescriptor;
  expected_type_ = type;
}

void ResponseParser::reset() {
  stats_.abandoned_bytes += buffered();
  buffer_.clear();
  pos_ = 0;
  state_ = State::kIdle;
  in_sync_ = true;
  contiguous_ = false;
  have_prev_angle_ = false;
}

void ResponseParser::skip(size_t n) {
  pos_ += n;
  stats_.skipped_bytes += n;
  contiguous_ = false;
}

void ResponseParser::take(size_t n) {
  pos_ += n;
  stats_.packet_bytes += n;
}

void ResponseParser::feed(const uint8_t* data, size_t len, std::vector<Response>& out) {
  stats_.bytes += len;
  if (state_ == State::kIdle) {
    stats_.unsolicited_bytes += len;
    return;
  }
  buffer_.insert(buffer_.end(), data, data + len);
  process(out);
  // Compact now and then, so the buffer holds only what is not parsed yet.
  if (pos_ > 4096 || pos_ == buffer_.size()) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<long>(pos_));
    pos_ = 0;
  }
}

void ResponseParser::process(std::vector<Response>& out) {
  for (;;) {
    bool progressed = false;
    switch (state_) {
      case State::kIdle:
        stats_.unsolicited_bytes += buffered();
        pos_ = buffer_.size();
        return;
      case State::kAwaitDescriptor: progressed = process_descriptor(out); break;
      case State::kSingle: progressed = process_single(out); break;
      case State::kNodes: progressed = process_nodes(out); break;
      case State::kCapsules: progressed = process_capsules(out); break;
    }
    if (!progressed) return;
  }
}

bool ResponseParser::process_descriptor(std::vector<Response>& out) {
  const auto expected = standard_descriptor(expected_type_);
  while (buffered() >= 2) {
    const uint8_t* p = &buffer_[pos_];
    if (p[0] != kSyncByte || p[1] != kDescriptorSync2) {
      skip(1);
      continue;
    }
    if (buffered() < kDescriptorBytes) return false;
    const auto d = decode_descriptor(p);
    if (!d || !expected || !(*d == *expected)) {
      ++stats_.unexpected_descriptors;
      skip(1);
      continue;
    }
    take(kDescriptorBytes);
    ++stats_.descriptors;
    descriptor_ = *d;
    out.emplace_back(*d);
    in_sync_ = true;
    contiguous_ = false;
    have_prev_angle_ = false;
    if (d->type == data_type::kMeasurement) {
      state_ = State::kNodes;
    } else if (d->type == data_type::kCapsule) {
      state_ = State::kCapsules;
    } else {
      state_ = State::kSingle;
    }
    return true;
  }
  return false;
}

bool ResponseParser::process_single(std::vector<Response>& out) {
  if (buffered() < descriptor_.length) return false;
  const uint8_t* p = &buffer_[pos_];
  switch (descriptor_.type) {
    case data_type::kDeviceInfo: out.emplace_back(decode_device_info(p)); break;
    case data_type::kHealth: out.emplace_back(decode_health(p)); break;
    case data_type::kSampleRate: out.emplace_back(decode_sample_rate(p)); break;
    case data_type::kAccBoardFlag: out.emplace_back(decode_acc_board_flags(p)); break;
    default: break;  // expect() admits only the types above for single answers
  }
  take(descriptor_.length);
  ++stats_.single_responses;
  state_ = State::kIdle;
  return true;
}

bool ResponseParser::node_follows(uint16_t prev_q6, uint16_t next_q6) const {
  const uint32_t forward = angle_diff_q6(prev_q6 % kFullTurnQ6, next_q6 % kFullTurnQ6);
  return forward <= max_step_q6_ || forward + max_backstep_q6_ >= kFullTurnQ6;
}

bool ResponseParser::process_nodes(std::vector<Response>& out) {
  bool progressed = false;
  for (;;) {
    if (in_sync_) {
      if (buffered() < kNodeBytes) return progressed;
      MeasurementNode node;
      const NodeCheck check = decode_node(&buffer_[pos_], node);
      if (check == NodeCheck::kOk && (!have_prev_angle_ || node_follows(prev_angle_q6_, node.angle_q6))) {
        take(kNodeBytes);
        out.emplace_back(NodePacket{node, contiguous_});
        ++stats_.nodes;
        contiguous_ = true;
        have_prev_angle_ = true;
        prev_angle_q6_ = node.angle_q6;
        progressed = true;
        continue;
      }
      if (check == NodeCheck::kOk) {
        ++stats_.node_continuity_failures;
      } else {
        ++stats_.node_check_failures;
      }
      in_sync_ = false;
      contiguous_ = false;
    }
    // Hunting: resync_nodes consecutive nodes that pass and follow each other.
    const size_t need = kNodeBytes * static_cast<size_t>(options_.resync_nodes);
    while (buffered() >= need) {
      bool ok = true;
      uint16_t prev = 0;
      for (int i = 0; i < options_.resync_nodes && ok; ++i) {
        MeasurementNode node;
        ok = decode_node(&buffer_[pos_ + kNodeBytes * static_cast<size_t>(i)], node) == NodeCheck::kOk &&
             (i == 0 || node_follows(prev, node.angle_q6));
        prev = node.angle_q6;
      }
      if (ok) break;
      skip(1);
      progressed = true;
    }
    if (buffered() < need) return progressed;
    in_sync_ = true;
    have_prev_angle_ = false;  // the first re-acquired node starts a new chain
    ++stats_.resyncs;
  }
}

bool ResponseParser::process_capsules(std::vector<Response>& out) {
  bool progressed = false;
  while (buffered() >= kCapsuleBytes) {
    Capsule capsule;
    const CapsuleCheck check = decode_capsule(&buffer_[pos_], capsule);
    bool ok = check == CapsuleCheck::kOk;
    if (ok && in_sync_ && have_prev_angle_ && !capsule.start &&
        angle_diff_q6(prev_angle_q6_, capsule.start_angle_q6) > max_capsule_step_q6_) {
      ok = false;
      ++stats_.capsule_continuity_failures;
    } else if (!ok && in_sync_) {
      if (check == CapsuleCheck::kBadChecksum) {
        ++stats_.capsule_checksum_failures;
      } else {
        ++stats_.capsule_sync_failures;
      }
    }
    if (!ok) {
      if (in_sync_) {
        in_sync_ = false;
        // A capsule that failed only its continuity check is itself well formed: keep it as the
        // new start of the stream rather than sliding past it.
        if (check == CapsuleCheck::kOk) {
          ++stats_.resyncs;
          in_sync_ = true;
          contiguous_ = false;
          have_prev_angle_ = false;
          progressed = true;
          continue;
        }
      }
      skip(1);
      progressed = true;
      continue;
    }
    if (!in_sync_) {
      in_sync_ = true;
      ++stats_.resyncs;
    }
    take(kCapsuleBytes);
    out.emplace_back(CapsulePacket{capsule, contiguous_});
    ++stats_.capsules;
    contiguous_ = true;
    have_prev_angle_ = true;
    prev_angle_q6_ = capsule.start_angle_q6;
    progressed = true;
  }
  return progressed;
}

}  // namespace botlab::rplidar
