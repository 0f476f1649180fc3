#include "sim/lib/lidar_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/lib/grid_ray.hpp"

namespace botlab::sim {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("lidar options: " + what);
}

}  // namespace

void LidarOptions::check() const {
  const LidarOptions& o = *this;
  require(o.rays_per_scan > 0, "rays per scan must be > 0");
  require(std::isfinite(o.scan_rate_hz) && o.scan_rate_hz > 0.0, "scan rate must be > 0 [Hz]");
  require(std::isfinite(o.min_range_m) && o.min_range_m >= 0.0, "min range must be >= 0 [m]");
  require(std::isfinite(o.max_range_m) && o.max_range_m > o.min_range_m,
          "max range must be finite and > min range [m]");
  require(std::isfinite(o.range_noise_std_m) && o.range_noise_std_m >= 0.0, "range noise must be >= 0 [m]");
  require(std::isfinite(o.dropout_probability) && o.dropout_probability >= 0.0 && o.dropout_probability <= 1.0,
          "dropout probability must be in [0, 1]");
  require(std::isfinite(o.return_intensity), "return intensity must be finite");
  // One ray per microsecond at most: ray times are whole microseconds and must increase.
  require(o.scan_rate_hz * o.rays_per_scan <= 1e6, "more than 1e6 rays per second");
}

LidarModel::LidarModel(const LidarOptions& options, const World& world, uint64_t seed)
    : options_((options.check(), options)),
      world_(world),
      range_noise_(seed, "lidar_range"),
      dropout_noise_(seed, "lidar_dropout"),
      ray_period_us_(1e6 / (options.scan_rate_hz * options.rays_per_scan)),
      thetas_rad_(static_cast<std::size_t>(options.rays_per_scan)) {
  const double n = options.rays_per_scan;
  for (int i = 0; i < options.rays_per_scan; ++i) {
    thetas_rad_[static_cast<std::size_t>(i)] =
        options.head_turns_clockwise ? 2.0 * kPi * (i + 0.5) / n : 2.0 * kPi * (1.0 - (i + 0.5) / n);
  }
  current_.rays.reserve(thetas_rad_.size());
}

TimestampUs LidarModel::ray_time_us(int64_t ray) const {
  return static_cast<TimestampUs>(std::llround(static_cast<double>(ray) * ray_period_us_));
}

LidarRay LidarModel::take_ray(int64_t ray, const Pose2& pose) {
  const int index = static_cast<int>(ray % options_.rays_per_scan);
  LidarRay r;
  r.theta_rad = thetas_rad_[static_cast<std::size_t>(index)];
  r.utime = ray_time_us(ray);
  const RayHit hit = cast_ray(world_, {pose.x, pose.y}, pose.theta - r.theta_rad, options_.max_range_m);
  // Draw noise for every ray, so the noise of one ray never depends on another's outcome.
  const double noisy = hit.range_m + range_noise_.gaussian(options_.range_noise_std_m);
  const bool dropped = dropout_noise_.bernoulli(options_.dropout_probability);
  if (hit.hit && !dropped && noisy >= options_.min_range_m && noisy <= options_.max_range_m) {
    r.range_m = noisy;
    r.intensity = options_.return_intensity;
  }
  return r;
}

void LidarModel::sweep(TimestampUs t0_us, const Pose2& pose0, TimestampUs t1_us, const Pose2& pose1,
                       std::vector<LidarScan>& completed, std::vector<std::pair<int, LidarRay>>* taken) {
  const double span_us = static_cast<double>(t1_us - t0_us);
  for (TimestampUs t = ray_time_us(next_ray_); t < t1_us; t = ray_time_us(next_ray_)) {
    const double fraction = span_us > 0.0 ? static_cast<double>(t - t0_us) / span_us : 0.0;
    const Pose2 pose = interpolate(pose0, pose1, fraction);
    if (current_.rays.empty()) current_.utime = t;
    current_.rays.push_back(take_ray(next_ray_, pose));
    if (taken) {
      taken->emplace_back(static_cast<int>(next_ray_ % options_.rays_per_scan), current_.rays.back());
    }
    ++next_ray_;
    if (next_ray_ % options_.rays_per_scan == 0) {
      current_.end_utime = t;
      completed.push_back(std::move(current_));
      current_ = LidarScan{};
      current_.rays.reserve(thetas_rad_.size());
    }
  }
}

}  // namespace botlab::sim
