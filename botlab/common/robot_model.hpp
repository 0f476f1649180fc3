#pragma once
// The robot's body as every part of the stack takes it: the planner's clearance, the explorer's,
// the viewer's markers and click-to-goal, the simulator's collision circle and nominal wheels,
// and the firmware's geometry (mbot_firmware/core/include/mbot_core/params.h, C, so it keeps
// its own constants: tests/unit/common/robot_model_test.cpp checks that they all agree).
namespace botlab {

struct RobotModel {
  // The collision circle around the robot's centre [m] (the MBot Classic's, BotLab's 0.1 m).
  double footprint_radius_m = 0.10;
  // The margin a planner keeps beyond the footprint [m]. Clearance is measured between cell
  // centres and a point of a clear segment lies anywhere in a clear cell, so it can be up to two
  // half-diagonals (0.071 m at 5 cm cells) nearer an obstacle's square than the centre distance:
  // 0.07 m keeps the footprint off every wall square at 5 cm cells.
  double clearance_m = 0.07;
  // The nominal wheels: rolling radius and track width between the contact points [m]
  // (MBOT_CLASSIC_WHEEL_RADIUS_M, MBOT_CLASSIC_WHEEL_BASE_M).
  double wheel_radius_m = 0.04183;
  double track_width_m = 0.15572;

  // The radius a path is planned with: footprint plus clearance [m] (0.17).
  constexpr double planning_radius_m() const { return footprint_radius_m + clearance_m; }
};

// The MBot Classic.
inline constexpr RobotModel kMbotClassic{};

}  // namespace botlab
