#include "botlab/viewer/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace botlab::viewer {

namespace colours {
const cv::Vec3b& of(PoseSource source) {
  switch (source) {
    case PoseSource::kSlam: return kSlam;
    case PoseSource::kOdometry: return kOdometry;
    case PoseSource::kTruth: return kTruth;
  }
  return kText;
}
}  // namespace colours

namespace {

constexpr int kShift = 4;  // sub-pixel bits for OpenCV drawing
constexpr double kFixed = 1 << kShift;
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

cv::Scalar scalar(const cv::Vec3b& c) { return {double(c[0]), double(c[1]), double(c[2])}; }
cv::Scalar scaled(const cv::Vec3b& c, double f) { return {c[0] * f, c[1] * f, c[2] * f}; }

cv::Point fixed(cv::Point2d p) {
  return {static_cast<int>(std::lround(p.x * kFixed)), static_cast<int>(std::lround(p.y * kFixed))};
}

// Liang-Barsky: clips segment a-b to the rectangle [x0, x1] x [y0, y1]; false when nothing is left.
bool clip_segment(cv::Point2d& a, cv::Point2d& b, double x0, double y0, double x1, double y1) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  double t0 = 0.0, t1 = 1.0;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {a.x - x0, x1 - a.x, a.y - y0, y1 - a.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
    if (t0 > t1) return false;
  }
  const cv::Point2d start = a;
  a = {start.x + t0 * dx, start.y + t0 * dy};
  b = {start.x + t1 * dx, start.y + t1 * dy};
  return true;
}

bool finite(cv::Point2d p) { return std::isfinite(p.x) && std::isfinite(p.y); }

// A segment in view pixels, clipped to the image grown by a margin; false when invisible.
bool visible_segment(cv::Point2d& a, cv::Point2d& b, cv::Size size) {
  if (!finite(a) || !finite(b)) return false;
  constexpr double kMargin = 8.0;
  return clip_segment(a, b, -kMargin, -kMargin, size.width + kMargin, size.height + kMargin);
}

bool inside(cv::Point2d p, cv::Size size, double margin) {
  return p.x >= -margin && p.y >= -margin && p.x <= size.width + margin && p.y <= size.height + margin;
}

void darken(cv::Mat& image, cv::Rect rect, double keep = 0.35) {
  rect &= cv::Rect(0, 0, image.cols, image.rows);
  if (rect.area() <= 0) return;
  cv::Mat roi = image(rect);
  roi.convertTo(roi, -1, keep);
}

int text_width(const std::string& text, double scale) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, scale, 1, &baseline).width;
}

void text(cv::Mat& image, const std::string& s, cv::Point origin, const cv::Vec3b& colour, double scale) {
  cv::putText(image, s, origin, kFont, scale, scalar(colour), 1, cv::LINE_AA);
}

__attribute__((format(printf, 1, 2))) std::string format(const char* fmt, ...) {
  char buf[128];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof(buf), fmt, args);
  va_end(args);
  return buf;
}

// A round length [m] near `target_px` pixels long at this scale, for the scale bar and grid.
double nice_length(double pixels_per_meter, double target_px) {
  static const double kSteps[] = {0.01, 0.02, 0.05, 0.1, 0.2, 0.25, 0.5, 1, 2, 5, 10, 20, 50, 100, 200, 500, 1000};
  double best = kSteps[0];
  for (double step : kSteps) {
    if (step * pixels_per_meter <= target_px) best = step;
  }
  return best;
}

std::string length_label(double m) {
  if (m < 1.0) return format("%.0f cm", m * 100.0);
  return format("%.0f m", m);
}

std::string count(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

}  // namespace

void RenderOptions::check() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) throw std::invalid_argument(std::string(name) + " must be a positive number");
  };
  auto fraction = [](double v, const char* name) {
    if (!(v >= 0.0 && v <= 1.0)) throw std::invalid_argument(std::string(name) + " must be in [0, 1]");
  };
  positive(distance_scale_m, "distance_scale_m");
  positive(robot_radius_m, "robot_radius_m");
  positive(particle_radius_px, "particle_radius_px");
  positive(font_scale, "font_scale");
  fraction(distance_alpha, "distance_alpha");
  fraction(lidar_alpha, "lidar_alpha");
}

double SliderLayout::fraction_at(int x) const {
  if (track.width <= 0) return 0.0;
  return std::clamp((x - track.x) / static_cast<double>(track.width), 0.0, 1.0);
}

SliderLayout slider_layout(cv::Size image_size) {
  SliderLayout s;
  const int label_w = 80;
  s.track = cv::Rect(label_w, image_size.height - 22, std::max(1, image_size.width - 2 * label_w), 6);
  s.hit_area = cv::Rect(s.track.x - 6, s.track.y - 12, s.track.width + 12, s.track.height + 24);
  return s;
}

bool Renderer::CellKey::operator==(const CellKey& o) const {
  return valid == o.valid && map_version == o.map_version && map == o.map && distances == o.distances &&
         frontiers == o.frontiers && distance_scale_m == o.distance_scale_m && distance_alpha == o.distance_alpha;
}

Renderer::Renderer(RenderOptions options) : options_(std::move(options)) {
  options_.check();
  cv::Mat ramp(256, 1, CV_8UC1);
  for (int i = 0; i < 256; ++i) ramp.at<uint8_t>(i) = static_cast<uint8_t>(255 - i);  // near (0) -> red end
  cv::applyColorMap(ramp, distance_lut_, cv::COLORMAP_TURBO);
}

void Renderer::build_cell_image(const Scene& scene, const MapLayers& layers) {
  const LayerVisibility& shown = options_.layers;
  CellKey key;
  key.valid = true;
  key.map_version = scene.map_version;
  key.map = shown.shown(Layer::kMap);
  key.distances = shown.shown(Layer::kDistances) && layers.has_map();
  key.frontiers = shown.shown(Layer::kFrontiers) && layers.has_map();
  key.distance_scale_m = options_.distance_scale_m;
  key.distance_alpha = options_.distance_alpha;
  if (key == cell_key_) return;
  cell_key_ = key;

  const OccupancyGrid& map = *scene.map;
  cells_.create(map.height(), map.width(), CV_8UC3);
  mask_.create(map.height(), map.width(), CV_8UC1);
  cells_.setTo(cv::Scalar::all(0));
  mask_.setTo(cv::Scalar::all(key.map ? 1 : 0));
  const auto& odds = map.cells();
  const bool distances =
      key.distances && layers.distances().width() == map.width() && layers.distances().height() == map.height();
  const double a = options_.distance_alpha;
  for (int y = 0; y < map.height(); ++y) {
    auto* out = cells_.ptr<cv::Vec3b>(y);
    auto* m = mask_.ptr<uint8_t>(y);
    const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(map.width());
    for (int x = 0; x < map.width(); ++x) {
      const int v = odds[row + static_cast<std::size_t>(x)];
      if (key.map) out[x] = map_colour(v);
      if (!distances || v >= 0) continue;
      const float d = layers.distances().distances_m()[row + static_cast<std::size_t>(x)];
      if (!(d < options_.distance_scale_m)) continue;
      const int index = std::clamp(static_cast<int>(std::lround(255.0 * d / options_.distance_scale_m)), 0, 255);
      const cv::Vec3b c = distance_lut_.at<cv::Vec3b>(index);
      if (key.map) {
        for (int k = 0; k < 3; ++k) out[x][k] = static_cast<uint8_t>(std::lround(a * c[k] + (1.0 - a) * out[x][k]));
      } else {
        out[x] = c;
        m[x] = 1;
      }
    }
  }
  if (key.frontiers) {
    for (const explore::Frontier& f : layers.frontiers()) {
      for (const CellIndex& c : f.cells) {
        if (!map.contains(c)) continue;
        cells_.at<cv::Vec3b>(c.y, c.x) = colours::kFrontier;
        mask_.at<uint8_t>(c.y, c.x) = 1;
      }
    }
  }
}

void Renderer::draw_cells(const Scene& scene, const ViewTransform& view) {
  const OccupancyGrid& map = *scene.map;
  const int w = frame_.cols, h = frame_.rows;
  const double mpc = map.meters_per_cell();
  column_cell_.assign(static_cast<std::size_t>(w), -1);
  for (int i = 0; i < w; ++i) {
    const double cx = (view.to_world({i + 0.5, 0.0}).x - map.origin().x) / mpc;
    if (cx >= 0.0 && cx < map.width()) column_cell_[static_cast<std::size_t>(i)] = static_cast<int>(std::floor(cx));
  }
  for (int j = 0; j < h; ++j) {
    const double cy = (view.to_world({0.0, j + 0.5}).y - map.origin().y) / mpc;
    if (!(cy >= 0.0 && cy < map.height())) continue;
    const int y = static_cast<int>(std::floor(cy));
    const auto* cells = cells_.ptr<cv::Vec3b>(y);
    const auto* m = mask_.ptr<uint8_t>(y);
    auto* out = frame_.ptr<cv::Vec3b>(j);
    for (int i = 0; i < w; ++i) {
      const int x = column_cell_[static_cast<std::size_t>(i)];
      if (x >= 0 && m[x]) out[i] = cells[x];
    }
  }
}

void Renderer::draw_grid_lines(const ViewTransform& view) {
  // The smallest round spacing at least 40 px apart.
  static const double kSteps[] = {0.1, 0.5, 1, 2, 5, 10, 20, 50, 100, 500, 1000};
  double step = 1000.0;
  for (double s : kSteps) {
    if (s * view.pixels_per_meter() >= 40.0) {
      step = s;
      break;
    }
  }
  const WorldBox box = view.visible_box();
  const cv::Scalar c = scalar(colours::kGrid);
  for (double x = std::ceil(box.min_x / step) * step; x <= box.max_x; x += step) {
    const int u = static_cast<int>(std::floor(view.to_pixel({x, 0.0}).x));
    cv::line(frame_, {u, 0}, {u, frame_.rows - 1}, c, 1);
  }
  for (double y = std::ceil(box.min_y / step) * step; y <= box.max_y; y += step) {
    const int v = static_cast<int>(std::floor(view.to_pixel({0.0, y}).y));
    cv::line(frame_, {0, v}, {frame_.cols - 1, v}, c, 1);
  }
}

void Renderer::draw_lidar(const Scene& scene, const ViewTransform& view) {
  const std::vector<slam::ScanRay>& rays = scene.scan->rays;
  if (rays.empty()) return;
  const cv::Size size = frame_.size();
  std::vector<std::pair<cv::Point2d, cv::Point2d>> segments;
  segments.reserve(rays.size());
  double x0 = size.width, y0 = size.height, x1 = 0, y1 = 0;
  for (const slam::ScanRay& r : rays) {
    cv::Point2d a = view.to_pixel(r.origin), b = view.to_pixel(r.end);
    if (!visible_segment(a, b, size)) continue;
    segments.emplace_back(a, b);
    x0 = std::min({x0, a.x, b.x});
    y0 = std::min({y0, a.y, b.y});
    x1 = std::max({x1, a.x, b.x});
    y1 = std::max({y1, a.y, b.y});
  }
  if (segments.empty()) return;
  const cv::Rect roi = cv::Rect(cv::Point(static_cast<int>(std::floor(x0)) - 2, static_cast<int>(std::floor(y0)) - 2),
                                cv::Point(static_cast<int>(std::ceil(x1)) + 3, static_cast<int>(std::ceil(y1)) + 3)) &
                       cv::Rect(0, 0, size.width, size.height);
  if (roi.area() <= 0) return;
  cv::Mat under = frame_(roi);
  cv::Mat over = under.clone();
  const cv::Point2d shift(roi.x, roi.y);
  for (const auto& [a, b] : segments)
    cv::line(over, fixed(a - shift), fixed(b - shift), scalar(colours::kLidar), 1, cv::LINE_AA, kShift);
  cv::addWeighted(over, options_.lidar_alpha, under, 1.0 - options_.lidar_alpha, 0.0, under);
  for (const slam::ScanRay& r : rays) {
    if (!r.hit) continue;
    const cv::Point2d p = view.to_pixel(r.end);
    if (inside(p, size, 4))
      cv::circle(frame_, fixed(p), static_cast<int>(1.5 * kFixed), scalar(colours::kLidar), cv::FILLED, cv::LINE_AA,
                 kShift);
  }
}

void Renderer::draw_polyline(const std::vector<Point2>& points, const ViewTransform& view, const cv::Scalar& colour,
                             int thickness, bool dashed) {
  if (points.size() < 2) return;
  const cv::Size size = frame_.size();
  cv::Point2d last = view.to_pixel(points.front());
  double dash_phase = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) {
    const cv::Point2d next = view.to_pixel(points[i]);
    // Screen-space thinning: points closer than 1.5 px to the last drawn one add nothing visible.
    if (i + 1 < points.size() && std::hypot(next.x - last.x, next.y - last.y) < 1.5) continue;
    cv::Point2d a = last, b = next;
    last = next;
    if (!visible_segment(a, b, size)) continue;
    if (!dashed) {
      cv::line(frame_, fixed(a), fixed(b), colour, thickness, cv::LINE_AA, kShift);
      continue;
    }
    constexpr double kDash = 8.0, kGap = 6.0;
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    for (double t = -dash_phase; t < len; t += kDash + kGap) {
      const double s0 = std::max(0.0, t), s1 = std::min(len, t + kDash);
      if (s1 <= s0) continue;
      const cv::Point2d d = (b - a) / len;
      cv::line(frame_, fixed(a + d * s0), fixed(a + d * s1), colour, thickness, cv::LINE_AA, kShift);
    }
    dash_phase = std::fmod(dash_phase + len, kDash + kGap);
  }
}

void Renderer::draw_particles(const Scene& scene, const ViewTransform& view) {
  const cv::Size size = frame_.size();
  const cv::Scalar c = scalar(colours::kParticles);
  const int radius = static_cast<int>(std::lround(options_.particle_radius_px * kFixed));
  // Headings are drawn when zoomed in far enough for them to be told apart.
  const bool headings = scene.particles->size() <= 5000 && options_.robot_radius_m * view.pixels_per_meter() >= 25.0;
  for (const Particle& p : *scene.particles) {
    const cv::Point2d q = view.to_pixel({p.pose.x, p.pose.y});
    if (!finite(q) || !inside(q, size, 8)) continue;
    cv::circle(frame_, fixed(q), radius, c, cv::FILLED, cv::LINE_AA, kShift);
    if (headings) {
      const cv::Point2d tip = q + cv::Point2d(std::cos(p.pose.theta), -std::sin(p.pose.theta)) * 7.0;
      cv::line(frame_, fixed(q), fixed(tip), c, 1, cv::LINE_AA, kShift);
    }
  }
}

// Each hypothesis: a ring whose area grows with its weight (radius from the robot's radius at
// weight 0 to four times it at weight 1), a heading line, and its weight in percent beside it.
double hypothesis_radius_m(double robot_radius_m, double weight) {
  return robot_radius_m * (1.0 + 3.0 * std::sqrt(std::clamp(weight, 0.0, 1.0)));
}

void Renderer::draw_hypotheses(const Scene& scene, const ViewTransform& view) {
  const cv::Scalar c = scalar(colours::kHypothesis);
  for (const Particle& h : *scene.hypotheses) {
    const cv::Point2d q = view.to_pixel({h.pose.x, h.pose.y});
    if (!finite(q) || !inside(q, frame_.size(), 80) || !std::isfinite(h.weight)) continue;
    const double w = std::clamp(h.weight, 0.0, 1.0);
    const double r = std::max(5.0, hypothesis_radius_m(options_.robot_radius_m, w) * view.pixels_per_meter());
    cv::circle(frame_, fixed(q), static_cast<int>(r * kFixed), c, 2, cv::LINE_AA, kShift);
    const cv::Point2d tip = q + cv::Point2d(std::cos(h.pose.theta), -std::sin(h.pose.theta)) * r;
    cv::line(frame_, fixed(q), fixed(tip), c, 2, cv::LINE_AA, kShift);
    char label[16];
    std::snprintf(label, sizeof label, "%.0f%%", 100.0 * w);
    text(frame_, label, {static_cast<int>(q.x + r + 3), static_cast<int>(q.y - 3)}, colours::kHypothesis,
         options_.font_scale);
  }
}

void Renderer::draw_path(const std::vector<Pose2>& path, const ViewTransform& view, const cv::Scalar& colour,
                         bool dashed) {
  std::vector<Point2> points;
  points.reserve(path.size());
  for (const Pose2& p : path) points.push_back({p.x, p.y});
  draw_polyline(points, view, colour, 2, dashed);
  const cv::Size size = frame_.size();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const cv::Point2d q = view.to_pixel(points[i]);
    if (!finite(q) || !inside(q, size, 10)) continue;
    const bool last = i + 1 == points.size();
    cv::circle(frame_, fixed(q), static_cast<int>((last ? 6 : 3) * kFixed), colour, last ? 2 : cv::FILLED, cv::LINE_AA,
               kShift);
  }
}

void Renderer::draw_pose(const Pose2& pose, const ViewTransform& view, PoseSource source) {
  const cv::Point2d q = view.to_pixel({pose.x, pose.y});
  if (!finite(q) || !inside(q, frame_.size(), 50)) return;
  const double r = std::max(6.0, options_.robot_radius_m * view.pixels_per_meter());
  const cv::Scalar c = scalar(colours::of(source));
  const cv::Point2d tip = q + cv::Point2d(std::cos(pose.theta), -std::sin(pose.theta)) * (1.6 * r);
  cv::circle(frame_, fixed(q), static_cast<int>(r * kFixed), c, 2, cv::LINE_AA, kShift);
  cv::line(frame_, fixed(q), fixed(tip), c, 2, cv::LINE_AA, kShift);
}

struct Renderer::LegendItem {
  enum class Kind { kMapSwatches, kSwatch, kLine, kDot, kRing, kGradient, kDashed };
  Kind kind;
  cv::Vec3b colour;
  std::string label;
};

std::vector<Renderer::LegendItem> Renderer::legend_items(const Scene& scene, const MapLayers& layers,
                                                         const Annotations& a) const {
  using K = LegendItem::Kind;
  const LayerVisibility& shown = options_.layers;
  std::vector<LegendItem> items;
  if (scene.map && shown.shown(Layer::kMap)) items.push_back({K::kMapSwatches, {}, "occupied / free / unknown"});
  if (layers.has_map() && shown.shown(Layer::kDistances)) {
    items.push_back({K::kGradient, {}, "obstacle distance 0 - " + length_label(options_.distance_scale_m)});
  }
  if (layers.has_map() && shown.shown(Layer::kFrontiers) && !layers.frontiers().empty()) {
    items.push_back({K::kSwatch, colours::kFrontier, count(layers.frontiers().size(), "frontier", "frontiers")});
  }
  if (scene.scan && !scene.scan->rays.empty() && shown.shown(Layer::kLidar)) {
    items.push_back({K::kLine, colours::kLidar, "lidar (" + count(scene.scan->rays.size(), "ray", "rays") + ")"});
  }
  if (scene.particles && !scene.particles->empty() && shown.shown(Layer::kParticles)) {
    items.push_back({K::kDot, colours::kParticles, count(scene.particles->size(), "particle", "particles")});
  }
  if (scene.hypotheses && !scene.hypotheses->empty() && shown.shown(Layer::kHypotheses)) {
    items.push_back(
        {K::kRing, colours::kHypothesis, count(scene.hypotheses->size(), "hypothesis", "hypotheses") + " (unsure)"});
  }
  if (scene.tour && !scene.tour->empty() && shown.shown(Layer::kExploration)) {
    items.push_back({K::kLine, colours::kTour, "tour (" + count(scene.tour->size(), "stop", "stops") + ")"});
  }
  if (scene.path && !scene.path->empty() && shown.shown(Layer::kPath)) {
    items.push_back({K::kLine, colours::kPath, "path (" + count(scene.path->size(), "waypoint", "waypoints") + ")"});
  }
  if (a.goal) items.push_back({K::kDashed, colours::kGoal, "goal"});
  const std::pair<PoseSource, Layer> poses[] = {{PoseSource::kSlam, Layer::kSlamPose},
                                                {PoseSource::kOdometry, Layer::kOdometryPose},
                                                {PoseSource::kTruth, Layer::kTruePose}};
  for (const auto& [source, layer] : poses) {
    if (scene.pose(source).latest && shown.shown(layer)) {
      items.push_back({K::kRing, colours::of(source), std::string(to_string(source)) + " pose"});
    }
  }
  return items;
}

// The heads-up display: each panel in its corner, drawn over the map (line height from the font).
void Renderer::draw_hud(const Scene& scene, const MapLayers& layers, const ViewTransform& view, const Annotations& a) {
  const int line_h = static_cast<int>(std::lround(40.0 * options_.font_scale));  // 18 px at 0.45
  const int bottom = a.slider ? frame_.rows - 40 : frame_.rows - 8;              // above the slider, if any
  const cv::Rect info_panel = draw_info_panel(scene, layers, a, line_h);
  draw_notes_panel(a, info_panel, line_h);
  draw_legend(scene, layers, a, bottom, line_h);
  draw_scale_bar(view, bottom);
  if (a.slider) draw_slider(a);
  if (a.help && !a.help_lines.empty()) draw_help(a, line_h);
}

// Top left: title, time, poses, exploration state, cursor; returns the panel (empty if none).
cv::Rect Renderer::draw_info_panel(const Scene& scene, const MapLayers& layers, const Annotations& a, int line_h) {
  const double fs = options_.font_scale;
  std::vector<std::pair<std::string, cv::Vec3b>> info;
  if (!a.title.empty()) info.push_back({a.title, colours::kText});
  if (!a.time_line.empty()) info.push_back({a.time_line, colours::kText});
  const std::pair<PoseSource, Layer> poses[] = {{PoseSource::kSlam, Layer::kSlamPose},
                                                {PoseSource::kTruth, Layer::kTruePose},
                                                {PoseSource::kOdometry, Layer::kOdometryPose}};
  for (const auto& [source, layer] : poses) {
    const auto& latest = scene.pose(source).latest;
    if (!latest || !options_.layers.shown(layer)) continue;
    char buf[128];
    std::snprintf(buf, sizeof(buf), "%-8s x %7.3f  y %7.3f m  heading %6.1f deg", to_string(source), latest->pose.x,
                  latest->pose.y, wrap_angle(latest->pose.theta) * 180.0 / kPi);
    info.push_back({buf, colours::of(source)});
  }
  if (scene.exploration && options_.layers.shown(Layer::kExploration)) {
    const ExplorationInfo& e = *scene.exploration;
    const cv::Vec3b c = e.state == ExplorationInfo::kStateCompleted ? colours::kTruth
                        : e.state == ExplorationInfo::kStateFailed  ? colours::kSlam
                                                                    : colours::kPath;
    info.push_back(
        {"exploration " + exploration_state_name(e.state) + " (" + exploration_status_name(e.status) + ")", c});
  }
  if (a.cursor) {
    std::string s = format("cursor x %.3f", a.cursor->x) + format("  y %.3f m", a.cursor->y);
    if (scene.map) {
      const CellIndex c = scene.map->world_to_cell(*a.cursor);
      if (scene.map->contains(c)) {
        s += "  cell (" + std::to_string(c.x) + ", " + std::to_string(c.y) + ") log-odds " +
             std::to_string(scene.map->log_odds(c));
        if (layers.has_map() && layers.distances().contains(c)) {
          const float d = layers.distances().distance_m(c);
          s += std::isfinite(d) ? format("  obstacle %.2f m", d) : std::string("  no obstacle");
        }
      }
    }
    info.push_back({s, colours::kText});
  }
  cv::Rect info_panel;
  if (!info.empty()) {
    int w = 0;
    for (const auto& [s, c] : info) w = std::max(w, text_width(s, fs));
    info_panel = cv::Rect(0, 0, w + 20, static_cast<int>(info.size()) * line_h + 10);
    darken(frame_, info_panel);
    for (std::size_t i = 0; i < info.size(); ++i) {
      text(frame_, info[i].first, {10, 6 + static_cast<int>(i + 1) * line_h - 4}, info[i].second, fs);
    }
  }
  return info_panel;
}

// Top right: status, then notes (below the info panel where they would overlap it).
void Renderer::draw_notes_panel(const Annotations& a, const cv::Rect& info_panel, int line_h) {
  const double fs = options_.font_scale;
  const cv::Size size = frame_.size();
  std::vector<std::pair<std::string, cv::Vec3b>> notes;
  if (!a.status.empty()) notes.push_back({a.status, colours::kText});
  for (const std::string& n : a.notes) notes.push_back({n, colours::kNote});
  if (notes.empty()) return;
  int w = 0;
  for (const auto& [s, c] : notes) w = std::max(w, text_width(s, fs));
  cv::Rect panel(size.width - w - 20, 0, w + 20, static_cast<int>(notes.size()) * line_h + 10);
  if ((panel & info_panel).area() > 0) panel.y = info_panel.br().y + 4;  // below the info, not over it
  darken(frame_, panel);
  for (std::size_t i = 0; i < notes.size(); ++i) {
    text(frame_, notes[i].first, {panel.x + 10, panel.y + 6 + static_cast<int>(i + 1) * line_h - 4}, notes[i].second,
         fs);
  }
}

// Bottom left: the legend of what is drawn, its last row just above `bottom`.
void Renderer::draw_legend(const Scene& scene, const MapLayers& layers, const Annotations& a, int bottom, int line_h) {
  const double fs = options_.font_scale;
  const std::vector<LegendItem> items = legend_items(scene, layers, a);
  if (items.empty()) return;
  const int swatch_w = 46;
  int w = 0;
  for (const LegendItem& it : items) w = std::max(w, text_width(it.label, fs));
  const int panel_h = static_cast<int>(items.size()) * line_h + 8;
  const cv::Rect panel(0, bottom - panel_h, swatch_w + w + 20, panel_h);
  darken(frame_, panel);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const LegendItem& it = items[i];
    const int y = panel.y + 4 + static_cast<int>(i) * line_h;  // row top
    const int mid = y + line_h / 2;
    const int x = 10;
    using K = LegendItem::Kind;
    switch (it.kind) {
      case K::kMapSwatches:
        for (int k = 0; k < 3; ++k) {
          const cv::Vec3b c = map_colour(k == 0 ? 100 : k == 1 ? -100 : 0);
          cv::rectangle(frame_, cv::Rect(x + k * 13, mid - 5, 11, 11), scalar(c), cv::FILLED);
        }
        break;
      case K::kSwatch: cv::rectangle(frame_, cv::Rect(x, mid - 5, 36, 11), scalar(it.colour), cv::FILLED); break;
      case K::kGradient:
        for (int k = 0; k < 36; ++k) {
          const cv::Vec3b c = distance_lut_.at<cv::Vec3b>(k * 255 / 35);
          cv::line(frame_, {x + k, mid - 5}, {x + k, mid + 5}, scalar(c), 1);
        }
        break;
      case K::kLine: cv::line(frame_, {x, mid}, {x + 36, mid}, scalar(it.colour), 2, cv::LINE_AA); break;
      case K::kDashed:
        for (int k = 0; k < 36; k += 12)
          cv::line(frame_, {x + k, mid}, {x + k + 7, mid}, scalar(it.colour), 2, cv::LINE_AA);
        break;
      case K::kDot:
        for (int k = 0; k < 3; ++k)
          cv::circle(frame_, {x + 6 + 12 * k, mid}, 2, scalar(it.colour), cv::FILLED, cv::LINE_AA);
        break;
      case K::kRing:
        cv::circle(frame_, {x + 10, mid}, 6, scalar(it.colour), 2, cv::LINE_AA);
        cv::line(frame_, {x + 10, mid}, {x + 26, mid}, scalar(it.colour), 2, cv::LINE_AA);
        break;
    }
    text(frame_, it.label, {x + swatch_w, mid + 5}, colours::kText, fs);
  }
}

// Bottom right: a scale bar of a round length, ending just above `bottom`.
void Renderer::draw_scale_bar(const ViewTransform& view, int bottom) {
  const double fs = options_.font_scale;
  const cv::Size size = frame_.size();
  const double len_m = nice_length(view.pixels_per_meter(), 150.0);
  const int len_px = static_cast<int>(std::lround(len_m * view.pixels_per_meter()));
  const std::string label = length_label(len_m);
  const int panel_w = std::max(len_px, text_width(label, fs)) + 20;
  const cv::Rect panel(size.width - panel_w, bottom - 34, panel_w, 34);
  darken(frame_, panel);
  const int x1 = size.width - 10, x0 = x1 - len_px, y = bottom - 8;
  const cv::Scalar c = scalar(colours::kText);
  cv::line(frame_, {x0, y}, {x1, y}, c, 2);
  cv::line(frame_, {x0, y - 5}, {x0, y + 1}, c, 2);
  cv::line(frame_, {x1, y - 5}, {x1, y + 1}, c, 2);
  text(frame_, label, {x1 - text_width(label, fs), y - 9}, colours::kText, fs);
}

// Bottom: the time slider at *a.slider in [0, 1], with its end labels.
void Renderer::draw_slider(const Annotations& a) {
  const double fs = options_.font_scale;
  const cv::Size size = frame_.size();
  const SliderLayout s = slider_layout(size);
  darken(frame_, {0, size.height - 36, size.width, 36});
  cv::rectangle(frame_, s.track, scalar(colours::kGrid), cv::FILLED);
  const int filled = static_cast<int>(std::lround(std::clamp(*a.slider, 0.0, 1.0) * s.track.width));
  cv::rectangle(frame_, cv::Rect(s.track.x, s.track.y, filled, s.track.height), scalar(colours::kPath), cv::FILLED);
  cv::circle(frame_, {s.track.x + filled, s.track.y + s.track.height / 2}, 7, scalar(colours::kText), cv::FILLED,
             cv::LINE_AA);
  text(frame_, a.slider_start, {8, s.track.y + 8}, colours::kText, fs);
  text(frame_, a.slider_end, {size.width - 8 - text_width(a.slider_end, fs), s.track.y + 8}, colours::kText, fs);
}

// Centre: the key help.
void Renderer::draw_help(const Annotations& a, int line_h) {
  const double fs = options_.font_scale;
  const cv::Size size = frame_.size();
  int key_w = 0, desc_w = 0;
  for (const auto& [k, d] : a.help_lines) {
    key_w = std::max(key_w, text_width(k, fs));
    desc_w = std::max(desc_w, text_width(d, fs));
  }
  const std::string title = "botgui keys (h closes)";
  const int w = std::max(key_w + desc_w + 30, text_width(title, fs * 1.2)) + 30;
  const int h = static_cast<int>(a.help_lines.size() + 1) * line_h + 30;
  const cv::Rect panel((size.width - w) / 2, std::max(0, (size.height - h) / 2), w, h);
  darken(frame_, panel, 0.2);
  cv::rectangle(frame_, panel, scalar(colours::kGrid), 1);
  text(frame_, title, {panel.x + 15, panel.y + line_h + 6}, colours::kPath, fs * 1.2);
  for (std::size_t i = 0; i < a.help_lines.size(); ++i) {
    const int y = panel.y + 16 + static_cast<int>(i + 2) * line_h;
    text(frame_, a.help_lines[i].first, {panel.x + 15, y}, colours::kNote, fs);
    text(frame_, a.help_lines[i].second, {panel.x + 15 + key_w + 30, y}, colours::kText, fs);
  }
}

const cv::Mat& Renderer::render(const Scene& scene, const MapLayers& layers, const ViewTransform& view,
                                const Annotations& annotations) {
  options_.check();
  const LayerVisibility& shown = options_.layers;
  frame_.create(view.image_size(), CV_8UC3);
  frame_.setTo(scalar(colours::kBackground));
  if (scene.map && scene.map->num_cells() > 0) {
    build_cell_image(scene, layers);
    draw_cells(scene, view);
  }
  if (shown.shown(Layer::kGrid)) draw_grid_lines(view);
  if (scene.scan && shown.shown(Layer::kLidar)) draw_lidar(scene, view);
  const std::pair<PoseSource, Layer> poses[] = {{PoseSource::kOdometry, Layer::kOdometryPose},
                                                {PoseSource::kTruth, Layer::kTruePose},
                                                {PoseSource::kSlam, Layer::kSlamPose}};
  if (shown.shown(Layer::kTraces)) {
    for (const auto& [source, layer] : poses) {
      if (shown.shown(layer)) draw_polyline(scene.pose(source).trace, view, scaled(colours::of(source), 0.8), 1);
    }
  }
  if (scene.particles && shown.shown(Layer::kParticles)) draw_particles(scene, view);
  if (scene.hypotheses && shown.shown(Layer::kHypotheses)) draw_hypotheses(scene, view);
  if (scene.tour && scene.tour->size() > 0 && shown.shown(Layer::kExploration)) {
    // The frontier tour from the robot: dashed legs between targets (straight lines, not paths).
    std::vector<Point2> legs;
    if (const std::optional<StampedPose2> robot = scene.best_pose()) legs.push_back({robot->pose.x, robot->pose.y});
    legs.insert(legs.end(), scene.tour->begin(), scene.tour->end());
    draw_polyline(legs, view, scalar(colours::kTour), 1, true);
    for (const Point2& p : *scene.tour) {
      const cv::Point2d q = view.to_pixel(p);
      if (finite(q) && inside(q, frame_.size(), 10)) {
        cv::circle(frame_, fixed(q), static_cast<int>(3 * kFixed), scalar(colours::kTour), cv::FILLED, cv::LINE_AA,
                   kShift);
      }
    }
  }
  if (scene.path && shown.shown(Layer::kPath)) draw_path(*scene.path, view, scalar(colours::kPath), false);
  if (!annotations.goal_path.empty()) draw_path(annotations.goal_path, view, scalar(colours::kGoal), true);
  if (annotations.goal) {
    const cv::Point2d g = view.to_pixel(*annotations.goal);
    if (finite(g) && inside(g, frame_.size(), 20)) {
      const cv::Scalar c = scalar(colours::kGoal);
      cv::line(frame_, fixed(g + cv::Point2d(-8, -8)), fixed(g + cv::Point2d(8, 8)), c, 2, cv::LINE_AA, kShift);
      cv::line(frame_, fixed(g + cv::Point2d(-8, 8)), fixed(g + cv::Point2d(8, -8)), c, 2, cv::LINE_AA, kShift);
    }
  }
  for (const auto& [source, layer] : poses) {
    if (scene.pose(source).latest && shown.shown(layer)) draw_pose(scene.pose(source).latest->pose, view, source);
  }
  if (shown.shown(Layer::kHud)) draw_hud(scene, layers, view, annotations);
  return frame_;
}

}  // namespace botlab::viewer
