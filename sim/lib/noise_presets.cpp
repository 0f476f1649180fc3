#include "sim/lib/noise_presets.hpp"

namespace botlab::sim {

std::optional<NoisePreset> parse_noise_preset(std::string_view name) {
  if (name == "ideal") return NoisePreset::kIdeal;
  if (name == "realistic") return NoisePreset::kRealistic;
  return std::nullopt;
}

const char* to_string(NoisePreset preset) { return preset == NoisePreset::kIdeal ? "ideal" : "realistic"; }

void apply_noise_preset(NoisePreset preset, SimOptions& o) {
  // Realistic is what the options structs hold by default.
  const SimOptions realistic;
  if (preset == NoisePreset::kRealistic) {
    o.robot.left_wheel_radius_m = realistic.robot.left_wheel_radius_m;
    o.robot.right_wheel_radius_m = realistic.robot.right_wheel_radius_m;
    o.robot.track_width_m = realistic.robot.track_width_m;
    o.slip.noise_std = realistic.slip.noise_std;
    o.slip.noise_std_per_mps2 = realistic.slip.noise_std_per_mps2;
    o.slip.noise_std_per_radps = realistic.slip.noise_std_per_radps;
    o.motors.noise_fraction = realistic.motors.noise_fraction;
    o.imu.gyro_noise_density_radps_per_sqrthz = realistic.imu.gyro_noise_density_radps_per_sqrthz;
    o.imu.gyro_bias_radps = realistic.imu.gyro_bias_radps;
    o.imu.gyro_bias_std_radps = realistic.imu.gyro_bias_std_radps;
    o.lidar.range_noise_std_m = realistic.lidar.range_noise_std_m;
    o.lidar.dropout_probability = realistic.lidar.dropout_probability;
    return;
  }
  o.robot.left_wheel_radius_m = kNominalWheelRadiusM;
  o.robot.right_wheel_radius_m = kNominalWheelRadiusM;
  o.robot.track_width_m = kNominalTrackWidthM;
  o.slip.noise_std = 0.0;
  o.slip.noise_std_per_mps2 = 0.0;
  o.slip.noise_std_per_radps = 0.0;
  o.motors.noise_fraction = 0.0;
  o.imu.gyro_noise_density_radps_per_sqrthz = 0.0;
  o.imu.gyro_bias_radps = 0.0;
  o.imu.gyro_bias_std_radps = 0.0;
  o.lidar.range_noise_std_m = 0.0;
  o.lidar.dropout_probability = 0.0;
}

}  // namespace botlab::sim
