#pragma once
// Bounds a robot-frame velocity command in magnitude and in rate of change.
namespace botlab {

struct VelocityCommand {
  double v_mps = 0.0;    // forward [m/s]
  double w_radps = 0.0;  // counter-clockwise turn rate [rad/s]
};

struct VelocityLimits {
  double max_v_mps = 0.4;                 // |v| bound; the MBot Classic tops out near 0.8 m/s
  double max_w_radps = 2.0;               // |w| bound
  double max_accel_mps2 = 1.0;            // |dv/dt| bound
  double max_angular_accel_radps2 = 6.0;  // |dw/dt| bound

  void check() const;  // throws std::invalid_argument naming the first limit not positive and finite
};

class VelocityLimiter {
 public:
  explicit VelocityLimiter(VelocityLimits limits);
  // The command closest to `desired` within the limits, moving from the previous output by at
  // most accel * dt. A non-finite desired command or dt <= 0 holds the previous output.
  VelocityCommand apply(VelocityCommand desired, double dt_s);
  void reset(VelocityCommand to = {}) { last_ = to; }
  VelocityCommand last() const { return last_; }

 private:
  VelocityLimits limits_;
  VelocityCommand last_;
};

}  // namespace botlab
