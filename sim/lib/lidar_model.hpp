#pragma once
// A rotating 2D lidar in the manner of the RPLidar A1 on the MBot, at the robot's centre.
//
// Timing: the head turns continuously at scan_rate_hz with rays_per_scan evenly spaced rays per
// turn; ray g (counting from the first ray of the run, scan k = g / N, index i = g % N) is taken
// at time round(g * 1e6 / (rate * N)) us, from the robot pose at that instant (interpolated
// within the physics step), so a scan taken while the robot moves is skewed exactly as a real
// one is. A scan is delivered when its last ray has been taken; its utime is its first ray's.
//
// Angles, as in BotLab's logs: clockwise, thetas[i] = 2 pi (1 - (i + 1/2) / N), descending with
// the index; ray i points along world angle pose.theta - thetas[i]. With head_turns_clockwise
// (the RPLidar's real direction of rotation, used by the emulated RPLidar) the head turns the
// other way: thetas[i] = 2 pi (i + 1/2) / N, ascending with the index and with time.
//
// Ranges: the exact distance to the first wall cell (Amanatides-Woo traversal, grid_ray.hpp) plus
// Gaussian noise of range_noise_std_m; a ray with no wall within max_range_m, a measured range
// outside [min_range_m, max_range_m], or a dropout (probability dropout_probability per ray) is
// reported as range 0 with intensity 0, as the RPLidar does.
#include <cstdint>
#include <utility>
#include <vector>

#include "botlab/common/pose2.hpp"
#include "botlab/common/time.hpp"
#include "botlab/common/random.hpp"
#include "sim/lib/world.hpp"

namespace botlab::sim {

struct LidarOptions {
  bool enabled = true;
  int rays_per_scan = 300;            // > 0
  double scan_rate_hz = 10.0;         // turns per second, > 0
  double min_range_m = 0.15;          // RPLidar A1 datasheet, >= 0
  double max_range_m = 12.0;          // RPLidar A1 datasheet, > min_range_m
  double range_noise_std_m = 0.01;    // >= 0
  double dropout_probability = 0.01;  // in [0, 1]
  double return_intensity = 47.0;     // reported for a valid return (RPLidar quality 47)
  bool head_turns_clockwise = false;  // see above: false keeps the simulator's historic order

  void check() const;  // throws std::invalid_argument naming the first field out of range
};

struct LidarRay {
  double range_m = 0.0;    // 0 = no return
  double theta_rad = 0.0;  // clockwise sensor angle
  TimestampUs utime = 0;
  double intensity = 0.0;
};

struct LidarScan {
  TimestampUs utime = 0;      // first ray's time (lidar_t.utime)
  TimestampUs end_utime = 0;  // last ray's time: when the scan is complete and delivered
  std::vector<LidarRay> rays;
};

class LidarModel {
 public:
  // The world must outlive the model.
  LidarModel(const LidarOptions& options, const World& world, uint64_t seed);

  // Takes every ray whose time lies in [t0_us, t1_us), the robot moving from pose0 (at t0) to
  // pose1 (at t1), and appends each scan that completes to `completed`. Successive calls must
  // cover the time line without gaps, starting at 0 (each t0 the previous t1).
  // When `taken` is given, every ray taken is also appended to it as it is taken, with its index
  // within its scan (for a device that streams rays as they are measured).
  void sweep(TimestampUs t0_us, const Pose2& pose0, TimestampUs t1_us, const Pose2& pose1,
             std::vector<LidarScan>& completed, std::vector<std::pair<int, LidarRay>>* taken = nullptr);
  int rays_per_scan() const { return options_.rays_per_scan; }
  // The time of the next ray to be taken [us].
  TimestampUs next_ray_time_us() const { return ray_time_us(next_ray_); }

 private:
  TimestampUs ray_time_us(int64_t ray) const;
  LidarRay take_ray(int64_t ray, const Pose2& pose);

  LidarOptions options_;
  const World& world_;
  Rng range_noise_;
  Rng dropout_noise_;
  double ray_period_us_;
  std::vector<double> thetas_rad_;
  int64_t next_ray_ = 0;
  LidarScan current_;
};

}  // namespace botlab::sim
