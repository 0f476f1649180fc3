#pragma once
// Shared by the botgui integration tests: running botgui, reading its PNGs, checking colours.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "../../support/run_command.hpp"
#include "../../support/test_paths.hpp"
#include "../../unit/viewer/synthetic_log.hpp"
#include "botlab/viewer/lcm/headless.hpp"
#include "botlab/viewer/lcm/scene_feeder.hpp"

namespace botlab::viewer::test {

using botlab::test::SyntheticLog;

inline botlab::test::CommandResult botgui(const std::string& args) {
  return botlab::test::run_command(BOTGUI_EXE, args);
}

inline std::string synthetic_log(const std::string& name, const std::vector<std::string>& channels = {}) {
  const auto path = (botlab::test::scratch_dir(name) / "synthetic.log").string();
  SyntheticLog::write(path, channels);
  return path;
}

inline cv::Mat read_png(const std::string& path) {
  cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
  EXPECT_FALSE(image.empty()) << "cannot read " << path;
  return image;
}

inline int colour_distance(const cv::Vec3b& a, const cv::Vec3b& b) {
  int d = 0;
  for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(int(a[k]) - int(b[k])));
  return d;
}

// The pixel that shows world point p in `image` through `view` (the test fails if off-image).
inline cv::Vec3b pixel(const cv::Mat& image, const ViewTransform& view, Point2 p) {
  const cv::Point q = view.pixel_index(p);
  EXPECT_TRUE(q.x >= 0 && q.y >= 0 && q.x < image.cols && q.y < image.rows) << p.x << ", " << p.y;
  return image.at<cv::Vec3b>(std::clamp(q.y, 0, image.rows - 1), std::clamp(q.x, 0, image.cols - 1));
}

// The scene a whole log leaves, built as botgui builds it.
inline Scene final_scene(const std::string& log_path, SceneFeeder& feeder) {
  for (const LogEvent& e : read_log_file(log_path)) feeder.handle(e.channel, e.data, e.timestamp_us);
  return feeder.scene();
}

inline bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

}  // namespace botlab::viewer::test
