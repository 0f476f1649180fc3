// The renderer draws each layer where the view transform puts it: map cells exactly (every
// pixel), and particles, path, poses, lidar endpoints, frontiers, distances at computed pixels.
#include <gtest/gtest.h>

#include <cmath>

#include "botlab/viewer/map_layers.hpp"
#include "botlab/viewer/renderer.hpp"
#include "synthetic_log.hpp"

namespace botlab::viewer {
namespace {

using test::SyntheticLog;

int colour_distance(const cv::Vec3b& a, const cv::Vec3b& b) {
  int d = 0;
  for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(int(a[k]) - int(b[k])));
  return d;
}

cv::Vec3b at(const cv::Mat& image, cv::Point p) { return image.at<cv::Vec3b>(p.y, p.x); }

// The synthetic log's final state, as a scene built directly (no LCM).
Scene scene_at_end() {
  Scene s;
  s.map = SyntheticLog::full_map();
  s.map_version = 1;
  s.has_events = true;
  for (int k = 0; k <= 100; ++k) {
    const Pose2 p = SyntheticLog::truth_at(k * 0.01);
    s.pose(PoseSource::kTruth).add({k, p}, {});
    s.pose(PoseSource::kSlam).add({k, p}, {});
    s.pose(PoseSource::kOdometry).add({k, {p.x, -0.1, 0.0}}, {});
  }
  std::vector<Particle> particles;
  for (int i = 0; i < 50; ++i) particles.push_back({{SyntheticLog::kParticleX, SyntheticLog::kParticleY, 0.0}, 0.02});
  s.particles = particles;
  s.path = SyntheticLog::path();
  SceneScan scan;
  const Point2 o{0.5, 0.0};
  scan.rays.push_back({o, {0.5, -0.4}, true});
  s.scan = scan;
  return s;
}

class RendererTest : public ::testing::Test {
 protected:
  RendererTest() : view(ViewTransform::fit(box(), {900, 700})) {}
  static WorldBox box() {
    WorldBox b;
    b.add(Point2{-1.0, -1.0});
    b.add(Point2{2.0, 1.0});
    return b;
  }
  const cv::Mat& draw(const LayerVisibility& shown, const Annotations& a = {}) {
    renderer.options().layers = shown;
    layers.update(scene);
    return renderer.render(scene, layers, view, a);
  }
  static LayerVisibility only(const std::string& names) {
    LayerVisibility v;
    v.set_named("all", false);
    v.set_named(names, true);
    return v;
  }
  cv::Point px(Point2 p) const { return view.pixel_index(p); }

  Scene scene = scene_at_end();
  MapLayers layers;
  Renderer renderer;
  ViewTransform view;
};

TEST_F(RendererTest, EveryPixelShowsTheCellUnderItsCentreOrTheBackground) {
  const cv::Mat image = draw(only("map")).clone();
  ASSERT_EQ(image.size(), cv::Size(900, 700));
  ASSERT_EQ(image.type(), CV_8UC3);
  const OccupancyGrid& map = *scene.map;
  int inside = 0;
  for (int j = 0; j < image.rows; ++j) {
    for (int i = 0; i < image.cols; ++i) {
      const CellIndex c = map.world_to_cell(view.to_world({i + 0.5, j + 0.5}));
      const cv::Vec3b expected = map.contains(c) ? map_colour(map.log_odds(c)) : colours::kBackground;
      inside += map.contains(c);
      ASSERT_EQ(image.at<cv::Vec3b>(j, i), expected) << "pixel " << i << ", " << j;
    }
  }
  EXPECT_GT(inside, 100000);  // ~ 825 x 550 pixels of map
}

TEST_F(RendererTest, ParticlesPathPosesAndLidarAreWhereTheViewPutsThem) {
  const cv::Mat image = draw(LayerVisibility{} /* defaults */).clone();
  // A particle cloud (all at one point here).
  EXPECT_LE(colour_distance(at(image, px({SyntheticLog::kParticleX, SyntheticLog::kParticleY})), colours::kParticles),
            2);
  // The path's first segment, halfway.
  EXPECT_LE(colour_distance(at(image, px({0.4, 0.6})), colours::kPath), 40);
  // The SLAM pose ring (radius 0.1 m) to the left of the robot, and its heading line ahead.
  const Pose2 end = SyntheticLog::truth_at(1.0);
  EXPECT_LE(colour_distance(at(image, px({end.x - 0.1, 0.0})), colours::kSlam), 40);
  EXPECT_LE(colour_distance(at(image, px({end.x + 0.14, 0.0})), colours::kSlam), 40);
  // The lidar hit, an opaque dot.
  EXPECT_LE(colour_distance(at(image, px({0.5, -0.4})), colours::kLidar), 2);
  // A free cell away from everything keeps the map colour.
  EXPECT_EQ(at(image, px({-0.3, -0.3})), map_colour(-100));
}

TEST_F(RendererTest, TheTourIsDrawnWithTheExplorationLayer) {
  scene.tour = std::vector<Point2>{{-0.3, -0.3}, {-0.3, 0.3}};
  const Point2 stop{-0.3, -0.3};
  const cv::Mat shown = draw(only("map,exploration")).clone();
  EXPECT_LE(colour_distance(at(shown, px(stop)), colours::kTour), 40);
  const cv::Mat hidden = draw(only("map")).clone();
  EXPECT_EQ(at(hidden, px(stop)), map_colour(-100));
}

TEST_F(RendererTest, HypothesesAreRingsSizedByWeightWithTheirShare) {
  // Two places the filter is unsure between: a heavy one and a light one, facing +x.
  const Pose2 heavy{-0.5, 0.5, 0.0}, light{1.5, -0.6, 0.0};
  scene.hypotheses = std::vector<Particle>{{heavy, 0.8}, {light, 0.2}};
  const double r_heavy = hypothesis_radius_m(renderer.options().robot_radius_m, 0.8);
  const double r_light = hypothesis_radius_m(renderer.options().robot_radius_m, 0.2);
  ASSERT_GT(r_heavy, r_light + 0.05);
  const cv::Mat hidden = draw(only("map")).clone();
  const cv::Mat image = draw(only("map,hypotheses")).clone();
  // Each ring at its radius to the left of its place (the heading line points right).
  EXPECT_LE(colour_distance(at(image, px({heavy.x - r_heavy, heavy.y})), colours::kHypothesis), 60);
  EXPECT_LE(colour_distance(at(image, px({light.x - r_light, light.y})), colours::kHypothesis), 60);
  // The light ring is smaller: where the heavy one's radius would put it, the map shows.
  EXPECT_EQ(at(image, px({light.x - r_heavy, light.y})), at(hidden, px({light.x - r_heavy, light.y})));
  // The heading line, halfway along it.
  EXPECT_LE(colour_distance(at(image, px({heavy.x + 0.5 * r_heavy, heavy.y})), colours::kHypothesis), 60);
  // The weight in percent is written to the right of each ring: some text-coloured pixels there.
  auto label_pixels = [&](const Pose2& p, double r) {
    const cv::Point a = px({p.x + r, p.y});
    int n = 0;
    for (int y = a.y - 14; y <= a.y; ++y) {
      for (int x = a.x + 2; x < a.x + 40; ++x) n += colour_distance(at(image, {x, y}), colours::kHypothesis) <= 60;
    }
    return n;
  };
  EXPECT_GT(label_pixels(heavy, r_heavy), 10);
  EXPECT_GT(label_pixels(light, r_light), 10);
  // Hidden with its layer, and an empty list (the filter is confident) draws nothing.
  EXPECT_GT(colour_distance(at(hidden, px({heavy.x - r_heavy, heavy.y})), colours::kHypothesis), 60);
  scene.hypotheses = std::vector<Particle>{};
  const cv::Mat none = draw(only("map,hypotheses")).clone();
  EXPECT_EQ(cv::norm(none, hidden, cv::NORM_INF), 0.0);
}

TEST_F(RendererTest, HiddenLayersAreNotDrawn) {
  LayerVisibility v;
  v.set_named("particles,path,slam,lidar", false);
  const cv::Mat image = draw(v).clone();
  EXPECT_EQ(at(image, px({SyntheticLog::kParticleX, SyntheticLog::kParticleY})), map_colour(-100));
  EXPECT_EQ(at(image, px({0.4, 0.6})), map_colour(-100));
  EXPECT_EQ(at(image, px({0.5, -0.4})), map_colour(-100));
}

TEST_F(RendererTest, TracesRunAlongThePoses) {
  const cv::Mat image = draw(only("map,traces,odometry")).clone();
  const cv::Vec3b expected(cv::saturate_cast<uint8_t>(colours::kOdometry[0] * 0.8),
                           cv::saturate_cast<uint8_t>(colours::kOdometry[1] * 0.8),
                           cv::saturate_cast<uint8_t>(colours::kOdometry[2] * 0.8));
  // The odometry trace is a horizontal antialiased 1 px line at y = -0.1: the pixel row nearest
  // it carries much of its colour (the untraced map is 211 away from it).
  const cv::Point p = px({0.0, -0.1});
  int d = 255;
  for (int dy = -1; dy <= 1; ++dy) d = std::min(d, colour_distance(at(image, p + cv::Point(0, dy)), expected));
  EXPECT_LE(d, 110);
  EXPECT_EQ(colour_distance(map_colour(-100), expected), 211);
  const cv::Mat untraced = draw(only("map")).clone();
  EXPECT_EQ(at(untraced, p), map_colour(-100));
}

TEST_F(RendererTest, FrontierCellsAreOrangeAndDistancesTintFreeCellsNearObstacles) {
  const cv::Mat image = draw(only("map,frontiers,distances")).clone();
  ASSERT_FALSE(layers.frontiers().empty());
  const OccupancyGrid& map = *scene.map;
  for (const auto& f : layers.frontiers()) {
    for (const CellIndex& c : f.cells) EXPECT_EQ(at(image, px(map.cell_center(c))), colours::kFrontier);
  }
  // The free cell beside the box obstacle (cells x 6..9, y 4..7) is 1 cell = 0.05 m from it:
  // tinted. A free cell more than the distance scale (0.5 m) from everything is not.
  EXPECT_NE(at(image, px(map.cell_center({10, 5}))), map_colour(-100));
  EXPECT_EQ(at(image, px(map.cell_center({25, 20}))), map_colour(-100));  // 0.75 m from the nearest wall or box
  const cv::Mat plain = draw(only("map")).clone();
  EXPECT_EQ(at(plain, px(map.cell_center({10, 5}))), map_colour(-100));
}

TEST_F(RendererTest, HudDrawsPanelsAndLeavesTheCentreAlone) {
  Annotations a;
  a.title = "synthetic.log";
  a.time_line = "t 1.00 s of 1.00 s";
  a.notes = {"no SLAM_MAP in the log: map hidden"};
  a.status = "goal sent";
  a.cursor = Point2{0.3, 0.2};
  a.goal = Point2{1.0, 0.5};
  a.goal_path = {{0.5, 0.0, 0.0}, {1.0, 0.5, 0.8}};
  a.slider = 0.5;
  a.slider_start = "0 s";
  a.slider_end = "1.0 s";
  a.help = true;
  a.help_lines = {{"h", "help"}, {"q", "quit"}};
  LayerVisibility v = only("map,hud");
  const cv::Mat with = draw(v, a).clone();
  v.set(Layer::kHud, false);
  const cv::Mat without = draw(v, a).clone();
  // The slider strip darkens the bottom rows; the help overlay the centre.
  EXPECT_LT(cv::mean(with.row(with.rows - 5))[1], cv::mean(without.row(without.rows - 5))[1]);
  // A map pixel outside every panel is unchanged.
  const cv::Point free_spot = px({-0.3, -0.3});
  EXPECT_EQ(at(with, free_spot), at(without, free_spot));
  // The goal and its dashed path are drawn even with the HUD off (they are on the map).
  EXPECT_LE(colour_distance(at(without, px({1.0, 0.5}) + cv::Point(0, 0)), colours::kGoal), 60);
}

TEST_F(RendererTest, RejectsBadOptions) {
  RenderOptions o;
  o.distance_scale_m = 0.0;
  EXPECT_THROW(Renderer{o}, std::invalid_argument);
  o = {};
  o.lidar_alpha = 1.5;
  EXPECT_THROW(Renderer{o}, std::invalid_argument);
}

TEST_F(RendererTest, EmptySceneDrawsBackgroundAndHud) {
  scene = Scene{};
  const cv::Mat image = draw(LayerVisibility{}).clone();
  EXPECT_EQ(at(image, {450, 350}), colours::kBackground);
}

}  // namespace
}  // namespace botlab::viewer
