// The LCM edge: messages -> scene (each channel, rejected bytes, the lidar's clockwise angles and
// ray-by-ray placement), log playback (seeking back equals playing forward), notes on missing
// channels, the path message.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "../../support/test_paths.hpp"
#include "botlab/common/input_error.hpp"
#include "botlab/messages/message_types.hpp"
#include "botlab/viewer/lcm/annotate.hpp"
#include "botlab/viewer/lcm/log_playback.hpp"
#include "botlab/viewer/lcm/scene_feeder.hpp"
#include "lcmtypes/particles_t.hpp"
#include "synthetic_log.hpp"

namespace botlab::viewer {
namespace {

using test::SyntheticLog;

std::string synthetic_log(const std::string& name, const std::vector<std::string>& channels = {}) {
  const auto path = (test::scratch_dir(name) / "synthetic.log").string();
  SyntheticLog::write(path, channels);
  return path;
}

void feed_all(SceneFeeder& feeder, const std::string& path) {
  for (const LogEvent& e : read_log_file(path)) feeder.handle(e.channel, e.data, e.timestamp_us);
}

TEST(SceneFeeder, EveryChannelLandsInTheScene) {
  SceneFeeder feeder;
  feed_all(feeder, synthetic_log("feeder_all"));
  const Scene& s = feeder.scene();
  ASSERT_TRUE(s.map);
  EXPECT_EQ(s.map->cells(), SyntheticLog::full_map().cells());
  EXPECT_NEAR(s.map->meters_per_cell(), 0.05, 1e-7);  // float in the message
  EXPECT_EQ(s.map_version, 2u);
  ASSERT_TRUE(s.particles);
  EXPECT_EQ(s.particles->size(), 200u);
  ASSERT_TRUE(s.path);
  ASSERT_EQ(s.path->size(), 3u);
  EXPECT_NEAR((*s.path)[1].x, 1.6, 1e-6);
  ASSERT_TRUE(s.exploration);
  EXPECT_EQ(s.exploration->state, 1);
  EXPECT_EQ(s.exploration->team_number, 7);
  EXPECT_EQ(s.pose(PoseSource::kTruth).poses_received, 101u);
  EXPECT_EQ(s.pose(PoseSource::kSlam).poses_received, 11u);
  EXPECT_EQ(s.pose(PoseSource::kOdometry).poses_received, 51u);
  EXPECT_NEAR(s.pose(PoseSource::kOdometry).latest->pose.y, -0.1, 1e-6);
  EXPECT_EQ(s.start_us, SyntheticLog::kStartUs);
  EXPECT_NEAR(s.elapsed_s(), 1.0, 1e-9);
  EXPECT_TRUE(feeder.problems().empty());
}

TEST(SceneFeeder, ClockwiseLidarRaysLandOnTheRobotsRight) {
  SceneFeeder feeder;
  feed_all(feeder, synthetic_log("feeder_lidar"));
  const Scene& s = feeder.scene();
  ASSERT_TRUE(s.scan);
  EXPECT_EQ(s.scan->pose_source, PoseSource::kSlam);
  ASSERT_EQ(s.scan->rays.size(), 91u);
  for (const slam::ScanRay& r : s.scan->rays) {
    EXPECT_NEAR(r.origin.x, 0.5, 1e-6);  // the last SLAM pose (0.5, 0, heading +x)
    EXPECT_LE(r.end.y, 1e-6);            // clockwise sensor angles 0..pi: the right-hand side
    EXPECT_NEAR(std::hypot(r.end.x - r.origin.x, r.end.y - r.origin.y), SyntheticLog::kLidarRange, 1e-5);
  }
  // Sensor angle pi/2 clockwise points straight to the right: (0.5, -0.4).
  EXPECT_NEAR(s.scan->rays[45].end.x, 0.5, 1e-5);
  EXPECT_NEAR(s.scan->rays[45].end.y, -0.4, 1e-5);

  FeederOptions ccw;
  ccw.lidar_convention = slam::AngleConvention::kCounterClockwise;
  SceneFeeder mirrored(ccw);
  feed_all(mirrored, synthetic_log("feeder_lidar_ccw"));
  EXPECT_NEAR(mirrored.scene().scan->rays[45].end.y, 0.4, 1e-5);
}

TEST(SceneFeeder, RaysArePlacedByEachRaysOwnTimeFromThePoseHistory) {
  // A scan whose rays span 0.1 s while the robot moves at 1 m/s along x: each ray starts where
  // the robot was at its time, and the poses may arrive after the scan.
  SceneFeeder feeder;
  lcmtypes::lidar_t scan;
  scan.utime = 1'100'000;
  scan.num_ranges = 3;
  scan.ranges = {1.0f, 1.0f, 1.0f};
  scan.thetas = {0.0f, 0.0f, 0.0f};
  scan.times = {1'000'000, 1'050'000, 1'100'000};
  scan.intensities = {0, 0, 0};
  feeder.handle("LIDAR", encode_message(scan), 1'100'000);
  EXPECT_FALSE(feeder.scene().scan);  // no pose yet
  EXPECT_FALSE(feeder.scan_problem().empty());
  for (int k = 0; k <= 10; ++k) {
    const TimestampUs t = 1'000'000 + k * 10'000;
    feeder.handle("SLAM_POSE", encode_message(to_pose_message({t, {0.01 * k, 0.0, 0.0}})), 1'100'000 + k);
  }
  const Scene& s = feeder.scene();
  ASSERT_TRUE(s.scan);
  ASSERT_EQ(s.scan->rays.size(), 3u);
  EXPECT_NEAR(s.scan->rays[0].origin.x, 0.00, 1e-6);  // poses are float in the message
  EXPECT_NEAR(s.scan->rays[1].origin.x, 0.05, 1e-6);
  EXPECT_NEAR(s.scan->rays[2].origin.x, 0.10, 1e-6);
  EXPECT_TRUE(feeder.scan_problem().empty());
}

TEST(SceneFeeder, BadMessagesAreCountedNotThrown) {
  SceneFeeder feeder;
  feeder.handle("SLAM_MAP", {1, 2, 3}, 10);
  lcmtypes::occupancy_grid_t bad = to_grid_message(SyntheticLog::full_map(), 11);
  bad.width = 7;  // width * height != num_cells
  feeder.handle("SLAM_MAP", encode_message(bad), 11);
  feeder.handle("SLAM_POSE", encode_message(to_pose_message({1, {std::nan(""), 0.0, 0.0}})), 12);
  feeder.handle("SOMETHING_ELSE", {9, 9}, 13);
  EXPECT_FALSE(feeder.scene().map);
  EXPECT_EQ(feeder.counters().at("SLAM_MAP").received, 2u);
  EXPECT_EQ(feeder.counters().at("SLAM_MAP").rejected, 2u);
  EXPECT_EQ(feeder.counters().at("SLAM_POSE").rejected, 1u);
  EXPECT_EQ(feeder.counters().count("SOMETHING_ELSE"), 0u);
  const auto problems = feeder.problems();
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("SLAM_MAP: 2 of 2 messages rejected"), std::string::npos) << problems[0];
  EXPECT_EQ(feeder.scene().now_us, 13);
}

TEST(LogPlayer, SeekingBackGivesTheSameSceneAsPlayingForward) {
  const std::string path = synthetic_log("player_seek");
  LogPlayer forward(path, {});
  forward.seek(0.35);
  LogPlayer back(path, {});
  back.seek(1.0);
  back.seek(0.35);
  const Scene& a = forward.feeder().scene();
  const Scene& b = back.feeder().scene();
  ASSERT_TRUE(a.map && b.map);
  EXPECT_EQ(a.map->cells(), SyntheticLog::half_map().cells());  // the second map comes at 0.5 s
  EXPECT_EQ(b.map->cells(), a.map->cells());
  EXPECT_EQ(a.map_version, 1u);
  for (std::size_t i = 0; i < kNumPoseSources; ++i) {
    ASSERT_EQ(a.poses[i].trace.size(), b.poses[i].trace.size()) << i;
    EXPECT_EQ(a.poses[i].latest->utime, b.poses[i].latest->utime) << i;
  }
  ASSERT_TRUE(a.particles && b.particles);
  EXPECT_EQ(a.particles_utime, b.particles_utime);
  ASSERT_TRUE(a.path && b.path);  // published at 0.3 s
  ASSERT_TRUE(a.scan && b.scan);
  ASSERT_EQ(a.scan->rays.size(), b.scan->rays.size());
  EXPECT_NEAR(a.scan->rays[10].end.x, b.scan->rays[10].end.x, 1e-12);
  EXPECT_EQ(a.now_us, b.now_us);
  EXPECT_NEAR(forward.position_s(), 0.35, 1e-12);

  back.seek(0.25);
  EXPECT_FALSE(back.feeder().scene().path);  // not yet published
  back.seek(-5.0);
  EXPECT_EQ(back.position_s(), 0.0);
  back.seek(99.0);
  EXPECT_NEAR(back.position_s(), 1.0, 1e-12);
}

TEST(LogPlayer, EmptyOrMissingLogsAreInputErrors) {
  const auto dir = test::scratch_dir("player_empty");
  { std::ofstream((dir / "empty.log").string()); }
  EXPECT_THROW(LogPlayer((dir / "empty.log").string(), {}), InputError);
  EXPECT_THROW(LogPlayer((dir / "missing.log").string(), {}), InputError);
  EXPECT_THROW(survey_log((dir / "empty.log").string(), {}), InputError);
}

TEST(LogOverview, SurveyKnowsChannelsSpanAndContent) {
  const LogOverview o = survey_log(synthetic_log("survey"), {});
  EXPECT_NEAR(o.duration_s(), 1.0, 1e-9);
  EXPECT_EQ(o.channel_events.at("TRUE_POSE"), 101u);
  EXPECT_TRUE(o.channels().count("LIDAR"));
  EXPECT_TRUE(o.problems.empty());
  // Known cells cover the whole 3 m x 2 m map.
  EXPECT_NEAR(o.content.min_x, -1.0, 1e-6);
  EXPECT_NEAR(o.content.max_x, 2.0, 1e-6);
  EXPECT_NEAR(o.content.max_y, 1.0, 1e-6);
}

TEST(LayerNotes, MissingChannelsAreNamedWithTheirLayers) {
  const std::string path = synthetic_log("notes", {"TRUE_POSE", "LIDAR"});
  SceneFeeder feeder;
  feed_all(feeder, path);
  const std::set<std::string> channels = {"TRUE_POSE", "LIDAR"};
  const auto notes = layer_notes(feeder, LayerVisibility{}, &channels);
  auto has = [&](const std::string& text) {
    for (const auto& n : notes) {
      if (n.find(text) != std::string::npos) return true;
    }
    return false;
  };
  EXPECT_TRUE(has("no SLAM_MAP in the log: map, distances, frontiers hidden"));
  EXPECT_TRUE(has("no SLAM_PARTICLES in the log: particles hidden"));
  EXPECT_TRUE(has("no CONTROLLER_PATH in the log: path hidden"));
  EXPECT_FALSE(has("TRUE_POSE"));
  EXPECT_FALSE(has("LIDAR"));  // placed by the true pose (no SLAM pose in this log)
  EXPECT_EQ(feeder.scene().scan->pose_source, PoseSource::kTruth);
  // Live: nothing is known to be absent, only not yet here.
  EXPECT_TRUE([&] {
    for (const auto& n : layer_notes(feeder, LayerVisibility{}, nullptr)) {
      if (n == "waiting for SLAM_MAP (map, distances, frontiers)") return true;
    }
    return false;
  }());
  // A hidden layer needs nothing.
  LayerVisibility no_particles;
  no_particles.set(Layer::kParticles, false);
  for (const auto& n : layer_notes(feeder, no_particles, &channels))
    EXPECT_EQ(n.find("SLAM_PARTICLES"), std::string::npos);
}

TEST(Annotate, TitleTimeAndSlider) {
  EXPECT_EQ(log_title("/a/b/x.log", 5), "x.log");
  EXPECT_EQ(log_title("x.log", 1512764635000000LL), "x.log  2017-12-08 20:23:55 UTC");
  SceneFeeder feeder;
  feed_all(feeder, synthetic_log("annotate"));
  PlaybackState p;
  p.position_s = 0.25;
  p.duration_s = 1.0;
  LogProblem damage;
  damage.offset = 123;
  damage.message = "bad sync word";
  const Annotations a = frame_annotations("t", p, feeder, LayerVisibility{}, nullptr, {damage});
  EXPECT_EQ(a.time_line, "t 0.25 s of 1.00 s");
  ASSERT_TRUE(a.slider);
  EXPECT_DOUBLE_EQ(*a.slider, 0.25);
  ASSERT_FALSE(a.notes.empty());
  EXPECT_NE(a.notes.back().find("log damaged: 1 problem"), std::string::npos) << a.notes.back();
  p.live = true;
  EXPECT_FALSE(frame_annotations("t", p, feeder, LayerVisibility{}, nullptr, {}).slider);
}

TEST(PathMessage, RoundTripsThroughTheFeeder) {
  const std::vector<Pose2> path = {{0, 0, 0}, {1, 2, 0.5}};
  const lcmtypes::robot_path_t msg = to_path_message(path, 42);
  EXPECT_EQ(msg.path_length, 2);
  SceneFeeder feeder;
  feeder.handle("CONTROLLER_PATH", encode_message(msg), 42);
  ASSERT_TRUE(feeder.scene().path);
  EXPECT_NEAR((*feeder.scene().path)[1].y, 2.0, 1e-6);
  EXPECT_EQ(feeder.scene().path_utime, 42);
}

TEST(HypothesesMessage, LandsInTheSceneAndAnEmptyOneClearsIt) {
  lcmtypes::particles_t msg;
  msg.utime = 9;
  for (const auto& [x, w] : {std::pair{1.0, 0.7}, std::pair{-2.0, 0.3}}) {
    lcmtypes::particle_t p;
    p.pose.x = static_cast<float>(x);
    p.pose.y = 0.5f;
    p.pose.theta = 1.0f;
    p.parent_pose = p.pose;
    p.weight = w;
    msg.particles.push_back(p);
  }
  msg.num_particles = 2;
  SceneFeeder feeder;
  feeder.handle(channels::kSlamHypotheses, encode_message(msg), 9);
  ASSERT_TRUE(feeder.scene().hypotheses);
  ASSERT_EQ(feeder.scene().hypotheses->size(), 2u);
  EXPECT_NEAR((*feeder.scene().hypotheses)[1].pose.x, -2.0, 1e-6);
  EXPECT_NEAR((*feeder.scene().hypotheses)[0].weight, 0.7, 1e-9);
  EXPECT_EQ(feeder.scene().hypotheses_utime, 9);
  EXPECT_FALSE(feeder.scene().particles);  // its own channel, not the particles'
  msg.particles.clear();
  msg.num_particles = 0;
  feeder.handle(channels::kSlamHypotheses, encode_message(msg), 10);
  ASSERT_TRUE(feeder.scene().hypotheses);
  EXPECT_TRUE(feeder.scene().hypotheses->empty());
  feeder.handle(channels::kSlamHypotheses, {1, 2, 3}, 11);
  EXPECT_FALSE(feeder.problems().empty());
}

TEST(TourMessage, LandsInTheScene) {
  const lcmtypes::robot_path_t msg = to_path_message({{1, 2, 0}, {3, -1, 0}, {0, 0, 0}}, 7);
  SceneFeeder feeder;
  feeder.handle("EXPLORATION_TOUR", encode_message(msg), 7);
  ASSERT_TRUE(feeder.scene().tour);
  ASSERT_EQ(feeder.scene().tour->size(), 3u);
  EXPECT_NEAR((*feeder.scene().tour)[1].x, 3.0, 1e-6);
  EXPECT_NEAR((*feeder.scene().tour)[1].y, -1.0, 1e-6);
}

}  // namespace
}  // namespace botlab::viewer
