#include "sim/lib/waypoints_file.hpp"

#include <cstddef>
#include <string_view>

#include "botlab/common/input_error.hpp"
#include "botlab/common/text_scan.hpp"

namespace botlab::sim {
namespace {

constexpr std::size_t kMaxFileBytes = std::size_t{16} << 20;

bool is_comment(std::string_view line) {
  const std::size_t first = line.find_first_not_of(" \t");
  return first != std::string_view::npos && line[first] == '#';
}

}  // namespace

std::vector<Pose2> parse_waypoints_text(std::string text, const std::string& source_name) {
  const TextLines lines(std::move(text));
  std::vector<Pose2> out;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string_view line = lines.line(i);
    if (is_blank(line) || is_comment(line)) continue;
    const int line_number = static_cast<int>(i + 1);
    const std::vector<std::string_view> tokens = split_tokens(line);
    if (tokens.size() != 3) {
      throw InputError(
          source_name, line_number,
          "expected 3 numbers \"x y theta\" [m m rad], found " + std::to_string(tokens.size()) + " tokens");
    }
    double v[3] = {0.0, 0.0, 0.0};
    for (std::size_t k = 0; k < 3; ++k) {
      if (!parse_double(tokens[k], v[k])) {
        static const char* const kNames[3] = {"x", "y", "theta"};
        throw InputError(source_name, line_number,
                         std::string(kNames[k]) + " '" + std::string(tokens[k]) + "' is not a finite number");
      }
    }
    out.push_back({v[0], v[1], v[2]});
  }
  if (out.empty()) throw InputError(source_name, 0, "no waypoint in the file");
  return out;
}

std::vector<Pose2> read_waypoints_file(const std::string& path) {
  return parse_waypoints_text(read_text_file(path, kMaxFileBytes), path);
}

}  // namespace botlab::sim
