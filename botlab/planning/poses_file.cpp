#include "botlab/planning/poses_file.hpp"

#include "botlab/common/input_error.hpp"
#include "botlab/common/text_scan.hpp"

namespace botlab::planning {
namespace {

constexpr const char* kFields[5] = {"start_x", "start_y", "goal_x", "goal_y", "should_exist"};

}  // namespace

std::vector<PlanningQuery> parse_poses_text(std::string text, const std::string& source_name,
                                            const PosesReadOptions& options) {
  const TextLines lines(std::move(text));
  if (lines.size() == 0 || is_blank(lines.line(0))) {
    throw InputError(source_name, 1, "expected the number of queries on the first line");
  }
  const auto header = split_tokens(lines.line(0));
  int64_t count = 0;
  if (header.size() != 1 || !parse_int64(header[0], count) || count < 0) {
    throw InputError(
        source_name, 1,
        "first line must be the number of queries (one non-negative integer), got " + quoted(lines.line(0)));
  }
  if (static_cast<uint64_t>(count) > options.max_queries) {
    throw InputError(source_name, 1,
                     std::to_string(count) + " queries exceed the limit of " + std::to_string(options.max_queries));
  }

  std::vector<PlanningQuery> queries;
  queries.reserve(static_cast<std::size_t>(count));
  for (int64_t q = 0; q < count; ++q) {
    const std::size_t line_index = static_cast<std::size_t>(q) + 1;
    const int line_number = static_cast<int>(line_index) + 1;
    if (line_index >= lines.size()) {
      throw InputError(source_name, line_number,
                       "file ends after " + std::to_string(q) + " of the " + std::to_string(count) +
                           " queries the first line declares");
    }
    const auto tokens = split_tokens(lines.line(line_index));
    if (tokens.size() != 5) {
      throw InputError(source_name, line_number,
                       "query " + std::to_string(q + 1) + " has " + std::to_string(tokens.size()) +
                           " values; expected 5: start_x start_y goal_x goal_y should_exist");
    }
    double v[4] = {0, 0, 0, 0};
    for (int i = 0; i < 4; ++i) {
      if (!parse_double(tokens[static_cast<std::size_t>(i)], v[i])) {
        throw InputError(
            source_name, line_number,
            std::string(kFields[i]) + " " + quoted(tokens[static_cast<std::size_t>(i)]) + " is not a finite number");
      }
    }
    int64_t exists = 0;
    if (!parse_int64(tokens[4], exists) || (exists != 0 && exists != 1)) {
      throw InputError(source_name, line_number, std::string(kFields[4]) + " " + quoted(tokens[4]) + " is not 0 or 1");
    }
    PlanningQuery query;
    query.start = {v[0], v[1]};
    query.goal = {v[2], v[3]};
    query.path_should_exist = exists == 1;
    query.line = line_number;
    queries.push_back(query);
  }
  for (std::size_t i = static_cast<std::size_t>(count) + 1; i < lines.size(); ++i) {
    if (!is_blank(lines.line(i))) {
      throw InputError(source_name, static_cast<int>(i) + 1,
                       "unexpected content after the " + std::to_string(count) + " queries the first line declares");
    }
  }
  return queries;
}

std::vector<PlanningQuery> read_poses_file(const std::string& path, const PosesReadOptions& options) {
  // A query line is rarely over 100 bytes; allow generous whitespace.
  const std::size_t max_bytes = options.max_queries * 256 + 4096;
  return parse_poses_text(read_text_file(path, max_bytes), path, options);
}

}  // namespace botlab::planning
