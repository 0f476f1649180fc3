// Global localization end to end: seeded random starts on the simulator (the experiment's own
// trial, botlab-sim-experiment global-localization), and the real sweep_drive_square log on the
// staff map, offline and live, with the lines the slam program prints.
#include <cmath>
#include <stdexcept>
#include <sstream>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "botlab/apps/slam_node/slam_live.hpp"
#include "botlab/common/map_file.hpp"
#include "botlab/messages/log_file.hpp"
#include "botlab/messages/message_types.hpp"
#include "lcmtypes/particles_t.hpp"
#include "lcmtypes/pose_xyt_t.hpp"
#include "sim/experiments/global_localization_experiment.hpp"
#include "sim/experiments/localization_worlds.hpp"
#include "tests/integration/slam/slam_test_support.hpp"

namespace botlab::test {
namespace {

namespace ex = botlab::sim::experiments;

constexpr char kSquare[] = "sweep_drive_square_10mx10m_5cm";
constexpr char kStaffMap[] = "drive_square_10mx10m_5cm";

// Each trial: confident within max_scans (the target is 20), within 0.1 m and 0.1 rad of
// the truth then and at every scan after, never confident while wrong.
void expect_trials_localize(const OccupancyGrid& map, const std::string& name, const std::vector<uint64_t>& seeds,
                            int max_scans = 20) {
  ex::GlobalLocalizationExperimentOptions o = ex::default_global_localization_experiment();
  o.duration_s = 6.0;
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    const ex::GlobalLocalizationTrial t =
        ex::run_global_localization_trial(map, name, static_cast<int>(i), seeds[i], o);
    SCOPED_TRACE(name + " seed " + std::to_string(seeds[i]));
    EXPECT_GE(t.scans, 55);  // 6 s of 10 Hz scans
    ASSERT_TRUE(t.confident_scan.has_value());
    EXPECT_LE(*t.confident_scan, max_scans);
    EXPECT_LT(t.error_at_confident_m, 0.1);
    EXPECT_LT(t.error_at_confident_rad, 0.1);
    EXPECT_TRUE(t.stayed_correct);
    EXPECT_LT(t.max_error_after_m, 0.1);
    EXPECT_EQ(t.false_confident_scans, 0);
    EXPECT_EQ(t.success, *t.confident_scan <= 20);
    EXPECT_GT(t.driven_m, 0.3);  // it localized while driving
    EXPECT_EQ(t.collisions, 0u);
    // The initial spread, then KLD-sampling's least count once converged.
    EXPECT_EQ(t.max_particles, static_cast<std::size_t>(o.slam.global.initial_particles));
    EXPECT_EQ(t.final_particles, static_cast<std::size_t>(o.slam.filter.num_particles));
  }
}

TEST(LocalizationWorlds, MazeSpecsParseAndBadOnesSayWhatIsWrong) {
  const explore::MazeSpec s = ex::parse_maze_spec("7x6:0.45:101");
  EXPECT_EQ(s.columns, 7);
  EXPECT_EQ(s.rows, 6);
  EXPECT_DOUBLE_EQ(s.corridor_m, 0.45);
  EXPECT_EQ(s.seed, 101u);
  EXPECT_DOUBLE_EQ(s.loop_fraction, 0.15);
  EXPECT_EQ(s.name, "maze_7x6_0p45m_s101");
  EXPECT_EQ(ex::parse_maze_spec("6x6:0.5:7:0.4").name, "maze_6x6_0p5m_s7_l0p4");
  EXPECT_DOUBLE_EQ(ex::parse_maze_spec("6x6:0.5:7:0.4").loop_fraction, 0.4);
  auto error_of = [](const std::string& spec) {
    try {
      ex::parse_maze_spec(spec);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("7x7:0.5").find("3 or 4 parts"), std::string::npos);
  EXPECT_NE(error_of("7by7:0.5:1").find("COLUMNSxROWS"), std::string::npos);
  EXPECT_NE(error_of("7x7:wide:1").find("corridor 'wide'"), std::string::npos);
  EXPECT_NE(error_of("7x7:0.5:-1").find("seed"), std::string::npos);
  EXPECT_NE(error_of("7x7:0.52:1").find("corridor_m must be a positive whole number of cells"), std::string::npos);
  EXPECT_NE(error_of("7x7:0.5:1:2").find("loop_fraction"), std::string::npos);
  EXPECT_NE(error_of("7x7:0.5").find("maze spec '7x7:0.5'"), std::string::npos);
  EXPECT_EQ(error_of("7x7:0.5:1"), "no error");
}

TEST(LocalizationWorlds, NewSeedsMakeNewMazes) {
  const ex::LocalizationWorld a = ex::generated_maze("5x5:0.5:1");
  const ex::LocalizationWorld b = ex::generated_maze("5x5:0.5:2");
  ASSERT_EQ(a.grid.cells().size(), b.grid.cells().size());
  EXPECT_NE(a.grid.cells(), b.grid.cells());
  EXPECT_EQ(ex::generated_maze("5x5:0.5:1").grid.cells(), a.grid.cells());
}

TEST(LocalizationWorlds, TheSymmetricRoomIsItselfMirroredAndTurnedByPi) {
  const OccupancyGrid g = ex::symmetric_room().grid;
  int walls = 0;
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) {
      const CellOdds v = g.log_odds({x, y});
      walls += v > 0;
      EXPECT_EQ(v, g.log_odds({g.width() - 1 - x, y}));
      EXPECT_EQ(v, g.log_odds({x, g.height() - 1 - y}));
    }
  }
  EXPECT_GT(walls, 500);  // the walls, four boxes and two bars
  // Centred on the origin, so the half turn is about the origin.
  EXPECT_NEAR(g.origin().x + 0.5 * g.width() * g.meters_per_cell(), 0.0, 1e-9);
  EXPECT_NEAR(g.origin().y + 0.5 * g.height() * g.meters_per_cell(), 0.0, 1e-9);
}

TEST(GlobalLocalizationSim, SeededRandomStartsInTheBoxRoomConverge) {
  const OccupancyGrid map = read_map_file((source_dir() / "data/worlds/room_boxes_5mx4m_5cm.map").string());
  expect_trials_localize(map, "room_boxes", {11, 12, 13, 14});
}

TEST(GlobalLocalizationSim, SeededRandomStartsInTheObstacleArenaConverge) {
  BOTLAB_REQUIRE_SHARED_DATA();
  // Seed 23 starts where a place 2.6 m away explains the first scans within 0.06-0.1 of the
  // truth's log-likelihood per endpoint: inside the score margin, told apart by the summed
  // evidence over the recent scans.
  expect_trials_localize(read_map_file(real_map("obstacle_slam_10mx10m_5cm")), "obstacle_slam", {21, 22, 23});
}

// Issue 17: a room symmetric under a half turn is reported ambiguous (2 places: the truth and its
// twin), never confident; mazes generated with seeds the method was not tuned on are never
// confidently wrong.
TEST(GlobalLocalizationSim, TheSymmetricRoomIsAmbiguousNeverConfident) {
  const ex::LocalizationWorld room = ex::symmetric_room();
  ex::GlobalLocalizationExperimentOptions o = ex::default_global_localization_experiment();
  o.duration_s = 10.0;
  for (uint64_t seed : {31, 32, 33}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const ex::GlobalLocalizationTrial t = ex::run_global_localization_trial(room.grid, room.name, 0, seed, o);
    EXPECT_FALSE(t.confident_scan.has_value());
    EXPECT_EQ(t.false_confident_scans, 0);
    ASSERT_TRUE(t.ambiguous_scan.has_value());
    EXPECT_EQ(t.max_places, 2);
    EXPECT_TRUE(t.ambiguous_at_end);
    EXPECT_EQ(t.collisions, 0u);
  }
}

TEST(GlobalLocalizationSim, FreshMazesAreNeverConfidentlyWrong) {
  ex::GlobalLocalizationExperimentOptions o = ex::default_global_localization_experiment();
  o.duration_s = 10.0;
  int right = 0, trials = 0;
  for (const char* spec : {"7x7:0.5:909", "8x6:0.45:808:0.3"}) {
    const ex::LocalizationWorld maze = ex::generated_maze(spec);
    for (uint64_t seed : {41, 42, 43}) {
      SCOPED_TRACE(std::string(spec) + " seed " + std::to_string(seed));
      const ex::GlobalLocalizationTrial t = ex::run_global_localization_trial(maze.grid, maze.name, 0, seed, o);
      ++trials;
      EXPECT_EQ(t.false_confident_scans, 0);
      if (t.confident_scan) {
        EXPECT_TRUE(t.stayed_correct);
        right += t.stayed_correct;
      }
    }
  }
  EXPECT_GE(right, trials - 1);  // confident (and right) within 10 s in all but at most one
}

// Active disambiguation (--disambiguate): in a maze with look-alike places the robot drives to
// a viewpoint where they differ and then decides, never confidently wrong; in the symmetric room
// no viewpoint can tell the twins apart, so it drives none and stays ambiguous.
TEST(GlobalLocalizationSim, LookAlikesAreToldApartByDrivingWhereTheyDiffer) {
  const ex::LocalizationWorld maze = ex::generated_maze("8x6:0.45:202");
  ex::GlobalLocalizationExperimentOptions o = ex::default_global_localization_experiment();
  o.duration_s = 20.0;
  o.disambiguate = true;
  int legs = 0;
  for (int trial : {1, 9}) {  // ambiguous from scan 5-6 at seed 1 (botlab-sim-experiment --seed 1)
    SCOPED_TRACE("trial " + std::to_string(trial));
    const ex::GlobalLocalizationTrial t =
        ex::run_global_localization_trial(maze.grid, maze.name, trial, 1000003ULL + trial, o);
    ASSERT_TRUE(t.ambiguous_scan.has_value());
    legs += t.disambiguation_legs;
    EXPECT_EQ(t.false_confident_scans, 0);
    ASSERT_TRUE(t.confident_scan.has_value());
    EXPECT_TRUE(t.right_by_end);
    EXPECT_EQ(t.collisions, 0u);
    if (t.disambiguation_legs > 0) {
      EXPECT_GT(t.disambiguation_m, 0.3);
    }
  }
  EXPECT_GE(legs, 1);

  const ex::LocalizationWorld room = ex::symmetric_room();
  o.duration_s = 8.0;
  const ex::GlobalLocalizationTrial t = ex::run_global_localization_trial(room.grid, room.name, 0, 31, o);
  EXPECT_EQ(t.disambiguation_legs, 0);
  EXPECT_GT(t.no_viewpoint, 0);
  EXPECT_FALSE(t.confident_scan.has_value());
  EXPECT_TRUE(t.ambiguous_at_end);
}

TEST(GlobalLocalizationSim, ATrialIsAFunctionOfItsSeed) {
  const OccupancyGrid map = read_map_file((source_dir() / "data/worlds/room_boxes_5mx4m_5cm.map").string());
  ex::GlobalLocalizationExperimentOptions o = ex::default_global_localization_experiment();
  o.duration_s = 2.0;
  const auto a = ex::run_global_localization_trial(map, "room", 0, 5, o, {}, true);
  const auto b = ex::run_global_localization_trial(map, "room", 0, 5, o, {}, true);
  const auto c = ex::run_global_localization_trial(map, "room", 0, 6, o, {}, true);
  ASSERT_EQ(a.records.size(), b.records.size());
  ASSERT_FALSE(a.records.empty());
  for (std::size_t i = 0; i < a.records.size(); ++i) {
    EXPECT_EQ(a.records[i].estimate.x, b.records[i].estimate.x);
    EXPECT_EQ(a.records[i].estimate.theta, b.records[i].estimate.theta);
  }
  EXPECT_NE(a.start.x, c.start.x);
}

std::vector<std::string> global_args(int seed, bool look_alikes = true) {
  std::vector<std::string> args{
      "--log",  real_log(kSquare),   "--localization-only", real_map(kStaffMap), "--global-localization",
      "--seed", std::to_string(seed)};
  if (!look_alikes) args.insert(args.end(), {"--look-alikes", "false"});
  return args;
}

// On sweep_drive_square the robot stands near the middle of the hexagon for its first 9 s; the
// arena is nearly symmetric under a half turn (the map rotated by pi about its centre is on
// average 3 cm from itself), and over the whole log the half-turned pose explains the scans as
// well as the truth (its log-likelihood per endpoint within 0.06 of the truth's, either side;
// botlab/slam/README.md). With the look-alike search the filter says so: "ambiguous: 2 places",
// the truth and its half turn, and is never confident on the wrong one.
TEST(GlobalLocalizationRealLog, TheHalfTurnedHexagonIsAmbiguousNeverWronglyConfident) {
  BOTLAB_REQUIRE_SHARED_DATA();
  for (int seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const nlohmann::json r = run_slam(global_args(seed));
    const nlohmann::json& c = r.at("localization_confidence");
    if (!c.at("confident_at_scan").is_null()) {
      const nlohmann::json& after = c.at("accuracy_after_confident").at("retimed");
      EXPECT_LT(after.at("first_heading_rad").get<double>(), 0.2);
      EXPECT_LT(after.at("first_distance_m").get<double>(), 0.12);
    } else {
      EXPECT_TRUE(c.at("ambiguous_at_end").get<bool>());
    }
    ASSERT_FALSE(c.at("ambiguity").empty());
    const nlohmann::json& first = c.at("ambiguity").at(0);
    EXPECT_LE(first.at("scan").get<int>(), 20);
    ASSERT_EQ(first.at("places").get<int>(), 2);
    const double turn =
        angle_diff(first.at("poses").at(0).at(2).get<double>(), first.at("poses").at(1).at(2).get<double>());
    EXPECT_GT(std::abs(turn), kPi - 0.2);  // the two places: a pose and its half turn
    EXPECT_FALSE(c.at("hypotheses").empty());
  }
}

// Without the look-alike search (the particles alone, before issue 17) the filter becomes
// confident, on the right pose or the half-turned one, and most seeds are right.
TEST(GlobalLocalizationRealLog, TheParticlesAloneFindTheSquareLogOrItsHalfTurn) {
  BOTLAB_REQUIRE_SHARED_DATA();
  int right = 0;
  for (int seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const nlohmann::json r = run_slam(global_args(seed, false));
    const nlohmann::json& c = r.at("localization_confidence");
    ASSERT_FALSE(c.at("confident_at_scan").is_null());
    EXPECT_LE(c.at("confident_at_scan").get<int>(), 40);  // 8 s at the Sweep's 5 Hz
    EXPECT_EQ(c.at("particles").at("first").get<int>(), 100000);
    EXPECT_EQ(c.at("particles").at("final").get<int>(), 500);
    const nlohmann::json& after = c.at("accuracy_after_confident").at("retimed");
    const double heading = after.at("first_heading_rad").get<double>();
    if (heading < 0.2) {
      ++right;
      // As logged: the staff map's frame is ~6 cm from the truth's, the marker 4 cm from the
      // rotation centre; localization from the known start scores 0.057 m here (README).
      EXPECT_LT(after.at("first_distance_m").get<double>(), 0.12);
      EXPECT_LT(after.at("rms_distance_m").get<double>(), 0.09);
      EXPECT_LT(after.at("max_distance_m").get<double>(), 0.2);
    } else {
      EXPECT_GT(heading, kPi - 0.2);  // the half-turned arena, nothing else
    }
  }
  EXPECT_GE(right, 4);
}

TEST(GlobalLocalizationRealLog, TheProgramPrintsTheHypothesesAndTheAmbiguity) {
  BOTLAB_REQUIRE_SHARED_DATA();
  testing::internal::CaptureStdout();
  const nlohmann::json r = run_slam(global_args(1));
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("slam: hypotheses at scan 1 (0.00 s): "), std::string::npos) << out;
  const int scan = r.at("localization_confidence").at("ambiguity").at(0).at("scan").get<int>();
  EXPECT_NE(out.find("slam: localization ambiguous at scan " + std::to_string(scan) + " "), std::string::npos) << out;
  EXPECT_NE(out.find(": 2 places: ("), std::string::npos) << out;
  const nlohmann::json& modes = r.at("localization_confidence").at("hypotheses").at(0).at("modes");
  ASSERT_FALSE(modes.empty());
  double weights = 0.0;
  for (const nlohmann::json& m : modes) weights += m.at("weight").get<double>();
  EXPECT_LE(weights, 1.0 + 1e-9);
  EXPECT_GE(modes.at(0).at("fit_fraction").get<double>(), 0.0);
}

// The slam program publishes the hypotheses for botgui (SLAM_HYPOTHESES) while it is unsure: on
// the real log, which stays ambiguous, one message per filter update with the modes, heaviest
// first, never an empty one.
TEST(GlobalLocalizationRealLog, TheHypothesesArePublishedWhileUnsure) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const std::string out = (scratch_dir("gloc_hypotheses") / "slam.log").string();
  std::vector<std::string> args = global_args(1);
  args.insert(args.end(), {"--out", out});
  run_slam(args);
  std::size_t messages = 0, poses = 0;
  for (const LogEvent& e : read_log_file(out)) {
    if (e.channel == "SLAM_POSE") ++poses;
    if (e.channel != "SLAM_HYPOTHESES") continue;
    ++messages;
    const auto msg = decode_message<lcmtypes::particles_t>(e.data);
    ASSERT_TRUE(msg.has_value());
    ASSERT_FALSE(msg->particles.empty());
    EXPECT_EQ(msg->num_particles, static_cast<int32_t>(msg->particles.size()));
    double total = 0.0;
    for (std::size_t i = 0; i < msg->particles.size(); ++i) {
      total += msg->particles[i].weight;
      if (i > 0) {
        EXPECT_LE(msg->particles[i].weight, msg->particles[i - 1].weight + 1e-12);
      }
    }
    EXPECT_LE(total, 1.0 + 1e-6);
  }
  EXPECT_GT(messages, poses / 2);  // never confident on this log: every filter update has them
  EXPECT_LE(messages, poses);
}

TEST(GlobalLocalizationProgram, GlobalLocalizationNeedsAMapAndSaneOptions) {
  BOTLAB_REQUIRE_SHARED_DATA();
  EXPECT_THROW(parse_slam_args({"--log", real_log(kSquare), "--global-localization"}), std::invalid_argument);
  EXPECT_THROW(parse_slam_args({"--log", real_log(kSquare), "--localization-only", real_map(kStaffMap),
                                "--global-localization", "--global-particles", "0"}),
               CLI::ValidationError);
  EXPECT_THROW(parse_slam_args({"--log", real_log(kSquare), "--localization-only", real_map(kStaffMap),
                                "--global-localization", "--confidence-keep-fit", "0.99"}),
               std::invalid_argument);  // above --confidence-min-fit
  const SlamProgramOptions o = parse_slam_args(
      {"--log", real_log(kSquare), "--localization-only", real_map(kStaffMap), "--global-localization", "--no-kld"});
  EXPECT_TRUE(o.slam.initialize_over_free_space);
  EXPECT_TRUE(o.slam.filter.augmented.enabled);
  EXPECT_FALSE(o.slam.filter.kld.enabled);
}

TEST(GlobalLocalizationRealLog, TheProgramSaysWhenItIsConfident) {
  BOTLAB_REQUIRE_SHARED_DATA();
  testing::internal::CaptureStdout();
  const nlohmann::json r = run_slam(global_args(1, false));
  const std::string out = testing::internal::GetCapturedStdout();
  const int scan = r.at("localization_confidence").at("confident_at_scan").get<int>();
  EXPECT_NE(out.find("slam: localization confident at scan " + std::to_string(scan) + " "), std::string::npos) << out;
  EXPECT_EQ(r.at("localization_confidence").at("events").at(0).at("event"), "confident");
  // Same seed, same report.
  EXPECT_EQ(run_slam(global_args(1, false)).at("localization_confidence").at("events"),
            r.at("localization_confidence").at("events"));
}

TEST(GlobalLocalizationRealLog, LiveModeSaysSoToo) {
  BOTLAB_REQUIRE_SHARED_DATA();
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  SlamProgramOptions o =
      parse_slam_args({"--lcm-url", "memq://", "--localization-only", real_map(kStaffMap), "--global-localization",
                       "--no-particles", "--seed", "1", "--look-alikes", "false"});
  std::ostringstream status;
  LiveSlam live(lcm, o.node, o.slam, read_map_file(real_map(kStaffMap)), &status);
  struct LastPose {
    std::optional<Pose2> pose;
    void on(const lcm::ReceiveBuffer* b, const std::string&) {
      const auto* bytes = static_cast<const uint8_t*>(b->data);
      const auto msg = decode_message<lcmtypes::pose_xyt_t>(std::vector<uint8_t>(bytes, bytes + b->data_size));
      if (msg) pose = Pose2{msg->x, msg->y, msg->theta};
    }
  } last;
  lcm.subscribe("SLAM_POSE", &LastPose::on, &last);
  for (const LogEvent& e : read_log_file(real_log(kSquare))) {
    if (e.channel != "LIDAR" && e.channel != "ODOMETRY") continue;
    lcm.publish(e.channel, e.data.data(), static_cast<unsigned int>(e.data.size()));
    while (lcm.handleTimeout(0) > 0) {}
  }
  ASSERT_NE(live.confidence(), nullptr);
  const auto first = live.confidence()->first_confident();
  ASSERT_TRUE(first.has_value()) << status.str();
  EXPECT_LE(first->scan, 40u);
  EXPECT_NE(status.str().find("slam: localization confident at scan"), std::string::npos);
  // The robot ends where it began, facing -1.69 rad (the truth's end; the staff map's frame is
  // 0.03 rad from the truth's).
  ASSERT_TRUE(last.pose.has_value());
  EXPECT_LT(std::hypot(last.pose->x, last.pose->y), 0.2);
  EXPECT_LT(std::abs(angle_diff(last.pose->theta, -1.69)), 0.2);
}

}  // namespace
}  // namespace botlab::test
