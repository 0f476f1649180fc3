#include "botlab/viewer/view_transform.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace botlab::viewer {

ViewTransform::ViewTransform(cv::Size image_size, Point2 center, double pixels_per_meter)
    : size_(image_size), center_(center), pixels_per_meter_(pixels_per_meter) {
  if (image_size.width <= 0 || image_size.height <= 0) throw std::invalid_argument("view image size must be positive");
  if (!(pixels_per_meter > 0.0) || !std::isfinite(pixels_per_meter)) {
    throw std::invalid_argument("view scale must be a positive number of pixels per metre");
  }
  if (!std::isfinite(center.x) || !std::isfinite(center.y)) throw std::invalid_argument("view centre must be finite");
}

ViewTransform ViewTransform::fit(const WorldBox& box, cv::Size image_size, const ViewMargins& margins,
                                 double min_extent_m) {
  const double usable_w = std::max(1, image_size.width - margins.left - margins.right);
  const double usable_h = std::max(1, image_size.height - margins.top - margins.bottom);
  Point2 mid{0.0, 0.0};
  double w = min_extent_m, h = min_extent_m;
  if (!box.empty) {
    mid = {0.5 * (box.min_x + box.max_x), 0.5 * (box.min_y + box.max_y)};
    w = std::max(box.width(), min_extent_m);
    h = std::max(box.height(), min_extent_m);
  }
  const double scale = std::clamp(std::min(usable_w / w, usable_h / h), kMinPixelsPerMeter, kMaxPixelsPerMeter);
  // The usable area's centre, in pixels, shifted from the image centre by the margins' imbalance.
  const double du = 0.5 * (margins.left - margins.right);
  const double dv = 0.5 * (margins.top - margins.bottom);
  return ViewTransform(image_size, {mid.x - du / scale, mid.y + dv / scale}, scale);
}

cv::Point2d ViewTransform::to_pixel(Point2 world) const {
  return {0.5 * size_.width + (world.x - center_.x) * pixels_per_meter_,
          0.5 * size_.height - (world.y - center_.y) * pixels_per_meter_};
}

Point2 ViewTransform::to_world(cv::Point2d pixel) const {
  return {center_.x + (pixel.x - 0.5 * size_.width) / pixels_per_meter_,
          center_.y - (pixel.y - 0.5 * size_.height) / pixels_per_meter_};
}

cv::Point ViewTransform::pixel_index(Point2 world) const {
  const cv::Point2d p = to_pixel(world);
  constexpr double kLimit = 1.0e9;  // saturate far-away points instead of overflowing int
  return {static_cast<int>(std::floor(std::clamp(p.x, -kLimit, kLimit))),
          static_cast<int>(std::floor(std::clamp(p.y, -kLimit, kLimit)))};
}

void ViewTransform::pan_pixels(double dx, double dy) {
  center_.x -= dx / pixels_per_meter_;
  center_.y += dy / pixels_per_meter_;
}

void ViewTransform::zoom_at(cv::Point2d pixel, double factor) {
  if (!(factor > 0.0) || !std::isfinite(factor)) return;
  const Point2 anchor = to_world(pixel);
  pixels_per_meter_ = std::clamp(pixels_per_meter_ * factor, kMinPixelsPerMeter, kMaxPixelsPerMeter);
  // Put the anchor back under the pixel.
  const Point2 moved = to_world(pixel);
  center_.x += anchor.x - moved.x;
  center_.y += anchor.y - moved.y;
}

WorldBox ViewTransform::visible_box() const {
  WorldBox box;
  box.add(to_world({0.0, 0.0}));
  box.add(to_world({static_cast<double>(size_.width), static_cast<double>(size_.height)}));
  return box;
}

}  // namespace botlab::viewer
