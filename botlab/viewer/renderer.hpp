#pragma once
// Draws a Scene into an OpenCV image through a ViewTransform: the map's cells (with the obstacle
// distances and frontiers when shown), grid lines, lidar rays, traces, particles, the planned
// path, the user's goal, the robot poses, and a heads-up display (title and time, the robot's
// pose, the exploration state, notes, a legend, a scale bar, a time slider, the help overlay).
// No LCM; no window: the same frame goes to a window, a PNG or a video.
//
// Cells are drawn exactly: image pixel (i, j) shows the cell containing the world point at the
// pixel's centre (OccupancyGrid::world_to_cell's floor rule), in the colour of
// botlab::render_grid (gray 127 - log-odds), so a test can predict every map pixel.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "botlab/common/robot_model.hpp"
#include "botlab/viewer/layers.hpp"
#include "botlab/viewer/map_layers.hpp"
#include "botlab/viewer/scene.hpp"
#include "botlab/viewer/view_transform.hpp"

namespace botlab::viewer {

// Colours (OpenCV BGR), for the legend and for tests.
namespace colours {
inline const cv::Vec3b kBackground{58, 52, 46};   // outside the map
inline const cv::Vec3b kSlam{40, 40, 225};        // red
inline const cv::Vec3b kOdometry{215, 110, 20};   // blue
inline const cv::Vec3b kTruth{50, 175, 50};       // green
inline const cv::Vec3b kParticles{205, 50, 200};  // magenta
inline const cv::Vec3b kPath{235, 215, 0};        // cyan
inline const cv::Vec3b kGoal{255, 255, 255};      // white (the user's goal and its path)
inline const cv::Vec3b kFrontier{0, 135, 255};    // orange
inline const cv::Vec3b kTour{120, 220, 255};      // light orange: the frontier tour
inline const cv::Vec3b kLidar{0, 215, 245};       // yellow
inline const cv::Vec3b kGrid{95, 95, 95};
inline const cv::Vec3b kText{245, 245, 245};
inline const cv::Vec3b kNote{60, 200, 255};  // amber: something is missing or wrong
// Lavender: global localization's hypotheses.
inline const cv::Vec3b kHypothesis{255, 130, 170};
const cv::Vec3b& of(PoseSource source);
}  // namespace colours

// The map colour of a cell, as botlab::render_grid draws it: gray 127 - log-odds.
inline cv::Vec3b map_colour(int log_odds) {
  const auto g = static_cast<uint8_t>(127 - log_odds);
  return {g, g, g};
}

struct RenderOptions {
  LayerVisibility layers;
  double distance_scale_m =
      0.5;  // distance colours run from red at 0 to blue at this [m]; farther cells keep the map colour
  double distance_alpha = 0.6;                              // opacity of the distance colours over free cells
  double robot_radius_m = kMbotClassic.footprint_radius_m;  // size of the pose markers (the robot's footprint) [m]
  double particle_radius_px = 2.0;
  double lidar_alpha = 0.45;  // opacity of the rays (their endpoints are opaque)
  double font_scale = 0.45;   // OpenCV Hershey simplex; 0.45 is ~10 px high

  void check() const;  // throws std::invalid_argument naming the bad field
};

// What the program adds on top of the scene.
struct Annotations {
  std::string title;               // e.g. the log's name or the LCM URL
  std::string time_line;           // e.g. "t 12.3 / 24.8 s  x1  playing"
  std::vector<std::string> notes;  // missing channels, damaged log: drawn in amber, top right
  std::string status;              // the latest action's result (goal sent, ...), top right
  std::optional<Point2> cursor;    // world point under the mouse: its cell is described
  std::optional<Point2> goal;      // the user's last goal and the path planned to it
  std::vector<Pose2> goal_path;
  std::optional<double> slider;                                 // playback position in [0, 1]: draws the time slider
  std::string slider_start, slider_end;                         // labels at the slider's ends
  bool help = false;                                            // draw the help overlay
  std::vector<std::pair<std::string, std::string>> help_lines;  // key, what it does
};

// Where the time slider is, for the program's mouse handling.
struct SliderLayout {
  cv::Rect track;                   // the bar itself
  cv::Rect hit_area;                // a taller band around it that takes clicks
  double fraction_at(int x) const;  // clicked x -> position in [0, 1]
};
SliderLayout slider_layout(cv::Size image_size);

// The radius [m] of a hypothesis's ring of weight w in [0, 1]: robot_radius_m * (1 + 3 sqrt(w))
// (a heavier place, a larger ring; the weight is also written beside it).
double hypothesis_radius_m(double robot_radius_m, double weight);

class Renderer {
 public:
  explicit Renderer(RenderOptions options = {});

  RenderOptions& options() { return options_; }
  const RenderOptions& options() const { return options_; }

  // Draws a frame (BGR, 8 bits, the view's size). The returned image is reused by the next call.
  // `layers` must have been updated for this scene (MapLayers::update).
  const cv::Mat& render(const Scene& scene, const MapLayers& layers, const ViewTransform& view,
                        const Annotations& annotations = {});

 private:
  struct LegendItem;
  void build_cell_image(const Scene& scene, const MapLayers& layers);
  void draw_cells(const Scene& scene, const ViewTransform& view);
  void draw_grid_lines(const ViewTransform& view);
  void draw_lidar(const Scene& scene, const ViewTransform& view);
  void draw_polyline(const std::vector<Point2>& points, const ViewTransform& view, const cv::Scalar& colour,
                     int thickness, bool dashed = false);
  void draw_particles(const Scene& scene, const ViewTransform& view);
  void draw_hypotheses(const Scene& scene, const ViewTransform& view);
  void draw_path(const std::vector<Pose2>& path, const ViewTransform& view, const cv::Scalar& colour, bool dashed);
  void draw_pose(const Pose2& pose, const ViewTransform& view, PoseSource source);
  void draw_hud(const Scene& scene, const MapLayers& layers, const ViewTransform& view, const Annotations& a);
  cv::Rect draw_info_panel(const Scene& scene, const MapLayers& layers, const Annotations& a, int line_h);
  void draw_notes_panel(const Annotations& a, const cv::Rect& info_panel, int line_h);
  void draw_legend(const Scene& scene, const MapLayers& layers, const Annotations& a, int bottom, int line_h);
  void draw_scale_bar(const ViewTransform& view, int bottom);
  void draw_slider(const Annotations& a);
  void draw_help(const Annotations& a, int line_h);
  std::vector<LegendItem> legend_items(const Scene& scene, const MapLayers& layers, const Annotations& a) const;

  RenderOptions options_;
  cv::Mat frame_;
  // The map's cells, one pixel per cell, row y = cell row y (not flipped), with the distance and
  // frontier colours composited in; mask_ marks cells that have a colour.
  cv::Mat cells_;
  cv::Mat mask_;
  struct CellKey {
    uint64_t map_version = 0;
    bool map = false, distances = false, frontiers = false;
    double distance_scale_m = 0, distance_alpha = 0;
    bool valid = false;
    bool operator==(const CellKey& o) const;
  } cell_key_;
  std::vector<int> column_cell_;  // per image column: the cell x it shows, -1 off the map
  cv::Mat distance_lut_;          // 256 colours, red (near) to blue (far)
};

}  // namespace botlab::viewer
