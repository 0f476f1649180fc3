// Every part of the stack takes the robot's body from RobotModel (botlab/common/robot_model.hpp);
// the firmware, in C, keeps its own constants. This test checks that they all agree.
#include "botlab/common/robot_model.hpp"

#include <gtest/gtest.h>

#include "botlab/explore/explorer.hpp"
#include "botlab/nodes/goal_planner_node.hpp"
#include "botlab/planning/astar.hpp"
#include "botlab/viewer/renderer.hpp"
#include "mbot_core/params.h"
#include "sim/lib/firmware_sil.hpp"
#include "sim/lib/robot_body.hpp"

namespace botlab {
namespace {

TEST(RobotModel, ThePlanningRadiusIsTheFootprintPlusTheClearance) {
  EXPECT_DOUBLE_EQ(kMbotClassic.planning_radius_m(), 0.17);
  EXPECT_GT(kMbotClassic.footprint_radius_m, 0.0);
  EXPECT_GT(kMbotClassic.clearance_m, 0.0);
}

TEST(RobotModel, ThePlannersPlanWithIt) {
  EXPECT_EQ(planning::AstarOptions{}.robot_radius_m, kMbotClassic.footprint_radius_m);  // BotLab's harness
  EXPECT_EQ(explore::default_explorer_planner().robot_radius_m, kMbotClassic.planning_radius_m());
  EXPECT_EQ(explore::ExplorerOptions{}.planner.robot_radius_m, kMbotClassic.planning_radius_m());
  EXPECT_EQ(GoalPlannerNodeOptions{}.astar.robot_radius_m, kMbotClassic.planning_radius_m());
}

TEST(RobotModel, TheViewerDrawsIt) {
  EXPECT_EQ(viewer::RenderOptions{}.robot_radius_m, kMbotClassic.footprint_radius_m);
}

TEST(RobotModel, TheSimulatorCollidesWithItAndItsNominalWheelsAreTheFirmwares) {
  EXPECT_EQ(sim::RobotOptions{}.footprint_radius_m, kMbotClassic.footprint_radius_m);
  EXPECT_FLOAT_EQ(static_cast<float>(sim::kNominalWheelRadiusM), static_cast<float>(kMbotClassic.wheel_radius_m));
  EXPECT_FLOAT_EQ(static_cast<float>(sim::kNominalTrackWidthM), static_cast<float>(kMbotClassic.track_width_m));
}

TEST(RobotModel, TheFirmwaresConstantsAndDefaultsAgree) {
  EXPECT_FLOAT_EQ(MBOT_CLASSIC_WHEEL_RADIUS_M, static_cast<float>(kMbotClassic.wheel_radius_m));
  EXPECT_FLOAT_EQ(MBOT_CLASSIC_WHEEL_BASE_M, static_cast<float>(kMbotClassic.track_width_m));
  const sim::FirmwareOptions firmware;
  EXPECT_FLOAT_EQ(firmware.drive.wheel_base_m, static_cast<float>(kMbotClassic.track_width_m));
  EXPECT_FLOAT_EQ(firmware.drive.left_encoder.wheel_radius_m, static_cast<float>(kMbotClassic.wheel_radius_m));
  EXPECT_FLOAT_EQ(firmware.drive.right_encoder.wheel_radius_m, static_cast<float>(kMbotClassic.wheel_radius_m));
}

}  // namespace
}  // namespace botlab
