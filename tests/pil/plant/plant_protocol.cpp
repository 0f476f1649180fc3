#include "plant_protocol.hpp"

#include <charconv>
#include <cmath>

namespace botlab::pil {
namespace {

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (start <= line.size()) {
    const std::size_t end = line.find(' ', start);
    const std::size_t stop = end == std::string_view::npos ? line.size() : end;
    fields.push_back(line.substr(start, stop - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return fields;
}

template <typename T>
bool parse_number(std::string_view s, T& out) {
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && ptr == end;
}

// Shortest text that reads back as exactly v.
std::string number(double v) {
  char buf[32];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, ec == std::errc() ? ptr : buf);
}

void append(std::string& out, double v) {
  out.push_back(' ');
  out += number(v);
}

void append(std::string& out, int64_t v) {
  out.push_back(' ');
  out += std::to_string(v);
}

std::optional<Request> fail(std::string* error, const std::string& what) {
  if (error != nullptr) *error = what;
  return std::nullopt;
}

}  // namespace

std::optional<Request> parse_request(std::string_view line, std::string* error) {
  const std::vector<std::string_view> f = split(line);
  Request r;
  if (f[0] == "step") {
    if (f.size() != 4) return fail(error, "step takes 3 fields: dt_us m0_duty m1_duty");
    r.kind = RequestKind::kStep;
    if (!parse_number(f[1], r.dt_us) || r.dt_us < 1 || r.dt_us > kMaxStepUs) {
      return fail(error, "step: dt_us must be an integer in [1, 1000000]");
    }
    if (!parse_number(f[2], r.m0_duty) || !parse_number(f[3], r.m1_duty) || !std::isfinite(r.m0_duty) ||
        !std::isfinite(r.m1_duty) || std::abs(r.m0_duty) > 1.0 || std::abs(r.m1_duty) > 1.0) {
      return fail(error, "step: duties must be numbers in [-1, 1]");
    }
    return r;
  }
  if (f.size() != 1) return fail(error, "unknown request or extra fields: " + std::string(line));
  if (f[0] == "imu")
    r.kind = RequestKind::kImu;
  else if (f[0] == "truth")
    r.kind = RequestKind::kTruth;
  else if (f[0] == "quit")
    r.kind = RequestKind::kQuit;
  else
    return fail(error, "unknown request: " + std::string(line));
  return r;
}

std::string format_hello(const PlantInfo& info) {
  auto fit = [](const sim::WheelMotorFit& f) {
    return number(f.forward_slope_mps_per_duty) + "," + number(f.forward_intercept_mps) + "," +
           number(f.backward_slope_mps_per_duty) + "," + number(f.backward_intercept_mps);
  };
  return "mbot-pil-plant " + std::to_string(kPlantProtocolVersion) + " seed=" + std::to_string(info.seed) +
         " noise=" + info.noise + " ticks_per_rev=" + std::to_string(info.ticks_per_rev) +
         " wheel_radius_m=" + number(info.wheel_radius_m) + " track_width_m=" + number(info.track_width_m) +
         " left_fit=" + fit(info.left_fit) + " right_fit=" + fit(info.right_fit);
}

std::string format_edges(int64_t t_us, const std::vector<EncoderEdge>& edges) {
  std::string out = "edges";
  append(out, t_us);
  append(out, static_cast<int64_t>(edges.size()));
  for (const EncoderEdge& e : edges) {
    append(out, e.offset_ns);
    append(out, static_cast<int64_t>(e.encoder));
    append(out, static_cast<int64_t>(e.state));
  }
  return out;
}

std::string format_imu(const sim::ImuSample& s) {
  std::string out = "imu";
  for (const double v : {0.0, 0.0, s.gyro_z_radps, s.accel_x_mps2, s.accel_y_mps2, s.accel_z_mps2}) {
    append(out, v);
  }
  return out;
}

std::string format_truth(const PlantTruth& t) {
  std::string out = "truth";
  append(out, t.t_us);
  for (const double v : {t.pose.x, t.pose.y, t.pose.theta, t.path_m, t.left.motor_mps, t.right.motor_mps}) {
    append(out, v);
  }
  append(out, t.left.forward_ticks);
  append(out, t.right.forward_ticks);
  return out;
}

}  // namespace botlab::pil
