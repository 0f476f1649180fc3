// botgui's window mode: without a display it fails before touching the GUI toolkit, with a
// message pointing to --png / --video; under Xvfb (xvfb-run -a) it plays a log, or shows what
// arrives over LCM (the file:// provider replays a log as live traffic, no network), quits after
// --quit-after seconds with exit 0, and its last frame shows the data where the view puts it.
// The Xvfb tests are skipped, saying why, when xvfb-run is not installed (scripts/setup.sh
// installs it).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "botgui_test_support.hpp"

namespace botlab::viewer::test {
namespace {

namespace fs = std::filesystem;

bool have_xvfb_run() { return std::system("command -v xvfb-run > /dev/null 2>&1") == 0; }

#define REQUIRE_XVFB()                                                                                               \
  do {                                                                                                               \
    if (!have_xvfb_run()) GTEST_SKIP() << "xvfb-run not found (apt-get install xvfb xauth): window mode not tested"; \
  } while (0)

// Checks a saved window frame: the synthetic log's final state in the auto-fitted view.
void expect_final_state(const std::string& png, const std::string& log) {
  const cv::Mat image = read_png(png);
  ASSERT_EQ(image.size(), cv::Size(900, 700));
  SceneFeeder feeder;
  HeadlessOptions o;
  o.size = {900, 700};
  const ViewTransform view = headless_view(o, content_box(final_scene(log, feeder)));
  EXPECT_LE(
      colour_distance(pixel(image, view, {SyntheticLog::kParticleX, SyntheticLog::kParticleY}), colours::kParticles),
      10);
  EXPECT_LE(colour_distance(pixel(image, view, {0.5, -0.4}), colours::kLidar), 10);
  EXPECT_EQ(pixel(image, view, SyntheticLog::full_map().cell_center({45, 10})), map_colour(-100));
  EXPECT_EQ(pixel(image, view, SyntheticLog::full_map().cell_center({59, 10})), map_colour(100));
}

TEST(BotguiWindow, WithoutADisplayItFailsAndSuggestsHeadlessRendering) {
  const std::string log = synthetic_log("botgui_no_display");
  const auto r =
      botlab::test::run_command("env -u DISPLAY -u WAYLAND_DISPLAY " + std::string(BOTGUI_EXE), "--log " + log);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(contains(r.output, "no display: neither DISPLAY nor WAYLAND_DISPLAY is set")) << r.output;
  EXPECT_TRUE(contains(r.output, "--png OUT.png")) << r.output;
  EXPECT_TRUE(contains(r.output, "--video OUT.mp4")) << r.output;
  // A DISPLAY with no X server behind it is caught the same way (Qt would abort the process).
  const auto stale = botlab::test::run_command("env -u WAYLAND_DISPLAY DISPLAY=:54321 " + std::string(BOTGUI_EXE),
                                               "--lcm-url memq://");
  EXPECT_EQ(stale.exit_code, 1) << stale.output;
  EXPECT_TRUE(contains(stale.output, "no X server answers on DISPLAY=':54321'")) << stale.output;
}

TEST(BotguiWindow, PlaysALogUnderXvfbAndQuits) {
  REQUIRE_XVFB();
  const std::string log = synthetic_log("botgui_xvfb_log");
  const std::string png = (fs::path(log).parent_path() / "window.png").string();
  // 3 s of wall time at speed 1 plays the whole 1 s log; the window then rests on its end.
  const auto r = botlab::test::run_command("xvfb-run -a " + std::string(BOTGUI_EXE),
                                           "--log " + log + " --size 900x700 --quit-after 3 --save-on-quit " + png);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "press h in the window for help")) << r.output;
  EXPECT_TRUE(contains(r.output, "frames in")) << r.output;
  expect_final_state(png, log);
}

TEST(BotguiWindow, ShowsLiveLcmTrafficUnderXvfb) {
  REQUIRE_XVFB();
  const std::string log = synthetic_log("botgui_xvfb_live");
  const std::string png = (fs::path(log).parent_path() / "live.png").string();
  const std::size_t events = read_log_file(log).size();
  const auto r = botlab::test::run_command(
      "xvfb-run -a " + std::string(BOTGUI_EXE),
      "--lcm-url 'file://" + log + "?speed=0' --size 900x700 --quit-after 3 --save-on-quit " + png);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, ", " + std::to_string(events) + " LCM messages")) << r.output;
  expect_final_state(png, log);
}

}  // namespace
}  // namespace botlab::viewer::test
