// The view transform: world <-> pixel with +y up, fitting, panning and zooming.
#include <gtest/gtest.h>

#include "botlab/viewer/view_transform.hpp"

namespace botlab::viewer {
namespace {

TEST(ViewTransform, WorldYPointsUpAndTheCentreIsTheImageCentre) {
  const ViewTransform v({800, 600}, {1.0, 2.0}, 100.0);
  const cv::Point2d c = v.to_pixel({1.0, 2.0});
  EXPECT_DOUBLE_EQ(c.x, 400.0);
  EXPECT_DOUBLE_EQ(c.y, 300.0);
  const cv::Point2d up = v.to_pixel({1.0, 2.5});  // half a metre up: 50 px higher on screen
  EXPECT_DOUBLE_EQ(up.x, 400.0);
  EXPECT_DOUBLE_EQ(up.y, 250.0);
  const cv::Point2d right = v.to_pixel({1.1, 2.0});
  EXPECT_NEAR(right.x, 410.0, 1e-9);
  EXPECT_EQ(v.pixel_index({1.0, 2.0}), cv::Point(400, 300));
  EXPECT_EQ(v.pixel_index({0.99999, 2.00001}), cv::Point(399, 299));
}

TEST(ViewTransform, ToWorldInvertsToPixel) {
  const ViewTransform v({640, 480}, {-3.0, 0.5}, 37.5);
  for (const Point2 p : {Point2{0, 0}, Point2{-3.7, 1.2}, Point2{10, -20}}) {
    const Point2 back = v.to_world(v.to_pixel(p));
    EXPECT_NEAR(back.x, p.x, 1e-9);
    EXPECT_NEAR(back.y, p.y, 1e-9);
  }
}

TEST(ViewTransform, FitShowsTheWholeBoxInsideTheMargins) {
  WorldBox box;
  box.add(Point2{-1.0, -2.0});
  box.add(Point2{3.0, 1.0});
  const ViewMargins m;
  const ViewTransform v = ViewTransform::fit(box, {1000, 800}, m);
  for (const Point2 corner : {Point2{-1, -2}, Point2{3, 1}, Point2{-1, 1}, Point2{3, -2}}) {
    const cv::Point2d p = v.to_pixel(corner);
    EXPECT_GE(p.x, m.left - 1e-9);
    EXPECT_LE(p.x, 1000 - m.right + 1e-9);
    EXPECT_GE(p.y, m.top - 1e-9);
    EXPECT_LE(p.y, 800 - m.bottom + 1e-9);
  }
  // As large as possible: one side of the box touches the usable area (width 960 for 4 m, or
  // height 650 for 3 m: the height binds).
  EXPECT_NEAR(v.pixels_per_meter(), (800.0 - m.top - m.bottom) / 3.0, 1e-9);
}

TEST(ViewTransform, FitOfAnEmptyOrTinyBoxUsesTheMinimumExtent) {
  const ViewTransform empty = ViewTransform::fit(WorldBox{}, {500, 500}, {0, 0, 0, 0}, 2.0);
  EXPECT_NEAR(empty.pixels_per_meter(), 250.0, 1e-9);
  WorldBox point;
  point.add(Point2{5.0, 5.0});
  const ViewTransform v = ViewTransform::fit(point, {500, 500}, {0, 0, 0, 0}, 2.0);
  EXPECT_NEAR(v.pixels_per_meter(), 250.0, 1e-9);
  EXPECT_NEAR(v.to_pixel({5.0, 5.0}).x, 250.0, 1e-9);
}

TEST(ViewTransform, ZoomKeepsThePointUnderTheCursor) {
  ViewTransform v({800, 600}, {0.0, 0.0}, 50.0);
  const cv::Point2d cursor(123.0, 456.0);
  const Point2 before = v.to_world(cursor);
  v.zoom_at(cursor, 2.5);
  EXPECT_NEAR(v.pixels_per_meter(), 125.0, 1e-9);
  const Point2 after = v.to_world(cursor);
  EXPECT_NEAR(after.x, before.x, 1e-9);
  EXPECT_NEAR(after.y, before.y, 1e-9);
  v.zoom_at(cursor, 1e-9);  // clamped, not zero
  EXPECT_DOUBLE_EQ(v.pixels_per_meter(), ViewTransform::kMinPixelsPerMeter);
}

TEST(ViewTransform, PanMovesTheWorldWithTheDrag) {
  ViewTransform v({800, 600}, {0.0, 0.0}, 100.0);
  const Point2 p{0.3, -0.2};
  const cv::Point2d before = v.to_pixel(p);
  v.pan_pixels(40.0, -25.0);
  const cv::Point2d after = v.to_pixel(p);
  EXPECT_NEAR(after.x - before.x, 40.0, 1e-9);
  EXPECT_NEAR(after.y - before.y, -25.0, 1e-9);
}

TEST(ViewTransform, RejectsBadParameters) {
  EXPECT_THROW(ViewTransform({0, 10}, {}, 1.0), std::invalid_argument);
  EXPECT_THROW(ViewTransform({10, 10}, {}, 0.0), std::invalid_argument);
  EXPECT_THROW(ViewTransform({10, 10}, {std::nan(""), 0.0}, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace botlab::viewer
