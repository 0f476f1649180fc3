#include "botlab/logtools/csv_export.hpp"

#include <charconv>
#include <functional>
#include <map>

#include "botlab/common/input_error.hpp"
#include "botlab/common/text_scan.hpp"
#include "botlab/messages/message_types.hpp"
#include "lcmtypes/lidar_t.hpp"
#include "lcmtypes/mbot_encoder_t.hpp"
#include "lcmtypes/mbot_imu_t.hpp"
#include "lcmtypes/mbot_motor_command_t.hpp"
#include "lcmtypes/particles_t.hpp"
#include "lcmtypes/pose_xyt_t.hpp"
#include "lcmtypes/robot_path_t.hpp"
#include "lcmtypes/timestamp_t.hpp"

namespace botlab {
namespace {

// Shortest text that reads back as the same float (doubles: format_shortest).
std::string num(float v) {
  char buf[32];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  return ec == std::errc() ? std::string(buf, ptr) : "nan";
}

// Rows of a message holding a variable-length array (one row per element, after the message's
// own fields `prefix`; the element's fields, index first, are `element_fields` columns). A message
// with no elements still gets one row with those columns empty, so every message appears in the
// CSV: an empty CONTROLLER_PATH is BotLab's "stop", not nothing. Returns the rows written.
template <class Element, class WriteElement>
int64_t array_rows(const std::string& prefix, const std::vector<Element>& elements, std::size_t element_fields,
                   std::ostream& out, WriteElement write_element) {
  if (elements.empty()) {
    out << prefix << std::string(element_fields, ',') << '\n';
    return 1;
  }
  for (std::size_t i = 0; i < elements.size(); ++i) {
    out << prefix << ',' << i;
    write_element(elements[i]);
    out << '\n';
  }
  return static_cast<int64_t>(elements.size());
}

struct Exporter {
  std::string header;  // after "log_timestamp_us,"
  // Writes the rows of one event; returns rows written, or -1 when the data does not decode.
  std::function<int64_t(const LogEvent&, std::ostream&)> rows;
};

template <class T, class F>
Exporter make(std::string header, F row_fn) {
  return {std::move(header), [row_fn](const LogEvent& e, std::ostream& out) -> int64_t {
            auto msg = decode_message<T>(e.data);
            if (!msg) return -1;
            return row_fn(*msg, std::to_string(e.timestamp_us), out);
          }};
}

const std::map<std::string, Exporter>& exporters() {
  static const std::map<std::string, Exporter> table = [] {
    std::map<std::string, Exporter> t;
    auto pose = make<lcmtypes::pose_xyt_t>(
        "utime,x,y,theta", [](const lcmtypes::pose_xyt_t& m, const std::string& ts, std::ostream& out) {
          out << ts << ',' << m.utime << ',' << num(m.x) << ',' << num(m.y) << ',' << num(m.theta) << '\n';
          return int64_t{1};
        });
    t["pose_xyt_t"] = pose;
    t["odometry_t"] = pose;  // same fields, same fingerprint
    t["mbot_encoder_t"] =
        make<lcmtypes::mbot_encoder_t>("utime,leftticks,rightticks,left_delta,right_delta",
                                       [](const lcmtypes::mbot_encoder_t& m, const std::string& ts, std::ostream& out) {
                                         out << ts << ',' << m.utime << ',' << m.leftticks << ',' << m.rightticks << ','
                                             << m.left_delta << ',' << m.right_delta << '\n';
                                         return int64_t{1};
                                       });
    t["mbot_imu_t"] = make<lcmtypes::mbot_imu_t>(
        "utime,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z,mag_x,mag_y,mag_z,roll,pitch,yaw,temp",
        [](const lcmtypes::mbot_imu_t& m, const std::string& ts, std::ostream& out) {
          out << ts << ',' << m.utime;
          for (float v : m.gyro) out << ',' << num(v);
          for (float v : m.accel) out << ',' << num(v);
          for (float v : m.mag) out << ',' << num(v);
          for (float v : m.tb_angles) out << ',' << num(v);
          out << ',' << num(m.temp) << '\n';
          return int64_t{1};
        });
    t["mbot_motor_command_t"] = make<lcmtypes::mbot_motor_command_t>(
        "utime,trans_v,angular_v",
        [](const lcmtypes::mbot_motor_command_t& m, const std::string& ts, std::ostream& out) {
          out << ts << ',' << m.utime << ',' << num(m.trans_v) << ',' << num(m.angular_v) << '\n';
          return int64_t{1};
        });
    t["timestamp_t"] = make<lcmtypes::timestamp_t>(
        "utime", [](const lcmtypes::timestamp_t& m, const std::string& ts, std::ostream& out) {
          out << ts << ',' << m.utime << '\n';
          return int64_t{1};
        });
    t["lidar_t"] = make<lcmtypes::lidar_t>("utime,ray,range,theta,ray_utime,intensity",
                                           [](const lcmtypes::lidar_t& m, const std::string& ts, std::ostream& out) {
                                             for (int32_t i = 0; i < m.num_ranges; ++i) {
                                               const auto k = static_cast<std::size_t>(i);
                                               out << ts << ',' << m.utime << ',' << i << ',' << num(m.ranges[k]) << ','
                                                   << num(m.thetas[k]) << ',' << m.times[k] << ','
                                                   << num(m.intensities[k]) << '\n';
                                             }
                                             return int64_t{m.num_ranges};
                                           });
    // One row per waypoint: `index` is its place in the path (0 = first); `pose_utime` the
    // waypoint's own utime. The message's utime and path_length repeat on each of its rows.
    t["robot_path_t"] = make<lcmtypes::robot_path_t>(
        "utime,path_length,index,x,y,theta,pose_utime",
        [](const lcmtypes::robot_path_t& m, const std::string& ts, std::ostream& out) {
          const std::string prefix = ts + ',' + std::to_string(m.utime) + ',' + std::to_string(m.path_length);
          return array_rows(prefix, m.path, 5, out, [&out](const lcmtypes::pose_xyt_t& p) {
            out << ',' << num(p.x) << ',' << num(p.y) << ',' << num(p.theta) << ',' << p.utime;
          });
        });
    // One row per particle: `index` is its place in the message; pose and parent pose (the
    // particle's pose at the previous update), weight. The poses' own utimes are not written.
    t["particles_t"] = make<lcmtypes::particles_t>(
        "utime,num_particles,index,x,y,theta,parent_x,parent_y,parent_theta,weight",
        [](const lcmtypes::particles_t& m, const std::string& ts, std::ostream& out) {
          const std::string prefix = ts + ',' + std::to_string(m.utime) + ',' + std::to_string(m.num_particles);
          return array_rows(prefix, m.particles, 8, out, [&out](const lcmtypes::particle_t& p) {
            out << ',' << num(p.pose.x) << ',' << num(p.pose.y) << ',' << num(p.pose.theta) << ','
                << num(p.parent_pose.x) << ',' << num(p.parent_pose.y) << ',' << num(p.parent_pose.theta) << ','
                << format_shortest(p.weight);
          });
        });
    return t;
  }();
  return table;
}

}  // namespace

std::vector<std::string> exportable_types() {
  std::vector<std::string> names;
  for (const auto& [name, exporter] : exporters()) names.push_back(name);
  return names;
}

CsvExportResult export_channel_csv(const std::string& log_path, const std::string& channel, std::ostream& out) {
  CsvExportResult result;
  LogReader reader(log_path);
  const Exporter* exporter = nullptr;
  uint64_t fingerprint = 0;
  while (auto event = reader.next()) {
    if (event->channel != channel) continue;
    const uint64_t fp = read_fingerprint(event->data).value_or(0);
    if (!exporter) {
      result.type = type_display_name(fp, channel);
      const auto it = exporters().find(result.type);
      if (it == exporters().end()) {
        std::string list;
        for (const auto& name : exportable_types()) list += (list.empty() ? "" : ", ") + name;
        throw InputError(log_path, 0,
                         "channel '" + channel + "' holds " + result.type +
                             ", which cannot be exported as CSV; exportable types: " + list);
      }
      exporter = &it->second;
      fingerprint = fp;
      out << "log_timestamp_us," << exporter->header << '\n';
    }
    ++result.messages;
    const int64_t rows = fp == fingerprint ? exporter->rows(*event, out) : -1;
    if (rows < 0) {
      ++result.skipped;
    } else {
      result.rows += static_cast<uint64_t>(rows);
    }
  }
  result.problems = reader.problems();
  if (!exporter) throw InputError(log_path, 0, "no events on channel '" + channel + "'");
  return result;
}

}  // namespace botlab
