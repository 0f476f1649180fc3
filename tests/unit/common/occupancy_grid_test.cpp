#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "botlab/common/grid_image.hpp"
#include "botlab/common/occupancy_grid.hpp"

namespace botlab {
namespace {

TEST(OccupancyGrid, WorldToCellUsesFloorFromTheOriginCorner) {
  OccupancyGrid grid(200, 200, 0.05, {-5.0, -5.0});
  EXPECT_EQ(grid.world_to_cell({0.0, 0.0}), (CellIndex{100, 100}));
  EXPECT_EQ(grid.world_to_cell({-5.0, -5.0}), (CellIndex{0, 0}));
  EXPECT_EQ(grid.world_to_cell({-5.001, 4.999}), (CellIndex{-1, 199}));
  EXPECT_EQ(grid.world_to_cell({5.0, 5.0}), (CellIndex{200, 200}));
  EXPECT_FALSE(grid.contains({200, 0}));
  for (int x : {0, 17, 199}) {
    for (int y : {0, 99, 199}) {
      const Point2 c = grid.cell_center({x, y});
      EXPECT_EQ(grid.world_to_cell(c), (CellIndex{x, y}));
    }
  }
}

TEST(OccupancyGrid, FarAndNonFinitePointsMapOutsideWithoutOverflow) {
  OccupancyGrid grid(10, 10, 0.05);
  const double kInf = std::numeric_limits<double>::infinity();
  for (double v : {1e300, -1e300, std::nan(""), kInf, -kInf}) {
    EXPECT_FALSE(grid.contains(grid.world_to_cell({v, 0.1})));
    EXPECT_FALSE(grid.contains(grid.world_to_cell({0.1, v})));
  }
  EXPECT_EQ(grid.world_to_cell({1e300, 0}).x, 1 << 30);
}

TEST(OccupancyGrid, OutsideReadsUnknownAndWritesAreIgnored) {
  OccupancyGrid grid(4, 3, 0.1);
  EXPECT_TRUE(grid.set_log_odds({3, 2}, 50));
  EXPECT_FALSE(grid.set_log_odds({4, 0}, 50));
  EXPECT_FALSE(grid.set_log_odds({0, -1}, 50));
  EXPECT_EQ(grid.log_odds({-1, 0}), 0);
  EXPECT_EQ(grid.state({3, 2}), CellState::kOccupied);
  grid.set_log_odds({0, 0}, -1);
  EXPECT_EQ(grid.state({0, 0}), CellState::kFree);
  EXPECT_EQ(grid.state({1, 1}), CellState::kUnknown);
  EXPECT_EQ(grid.cells()[2 * 4 + 3], 50);
}

TEST(OccupancyGrid, RejectsBadGeometry) {
  EXPECT_THROW(OccupancyGrid(-1, 2, 0.05), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(2, 2, 0.0), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(2, 2, std::nan("")), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(2, 2, 0.05, {INFINITY, 0}), std::invalid_argument);
}

TEST(GridImage, OccupiedIsDarkAndRowZeroIsAtTheBottom) {
  OccupancyGrid grid(3, 2, 0.05);
  grid.set_log_odds({0, 0}, 127);   // bottom-left in the image
  grid.set_log_odds({2, 1}, -128);  // top-right
  const cv::Mat img = render_grid(grid, {2});
  ASSERT_EQ(img.cols, 6);
  ASSERT_EQ(img.rows, 4);
  EXPECT_EQ(img.at<cv::Vec3b>(3, 0), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(img.at<cv::Vec3b>(2, 1), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(img.at<cv::Vec3b>(0, 5), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(img.at<cv::Vec3b>(0, 0), cv::Vec3b(127, 127, 127));
  const cv::Point p = world_to_pixel(grid, grid.cell_center({0, 0}), {2});
  EXPECT_EQ(p, cv::Point(1, 3));
}

}  // namespace
}  // namespace botlab

namespace botlab {
namespace {

// GridFrame: the one placement rule (occupancy_grid.hpp), at its edges.
TEST(GridFrame, APointOnACellBorderBelongsToTheCellAboveAndRightOfIt) {
  const GridFrame frame{{-1.0, 2.0}, 0.5};
  EXPECT_EQ(frame.world_to_cell({-1.0, 2.0}), (CellIndex{0, 0}));  // the origin corner
  EXPECT_EQ(frame.world_to_cell({-0.5, 2.5}), (CellIndex{1, 1}));  // an inner corner
  EXPECT_EQ(frame.world_to_cell({-0.5, 2.25}), (CellIndex{1, 0}));
  EXPECT_EQ(frame.world_to_cell({-0.75, 2.5}), (CellIndex{0, 1}));
  EXPECT_EQ(frame.world_to_cell({std::nextafter(-0.5, -1.0), 2.25}), (CellIndex{0, 0}));
}

TEST(GridFrame, NegativeCoordinatesRoundDown) {
  const GridFrame frame{{0.0, 0.0}, 1.0};
  EXPECT_EQ(frame.world_to_cell({-0.5, -0.5}), (CellIndex{-1, -1}));
  EXPECT_EQ(frame.world_to_cell({-1.0, -2.0}), (CellIndex{-1, -2}));
  EXPECT_EQ(frame.world_to_cell({-1e-12, 0.0}), (CellIndex{-1, 0}));
  EXPECT_EQ(frame.world_to_cell({-0.0, 0.0}), (CellIndex{0, 0}));
  CellIndex c;
  ASSERT_TRUE(frame.cell_containing({-2.5, 3.5}, c));
  EXPECT_EQ(c, (CellIndex{-3, 3}));
}

TEST(GridFrame, CellCentresMapBackToTheirCells) {
  const GridFrame frame{{0.3, -7.1}, 0.05};
  for (int x = -40; x <= 40; x += 3) {
    for (int y = -40; y <= 40; y += 7) EXPECT_EQ(frame.world_to_cell(frame.cell_center({x, y})), (CellIndex{x, y}));
  }
}

TEST(GridFrame, FarAndNonFinitePointsHaveNoCellAndSaturate) {
  const GridFrame frame{{0.0, 0.0}, 1.0};
  const double kInf = std::numeric_limits<double>::infinity();
  const double kNaN = std::numeric_limits<double>::quiet_NaN();
  const int far = GridFrame::kFarCell;
  EXPECT_EQ(frame.world_to_cell({kInf, 0.5}), (CellIndex{far, 0}));
  EXPECT_EQ(frame.world_to_cell({0.5, -kInf}), (CellIndex{0, -far}));
  EXPECT_EQ(frame.world_to_cell({kNaN, kNaN}), (CellIndex{-far, -far}));
  EXPECT_EQ(frame.world_to_cell({1e300, -1e300}), (CellIndex{far, -far}));
  // The last cell that exists on each side, and the first that does not.
  EXPECT_EQ(frame.world_to_cell({far - 0.5, -far + 1.5}), (CellIndex{far - 1, -far + 1}));
  EXPECT_EQ(frame.world_to_cell({far + 0.5, -far + 0.5}), (CellIndex{far, -far}));
  CellIndex c{7, 7};
  for (Point2 p : std::vector<Point2>{{kNaN, 0.0}, {0.0, kNaN}, {kInf, 0.0}, {0.0, -kInf}, {far, 0.0}, {0.0, -far}}) {
    EXPECT_FALSE(frame.cell_containing(p, c)) << p.x << " " << p.y;
    EXPECT_EQ(c, (CellIndex{7, 7}));  // untouched
  }
  EXPECT_TRUE(frame.cell_containing({far - 0.5, -far + 1.5}, c));
  EXPECT_EQ(c, (CellIndex{far - 1, -far + 1}));
}

TEST(GridFrame, TheGridPlacesItsCellsByItsFrame) {
  const OccupancyGrid grid(4, 3, 0.25, {-0.5, 0.25});  // covers [-0.5, 0.5) x [0.25, 1.0)
  EXPECT_EQ(grid.frame(), (GridFrame{{-0.5, 0.25}, 0.25}));
  for (Point2 p : std::vector<Point2>{{-0.5, 0.25}, {0.0, 0.5}, {-0.51, 0.24}, {0.5, 1.0}}) {
    EXPECT_EQ(grid.world_to_cell(p), grid.frame().world_to_cell(p));
  }
  EXPECT_TRUE(grid.contains(grid.world_to_cell({-0.5, 0.25})));
  EXPECT_EQ(grid.world_to_cell({0.5, 1.0}), (CellIndex{4, 3}));  // the far borders belong outside
  EXPECT_FALSE(grid.contains(grid.world_to_cell({0.5, 1.0})));
}

}  // namespace
}  // namespace botlab
