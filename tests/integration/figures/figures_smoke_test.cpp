// scripts/figures/make_figures.sh --quick into a scratch folder: every figure the issue names is a
// real picture (decodes, report-sized, many colours, not one flat colour) and the page shows each.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "../../support/run_command.hpp"
#include "../../support/test_paths.hpp"

namespace botlab {
namespace {

// The report's figures (issue 7): motor calibration, FF vs FF+PD wheel steps, odometry
// rectangle, gyrodometry, robot-frame steps, the square x 4 and its velocities, particles along
// the square, SLAM vs odometry pose error, obstacle distances, an A* path with the driven path,
// an explored map.
const char* const kFigures[] = {"calibration",        "wheel-steps", "odometry-rectangle", "gyrodometry",
                                "body-steps",         "rtr-square",  "particles-square",   "pose-error",
                                "obstacle-distances", "astar-path",  "explored-map"};

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Distinct colours among the image's pixels (every 3rd pixel each way), up to `cap`.
std::size_t distinct_colours(const cv::Mat& image, std::size_t cap) {
  std::set<uint32_t> colours;
  for (int r = 0; r < image.rows && colours.size() < cap; r += 3) {
    for (int c = 0; c < image.cols; c += 3) {
      const cv::Vec3b p = image.at<cv::Vec3b>(r, c);
      colours.insert(static_cast<uint32_t>(p[0]) << 16 | static_cast<uint32_t>(p[1]) << 8 | p[2]);
    }
  }
  return colours.size();
}

TEST(FiguresSmoke, QuickRunMakesEveryFigureAndThePageShowsEach) {
  if (test::run_command("/usr/bin/python3", "-c 'import matplotlib, numpy'").exit_code != 0) {
    GTEST_SKIP() << "/usr/bin/python3 has no matplotlib/numpy (apt-get install python3-matplotlib "
                    "python3-numpy, as scripts/setup.sh does): figures not made";
  }
  const auto out = test::scratch_dir("figures_smoke");
  const auto run = test::run_command("BOTLAB_BUILD=" + std::string(BOTLAB_BINARY_DIR) + " " +
                                         (test::source_dir() / "scripts/figures/make_figures.sh").string(),
                                     out.string() + " --quick --seed 2");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string page = read_text(out / "index.md");
  ASSERT_FALSE(page.empty()) << "no " << (out / "index.md");
  EXPECT_NE(page.find("Quick configuration"), std::string::npos);
  EXPECT_NE(page.find("seed 2"), std::string::npos);
  for (const char* name : kFigures) {
    SCOPED_TRACE(name);
    const auto png = out / (std::string(name) + ".png");
    ASSERT_TRUE(std::filesystem::exists(png)) << png;
    const cv::Mat image = cv::imread(png.string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(image.empty()) << png << " does not decode as an image";
    EXPECT_GE(image.cols, 600) << png;
    EXPECT_GE(image.rows, 400) << png;
    // A plot has text, lines and fills in many colours; a blank or failed one has a few.
    EXPECT_GE(distinct_colours(image, 200), 100u) << png;
    cv::Scalar mean, stddev;
    cv::meanStdDev(image, mean, stddev);
    EXPECT_GT(stddev[0], 10.0) << png;
    EXPECT_NE(page.find("](" + std::string(name) + ".png)"), std::string::npos) << "index.md does not show " << png;
  }
  // Every picture the page shows exists (none misnamed), and no number is left unformatted.
  const std::regex image_ref(R"(\]\(([^)]+\.png)\))");
  int shown = 0;
  for (auto it = std::sregex_iterator(page.begin(), page.end(), image_ref); it != std::sregex_iterator(); ++it) {
    ++shown;
    EXPECT_TRUE(std::filesystem::exists(out / (*it)[1].str())) << (*it)[1].str();
  }
  EXPECT_EQ(shown, static_cast<int>(std::size(kFigures)));
  EXPECT_FALSE(std::regex_search(page, std::regex(R"(\b(nan|inf)\b)"))) << "a number the page could not format";
  EXPECT_EQ(page.find("{"), std::string::npos);
  // The runs' logs are ~70 MB: kept only to look at a failure.
  if (!HasFailure()) std::filesystem::remove_all(out);
}

TEST(FiguresSmoke, BadOptionsAreRefusedClearly) {
  const std::string script = (test::source_dir() / "scripts/figures/make_figures.sh").string();
  const std::string env = "BOTLAB_BUILD=" + std::string(BOTLAB_BINARY_DIR) + " ";
  auto r = test::run_command(env + script, "--bogus");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("unknown option --bogus"), std::string::npos) << r.output;
  r = test::run_command(env + script, "--seed x1");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("--seed must be a non-negative integer"), std::string::npos) << r.output;
  r = test::run_command("BOTLAB_BUILD=/nonexistent " + script, test::scratch_dir("figures_nobuild").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("/nonexistent/sim/botlab-sim not found"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace botlab
