#pragma once
// The view: which part of the world an image shows. World +y points up on screen. Pixel
// coordinates are continuous: pixel (column i, row j) covers [i, i+1) x [j, j+1), so its centre
// is at (i + 0.5, j + 0.5) and the pixel containing a point is (floor(u), floor(v)).
#include <opencv2/core.hpp>

#include "botlab/common/pose2.hpp"
#include "botlab/viewer/scene.hpp"

namespace botlab::viewer {

struct ViewMargins {  // pixels kept free of content by fit(), for the heads-up display
  int left = 20, top = 100, right = 20, bottom = 50;
};

class ViewTransform {
 public:
  // Shows `pixels_per_meter` pixels per metre with world point `center` at the image centre.
  // Throws std::invalid_argument for a non-positive image size or scale, or a non-finite centre.
  ViewTransform(cv::Size image_size, Point2 center, double pixels_per_meter);
  // A 1 m-per-100-px view of the origin.
  explicit ViewTransform(cv::Size image_size = {1000, 800}) : ViewTransform(image_size, {}, 100.0) {}

  // The view that shows `box` as large as possible inside the image minus `margins`, centred
  // there; a box smaller than min_extent_m on a side is grown about its centre to that size
  // (so a single point gets a sensible zoom). An empty box gives a min_extent_m view of the origin.
  static ViewTransform fit(const WorldBox& box, cv::Size image_size, const ViewMargins& margins = {},
                           double min_extent_m = 1.0);

  cv::Point2d to_pixel(Point2 world) const;
  Point2 to_world(cv::Point2d pixel) const;
  // The pixel (column, row) containing a world point (floor of to_pixel; may be off-image).
  cv::Point pixel_index(Point2 world) const;

  // Moves the view so the world moves by (dx, dy) pixels on screen (drag to pan).
  void pan_pixels(double dx, double dy);
  // Multiplies the scale by `factor` keeping the world point under `pixel` in place (wheel zoom);
  // the scale stays within [kMinPixelsPerMeter, kMaxPixelsPerMeter].
  void zoom_at(cv::Point2d pixel, double factor);
  void center_on(Point2 world) { center_ = world; }

  cv::Size image_size() const { return size_; }
  Point2 center() const { return center_; }
  double pixels_per_meter() const { return pixels_per_meter_; }
  // The world rectangle the image shows.
  WorldBox visible_box() const;

  static constexpr double kMinPixelsPerMeter = 0.5;
  static constexpr double kMaxPixelsPerMeter = 5000.0;

 private:
  cv::Size size_;
  Point2 center_;
  double pixels_per_meter_;
};

}  // namespace botlab::viewer
