#include "haptic_exploration/planning/path_follower.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace haptic_exploration {
namespace {

std::vector<Eigen::Vector2d> straightPath() {
  return {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), Eigen::Vector2d(2, 0)};
}

TEST(PathFollower, WalksStraightAtTheSpeedLimitWhenAligned) {
  PathFollower f;
  f.setPath(straightPath());
  const VelocityCommand cmd = f.compute(Eigen::Vector3d(0.0, 0.0, 0.0));
  EXPECT_EQ(f.status(), PathFollower::Status::kWalking);
  EXPECT_DOUBLE_EQ(cmd.vx_mps, f.params().max_linear_mps);
  EXPECT_DOUBLE_EQ(cmd.yaw_rate_rps, 0.0);
  EXPECT_DOUBLE_EQ(cmd.vy_mps, 0.0);
  EXPECT_NEAR(f.carrot().x(), 0.3, 1e-12);
}

TEST(PathFollower, TurnsInPlaceWhenTheHeadingErrorIsLarge) {
  PathFollower f;
  f.setPath(straightPath());
  const VelocityCommand cmd = f.compute(Eigen::Vector3d(0.0, 0.0, M_PI / 2));  // facing +y
  EXPECT_EQ(f.status(), PathFollower::Status::kTurning);
  EXPECT_DOUBLE_EQ(cmd.vx_mps, 0.0);
  EXPECT_DOUBLE_EQ(cmd.yaw_rate_rps, -f.params().max_angular_radps);  // clockwise, saturated
}

TEST(PathFollower, SmallHeadingErrorSteersWhileWalking) {
  PathFollower f;
  f.setPath(straightPath());
  const VelocityCommand cmd = f.compute(Eigen::Vector3d(0.0, 0.0, -0.2));
  EXPECT_EQ(f.status(), PathFollower::Status::kWalking);
  EXPECT_NEAR(cmd.yaw_rate_rps, 1.5 * 0.2, 1e-12);
  EXPECT_NEAR(cmd.vx_mps, 0.1 * std::cos(0.2), 1e-12);
}

TEST(PathFollower, SlowsDownNearTheGoalAndStopsWithinTolerance) {
  PathFollower f;
  f.setPath(straightPath());
  const VelocityCommand near = f.compute(Eigen::Vector3d(1.85, 0.0, 0.0));
  EXPECT_NEAR(near.vx_mps, 0.1 * 0.15 / 0.3, 1e-12);
  EXPECT_FALSE(f.done());
  const VelocityCommand stop = f.compute(Eigen::Vector3d(1.95, 0.0, 0.0));
  EXPECT_TRUE(f.done());
  EXPECT_EQ(f.status(), PathFollower::Status::kReached);
  EXPECT_DOUBLE_EQ(stop.vx_mps, 0.0);
  EXPECT_DOUBLE_EQ(stop.yaw_rate_rps, 0.0);
}

TEST(PathFollower, ProgressNeverJumpsBackAlongTheCarrot) {
  // U-turn path: at the bottom of the U the robot must follow towards the first leg's end, then
  // the second leg, not the nearest point of the second leg early on.
  PathFollower f;
  f.setPath({Eigen::Vector2d(0, 0), Eigen::Vector2d(3, 0), Eigen::Vector2d(3, 0.2),
             Eigen::Vector2d(0, 0.2)});
  f.compute(Eigen::Vector3d(0.5, 0.1, 0.0));
  EXPECT_GT(f.carrot().x(), 0.5);
  EXPECT_NEAR(f.carrot().y(), 0.0, 1e-12);
}

TEST(PathFollower, NanPoseStopsAndEmptyPathIsDone) {
  PathFollower f;
  EXPECT_TRUE(f.done());
  EXPECT_DOUBLE_EQ(f.compute(Eigen::Vector3d(0, 0, 0)).vx_mps, 0.0);
  EXPECT_EQ(f.status(), PathFollower::Status::kIdle);
  f.setPath(straightPath());
  const VelocityCommand cmd = f.compute(Eigen::Vector3d(std::nan(""), 0.0, 0.0));
  EXPECT_EQ(f.status(), PathFollower::Status::kInvalidPose);
  EXPECT_DOUBLE_EQ(cmd.vx_mps, 0.0);
  EXPECT_FALSE(f.done());
  f.compute(Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(f.status(), PathFollower::Status::kWalking);
  EXPECT_THROW(f.setPath({Eigen::Vector2d(std::nan(""), 0)}), std::invalid_argument);
  EXPECT_STREQ(toString(PathFollower::Status::kInvalidPose), "invalid_pose");
}

TEST(PathFollowerParams, ValidationNamesTheField) {
  PathFollowerParams p;
  p.max_linear_mps = 0.0;
  EXPECT_NE(p.validate().find("max_linear_mps"), std::string::npos);
  EXPECT_THROW(PathFollower{p}, std::invalid_argument);
  p = PathFollowerParams{};
  p.turn_in_place_threshold_rad = 4.0;
  EXPECT_NE(p.validate().find("turn_in_place_threshold_rad"), std::string::npos);
}

}  // namespace
}  // namespace haptic_exploration
