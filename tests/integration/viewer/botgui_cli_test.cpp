// botgui headless on a synthetic log with known contents: the PNG's pixels at computed screen
// positions show the map, the particle cloud, the path, the poses, the lidar hits and the
// frontier; --at picks the state as of a time; videos have one frame per step; bad input is
// refused clearly; damaged logs are read as botlab-log reads them.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include <opencv2/videoio.hpp>

#include "botgui_test_support.hpp"
#include "botlab/viewer/lcm/log_playback.hpp"

namespace botlab::viewer::test {
namespace {

namespace fs = std::filesystem;

// The options botgui uses for `--view -1,-1,2,1 --size 900x700`.
ViewTransform test_view() {
  HeadlessOptions o;
  o.size = {900, 700};
  WorldBox box;
  box.add(Point2{-1.0, -1.0});
  box.add(Point2{2.0, 1.0});
  o.view_box = box;
  return headless_view(o, {});
}
const char kViewArgs[] = " --view -1,-1,2,1 --size 900x700";

TEST(BotguiPng, MapParticlesPathPosesLidarAndFrontierAreWhereTheyShouldBe) {
  const std::string log = synthetic_log("botgui_png");
  const std::string png = (fs::path(log).parent_path() / "end.png").string();
  const auto r = botgui("--log " + log + " --png " + png + kViewArgs + " --hide hud");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const cv::Mat image = read_png(png);
  ASSERT_EQ(image.size(), cv::Size(900, 700));
  const ViewTransform view = test_view();
  const OccupancyGrid map = SyntheticLog::full_map();
  // Map cells: a wall, the box obstacle, free floor, the unknown block.
  EXPECT_EQ(pixel(image, view, map.cell_center({0, 20})), map_colour(100));
  EXPECT_EQ(pixel(image, view, map.cell_center({7, 5})), map_colour(100));
  EXPECT_EQ(pixel(image, view, {-0.3, -0.3}), map_colour(-100));
  EXPECT_EQ(pixel(image, view, map.cell_center({53, 35})), map_colour(0));
  // Outside the map: background.
  EXPECT_EQ(pixel(image, view, {-1.05, 0.0}), colours::kBackground);
  // The frontier along the unknown block's left edge.
  EXPECT_EQ(pixel(image, view, map.cell_center({47, 33})), colours::kFrontier);
  // The particle cloud, the path's first and second segments.
  EXPECT_LE(
      colour_distance(pixel(image, view, {SyntheticLog::kParticleX, SyntheticLog::kParticleY}), colours::kParticles),
      10);
  EXPECT_LE(colour_distance(pixel(image, view, {0.4, 0.6}), colours::kPath), 40);
  EXPECT_LE(colour_distance(pixel(image, view, {1.6, 0.0}), colours::kPath), 40);
  // The SLAM pose (drawn over the identical true pose): ring of 0.1 m around (0.5, 0).
  EXPECT_LE(colour_distance(pixel(image, view, {0.4, 0.0}), colours::kSlam), 40);
  // The clockwise lidar: its ray at sensor angle pi/2 hits (0.5, -0.4), on the robot's right.
  EXPECT_LE(colour_distance(pixel(image, view, {0.5, -0.4}), colours::kLidar), 10);
  EXPECT_EQ(pixel(image, view, {0.5, 0.4}), map_colour(-100));  // nothing on its left
  EXPECT_NE(r.output.find("at 1.00 s of 1.00 s"), std::string::npos) << r.output;
}

TEST(BotguiPng, AtShowsTheStateAsOfThatTime) {
  const std::string log = synthetic_log("botgui_at");
  const std::string png = (fs::path(log).parent_path() / "at.png").string();
  const auto r = botgui("--log " + log + " --png " + png + " --at 0.25" + kViewArgs + " --hide hud");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const cv::Mat image = read_png(png);
  const ViewTransform view = test_view();
  const OccupancyGrid map = SyntheticLog::full_map();
  // At 0.25 s the first map (left half known) is the latest, and the path (0.3 s) is not yet out.
  EXPECT_EQ(pixel(image, view, map.cell_center({40, 10})), map_colour(0));
  EXPECT_EQ(pixel(image, view, map.cell_center({20, 10})), map_colour(-100));
  EXPECT_EQ(pixel(image, view, map.cell_center({45, 32})), map_colour(0));  // (0.4, 0.6) is path there later
  // The robot is at x = -0.3 (SLAM at 10 Hz: its pose of 0.2 s), not yet at 0.5.
  EXPECT_LE(colour_distance(pixel(image, view, {SyntheticLog::truth_at(0.2).x - 0.1, 0.0}), colours::kSlam), 40);
  EXPECT_GT(colour_distance(pixel(image, view, {0.5, -0.4}), colours::kLidar), 100);  // no lidar hit there yet
}

TEST(BotguiPng, HudAddsTextButLeavesTheMapAlone) {
  const std::string log = synthetic_log("botgui_hud");
  const fs::path dir = fs::path(log).parent_path();
  ASSERT_EQ(botgui("--log " + log + " --png " + (dir / "hud.png").string() + kViewArgs).exit_code, 0);
  ASSERT_EQ(botgui("--log " + log + " --png " + (dir / "plain.png").string() + kViewArgs + " --hide hud").exit_code, 0);
  const cv::Mat hud = read_png((dir / "hud.png").string());
  const cv::Mat plain = read_png((dir / "plain.png").string());
  const ViewTransform view = test_view();
  EXPECT_EQ(pixel(hud, view, {-0.3, -0.3}), pixel(plain, view, {-0.3, -0.3}));
  EXPECT_EQ(pixel(hud, view, {SyntheticLog::kParticleX, SyntheticLog::kParticleY}),
            pixel(plain, view, {SyntheticLog::kParticleX, SyntheticLog::kParticleY}));
  // Panels (title at the top left, slider at the bottom) are drawn.
  EXPECT_GT(cv::norm(hud(cv::Rect(0, 0, 300, 40)), plain(cv::Rect(0, 0, 300, 40))), 0.0);
  EXPECT_GT(cv::norm(hud.row(hud.rows - 10), plain.row(plain.rows - 10)), 0.0);
}

TEST(BotguiPng, LayersWhoseChannelsAreMissingAreHiddenWithANote) {
  const std::string log = synthetic_log("botgui_missing", {"TRUE_POSE"});
  const std::string png = (fs::path(log).parent_path() / "truth.png").string();
  const auto r = botgui("--log " + log + " --png " + png + kViewArgs);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* note :
       {"no SLAM_MAP in the log: map, distances, frontiers hidden", "no SLAM_PARTICLES in the log: particles hidden",
        "no LIDAR in the log: lidar hidden", "no CONTROLLER_PATH in the log: path hidden"}) {
    EXPECT_TRUE(contains(r.output, note)) << note << "\n" << r.output;
  }
  EXPECT_FALSE(contains(r.output, "no TRUE_POSE"));
  const cv::Mat image = read_png(png);
  EXPECT_EQ(pixel(image, test_view(), {-0.3, -0.3}), colours::kBackground);  // no map
  EXPECT_LE(colour_distance(pixel(image, test_view(), {0.4, 0.0}), colours::kTruth), 40);
}

TEST(BotguiPng, DamagedLogsAreReportedAsBotlabLogReportsThemAndStillDrawn) {
  const std::string log = synthetic_log("botgui_damaged");
  // Break the sync word of an event in the middle and cut the last event short.
  std::vector<LogEvent> events = read_log_file(log);
  const uint64_t broken = events[events.size() / 2].file_offset;
  std::ifstream in(log, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), {});
  in.close();
  bytes[broken] = 0x00;
  bytes.resize(bytes.size() - 7);
  {
    std::ofstream out(log, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  const std::string png = (fs::path(log).parent_path() / "damaged.png").string();
  const auto r = botgui("--log " + log + " --png " + png + kViewArgs + " --hide hud");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "warning: corrupt at byte " + std::to_string(broken))) << r.output;
  EXPECT_TRUE(contains(r.output, "truncated")) << r.output;
  // The same problems, word for word, as botlab-log's.
  const auto info = botlab::test::run_command(BOTLAB_LOG_EXE, "info " + log);
  std::istringstream lines(info.output);
  int compared = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("problem: ", 0) != 0) continue;
    EXPECT_TRUE(contains(r.output, "warning: " + line.substr(9))) << line << "\n" << r.output;
    ++compared;
  }
  EXPECT_EQ(compared, 2) << info.output;
  // Everything else is drawn.
  const cv::Mat image = read_png(png);
  EXPECT_EQ(pixel(image, test_view(), SyntheticLog::full_map().cell_center({7, 5})), map_colour(100));
}

TEST(BotguiPng, BadInputIsRefusedWithAClearMessage) {
  const std::string log = synthetic_log("botgui_bad");
  const std::string dir = fs::path(log).parent_path().string();
  struct Case {
    std::string args;
    int exit_code;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"--log " + log + " --png " + dir + "/x.png --at 5", 1, "--at 5.000 s is beyond the end of the log"},
      {"--log " + log + " --png " + dir + "/x.png --at -1", 1, "--at must be >= 0"},
      {"--log " + log + " --video " + dir + "/x.mkv", 2, "unknown video extension '.mkv' (use .mp4 or .avi)"},
      {"--log " + log + " --video " + dir + "/noextension", 2, "unknown video extension ''"},
      {"--log " + log + " --lcm-url memq://", 2, "give exactly one of --lcm-url and --log"},
      {"--lcm-url memq:// --png " + dir + "/x.png", 2, "--png and --video render a log"},
      {"--log " + log + " --png " + dir + "/x.png --hide lidr", 2, "unknown layer 'lidr'"},
      {"--log " + log + " --png " + dir + "/x.png --size 100", 2, "expected WIDTHxHEIGHT"},
      {"--log " + log + " --png " + dir + "/x.png --view 1,0,0,1", 2, "x0 < x1"},
      {"--log " + log + " --video " + dir + "/x.avi --fps 0", 2, "--fps must be in (0, 120]"},
      {"--log " + log + " --png /nonexistent-dir/x.png", 1, "cannot write PNG"},
      {"--log " + dir + "/missing.log --png " + dir + "/x.png", 105, "File does not exist"},
  };
  for (const Case& c : cases) {
    const auto r = botgui(c.args);
    EXPECT_EQ(r.exit_code, c.exit_code) << c.args << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, c.message)) << c.args << "\n" << r.output;
  }
  EXPECT_FALSE(fs::exists(dir + "/x.png"));
}

TEST(BotguiVideo, OneFramePerStepOfLogTime) {
  const std::string log = synthetic_log("botgui_video");
  const fs::path dir = fs::path(log).parent_path();
  for (const char* name : {"run.avi", "run.mp4"}) {
    const std::string out = (dir / name).string();
    const auto r = botgui("--log " + log + " --video " + out + " --fps 20 --speed 0.5 --size 320x240");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    // 1 s of log at 0.5 s of log per video second and 20 fps: a frame every 25 ms, 41 frames.
    EXPECT_TRUE(contains(r.output, "frame 41/41")) << r.output;
    EXPECT_TRUE(contains(r.output, "41 frames (320x240, 20 fps, speed x0.5")) << r.output;
    cv::VideoCapture video(out);
    ASSERT_TRUE(video.isOpened()) << out;
    int frames = 0;
    cv::Mat frame, last;
    while (video.read(frame)) {
      ASSERT_EQ(frame.size(), cv::Size(320, 240));
      last = frame.clone();
      ++frames;
    }
    EXPECT_EQ(frames, 41) << out;
    EXPECT_FALSE(last.empty());
  }
}

}  // namespace
}  // namespace botlab::viewer::test
