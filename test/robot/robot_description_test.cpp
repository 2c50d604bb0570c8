#include "haptic_exploration/robot/robot_description.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace he = haptic_exploration;

namespace {
constexpr double kPi = 3.14159265358979323846;
}

TEST(MountPose, RollPitchYawComposeAsStaticTransformPublisher) {
  he::MountPose m;
  m.x_m = 1.0;
  m.yaw_rad = kPi / 2;
  m.pitch_rad = kPi / 2;
  // R = Rz(90) Ry(90): the child's x (Ry turns it to -z) stays -z under Rz.
  const Eigen::Isometry3d T = m.transform();
  EXPECT_TRUE((T.linear() * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
  // The child's y: Ry keeps it, Rz(90) turns it to -x.
  EXPECT_TRUE((T.linear() * Eigen::Vector3d::UnitY()).isApprox(-Eigen::Vector3d::UnitX(), 1e-12));
  EXPECT_TRUE(T.translation().isApprox(Eigen::Vector3d(1, 0, 0)));
}

TEST(RobotDescription, CameraLooksForwardAndFifteenDegreesDown) {
  const he::RobotDescription robot;
  EXPECT_TRUE(robot.validate().empty()) << robot.validate();
  const Eigen::Isometry3d T = robot.T_base_camera_link() * he::T_camera_link_optical();
  // The optical z (viewing direction) in base_link: (cos 15, 0, -sin 15).
  const Eigen::Vector3d view = T.linear() * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(view.x(), std::cos(15.0 * kPi / 180.0), 1e-12);
  EXPECT_NEAR(view.y(), 0.0, 1e-12);
  EXPECT_NEAR(view.z(), -std::sin(15.0 * kPi / 180.0), 1e-12);
  // Optical x (image right) points to the robot's right (-y).
  EXPECT_TRUE((T.linear() * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_NEAR(robot.cameraHeightAboveFloor(), 0.25, 1e-12);
}

TEST(RobotDescription, ParallelogramMovesThePlateBackByArmTimesSine) {
  const he::RobotDescription robot;
  const Eigen::Isometry3d rest = robot.T_base_bumper(0.0);
  EXPECT_TRUE(rest.translation().isApprox(Eigen::Vector3d(0.19, 0.0, -0.03), 1e-12));
  const double angle = 0.2;
  const Eigen::Isometry3d pushed = robot.T_base_bumper(angle);
  EXPECT_NEAR(pushed.translation().x(), 0.19 - 0.165 * std::sin(angle), 1e-12);
  EXPECT_NEAR(pushed.translation().z(), -0.03, 1e-12);
  EXPECT_TRUE(pushed.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-12));
}

TEST(RobotDescription, ValidateNamesTheBadField) {
  he::RobotDescription robot;
  robot.camera_mount.pitch_rad = std::nan("");
  EXPECT_EQ(robot.validate().rfind("camera_mount/pitch_rad", 0), 0u) << robot.validate();
  robot = {};
  robot.camera_mount.z_m = -0.5;
  EXPECT_NE(robot.validate().find("below the floor"), std::string::npos);
  robot = {};
  robot.bumper_frame = "base_link";
  EXPECT_NE(robot.validate().find("must differ"), std::string::npos);
  robot = {};
  robot.camera_frame = "/camera_link";
  EXPECT_EQ(robot.validate().rfind("camera_frame", 0), 0u);
  robot = {};
  robot.bumper_arm_length_m = 0.0;
  EXPECT_EQ(robot.validate().rfind("bumper_arm_length_m", 0), 0u);
  robot = {};
  robot.bumper_mount.x_m = 11.0;
  EXPECT_EQ(robot.validate().rfind("bumper_mount/x_m", 0), 0u);
}
