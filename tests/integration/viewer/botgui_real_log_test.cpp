// botgui on a real BotLab log (sweep_drive_square, which carries the course staff's SLAM_MAP,
// SLAM_POSE and SLAM_PARTICLES): every map cell is drawn in its colour where the view puts it,
// the particle cloud and the poses are drawn at the last poses, and the clockwise lidar's hits
// land on the map's walls. Skipped without ../shared/data.
#include <gtest/gtest.h>

#include "botgui_test_support.hpp"
#include "botlab/logtools/log_map.hpp"

namespace botlab::viewer::test {
namespace {

std::string square_log() { return botlab::test::botlab_data("logs/sweep_drive_square_10mx10m_5cm.log").string(); }

// botgui's 800 x 800 PNG of the log's end with `args`, the scene it shows and the view it fits.
struct Rendered {
  cv::Mat image;
  Scene scene;
  ViewTransform view;
};
Rendered render_end(const std::string& name, const std::string& args) {
  const std::string png = (botlab::test::scratch_dir(name) / "frame.png").string();
  const auto r = botgui("--log " + square_log() + " --png " + png + " --size 800x800 " + args);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  SceneFeeder feeder;
  Scene scene = final_scene(square_log(), feeder);
  HeadlessOptions o;
  o.size = {800, 800};
  const ViewTransform view = headless_view(o, content_box(scene));
  return {read_png(png), std::move(scene), view};
}

TEST(BotguiRealLog, EveryMapCellIsDrawnWhereTheViewPutsIt) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const Rendered rendered = render_end("botgui_real_map", "--hide all --show map");
  const cv::Mat& image = rendered.image;
  const ViewTransform& view = rendered.view;
  ASSERT_FALSE(image.empty());
  // The last map on SLAM_MAP, read by botlab-log's own extraction.
  const LoggedMap logged = extract_map(square_log(), "SLAM_MAP", std::nullopt);
  const OccupancyGrid& map = logged.grid;
  ASSERT_GT(view.pixels_per_meter() * map.meters_per_cell(), 2.0);  // cells at least 2 px wide
  int checked = 0, known = 0;
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width(); ++x) {
      const cv::Point p = view.pixel_index(map.cell_center({x, y}));
      if (p.x < 0 || p.y < 0 || p.x >= image.cols || p.y >= image.rows) continue;
      const int odds = map.log_odds({x, y});
      ASSERT_EQ(image.at<cv::Vec3b>(p.y, p.x), map_colour(odds)) << "cell " << x << ", " << y;
      ++checked;
      known += odds != 0;
    }
  }
  EXPECT_GT(known, 5000) << checked;  // the arena (~4 m across) is known
}

TEST(BotguiRealLog, ParticlesAndPosesAreDrawnAtTheLastPoses) {
  BOTLAB_REQUIRE_SHARED_DATA();
  const Rendered rendered = render_end("botgui_real_layers", "--hide hud,lidar");
  const cv::Mat& image = rendered.image;
  const Scene& scene = rendered.scene;
  const ViewTransform& view = rendered.view;
  ASSERT_FALSE(image.empty());
  ASSERT_TRUE(scene.particles && !scene.particles->empty());
  // Pixels of a colour within `radius` px of a point.
  auto count = [&](Point2 at, int radius, const cv::Vec3b& colour, int tolerance) {
    const cv::Point c = view.pixel_index(at);
    int n = 0;
    for (int dy = -radius; dy <= radius; ++dy) {
      for (int dx = -radius; dx <= radius; ++dx) {
        const cv::Point p = c + cv::Point(dx, dy);
        if (p.x >= 0 && p.y >= 0 && p.x < image.cols && p.y < image.rows &&
            colour_distance(image.at<cv::Vec3b>(p.y, p.x), colour) <= tolerance) {
          ++n;
        }
      }
    }
    return n;
  };
  // The cloud around the particles' mean, the rings around the last SLAM and true poses.
  Point2 mean{0, 0};
  for (const Particle& p : *scene.particles) {
    mean.x += p.pose.x / static_cast<double>(scene.particles->size());
    mean.y += p.pose.y / static_cast<double>(scene.particles->size());
  }
  EXPECT_GE(count(mean, 8, colours::kParticles, 10), 10);
  const Pose2 slam = scene.pose(PoseSource::kSlam).latest->pose;
  const Pose2 truth = scene.pose(PoseSource::kTruth).latest->pose;
  EXPECT_GE(count({slam.x, slam.y}, 20, colours::kSlam, 30), 20);
  EXPECT_GE(count({truth.x, truth.y}, 20, colours::kTruth, 30), 10);
  // Far from the robot there is none of these colours.
  EXPECT_EQ(count({slam.x + 1.5, slam.y + 1.5}, 8, colours::kParticles, 10), 0);
}

TEST(BotguiRealLog, ClockwiseLidarHitsLandOnWalls) {
  BOTLAB_REQUIRE_SHARED_DATA();
  // Every scan, placed ray by ray by the SLAM poses (looked at just before the next scan
  // arrives, when SLAM has published the pose for it): its hits should fall on or next to
  // occupied cells of the SLAM map. Read as counter-clockwise, each scan is mirrored about the
  // robot's heading and most hits miss the walls.
  auto on_walls = [](slam::AngleConvention convention) {
    FeederOptions o;
    o.lidar_convention = convention;
    SceneFeeder feeder(o);
    int hits = 0, on_wall = 0;
    for (const LogEvent& e : read_log_file(square_log())) {
      if (e.channel == "LIDAR") {
        const Scene& scene = feeder.scene();
        for (const slam::ScanRay& ray : scene.scan&& scene.map ? scene.scan->rays : std::vector<slam::ScanRay>{}) {
          if (!ray.hit) continue;
          ++hits;
          const CellIndex c = scene.map->world_to_cell(ray.end);
          bool wall = false;
          for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) wall |= scene.map->log_odds({c.x + dx, c.y + dy}) > 0;
          }
          on_wall += wall;
        }
      }
      feeder.handle(e.channel, e.data, e.timestamp_us);
    }
    EXPECT_GT(hits, 10000);
    return static_cast<double>(on_wall) / std::max(1, hits);
  };
  const double clockwise = on_walls(slam::AngleConvention::kClockwise);
  const double mirrored = on_walls(slam::AngleConvention::kCounterClockwise);
  std::printf("lidar hits on or next to walls: clockwise %.3f, counter-clockwise %.3f\n", clockwise, mirrored);
  EXPECT_GT(clockwise, 0.8);
  EXPECT_LT(mirrored, clockwise - 0.2);
}

}  // namespace
}  // namespace botlab::viewer::test
