#include "botlab/common/grid_image.hpp"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace botlab {

cv::Mat render_grid(const OccupancyGrid& grid, const GridImageOptions& options) {
  if (options.pixels_per_cell < 1) throw std::invalid_argument("pixels_per_cell must be >= 1");
  cv::Mat gray(grid.height(), grid.width(), CV_8UC1);
  const auto& cells = grid.cells();
  for (int y = 0; y < grid.height(); ++y) {
    auto* row = gray.ptr<uint8_t>(grid.height() - 1 - y);
    for (int x = 0; x < grid.width(); ++x) {
      const int odds =
          cells[static_cast<std::size_t>(y) * static_cast<std::size_t>(grid.width()) + static_cast<std::size_t>(x)];
      row[x] = static_cast<uint8_t>(127 - odds);
    }
  }
  cv::Mat scaled;
  if (options.pixels_per_cell == 1 || grid.num_cells() == 0) {
    scaled = gray;
  } else {
    cv::resize(gray, scaled, cv::Size(), options.pixels_per_cell, options.pixels_per_cell, cv::INTER_NEAREST);
  }
  cv::Mat bgr;
  cv::cvtColor(scaled, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

cv::Point world_to_pixel(const OccupancyGrid& grid, Point2 world, const GridImageOptions& options) {
  const double cells_x = (world.x - grid.origin().x) / grid.meters_per_cell();
  const double cells_y = (world.y - grid.origin().y) / grid.meters_per_cell();
  const double ppc = options.pixels_per_cell;
  return {static_cast<int>(std::floor(cells_x * ppc)), static_cast<int>(std::floor((grid.height() - cells_y) * ppc))};
}

void write_png(const cv::Mat& image, const std::string& path) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, image);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot write PNG: " + e.what());
  }
  if (!ok) throw std::runtime_error(path + ": cannot write PNG");
}

}  // namespace botlab
