#pragma once
// The simulated robot's fixed dimensions and the physical constants the simulator's parts share
// (private to the sim target; Eigen only, so unit tests can include it without Bullet).

#include <Eigen/Geometry>
#include <cmath>

namespace haptic_exploration::sim::detail {

constexpr double kGravity = 9.81;
constexpr double kDegToRad = M_PI / 180.0;

// Robot geometry [m].
inline const Eigen::Vector3d kTrunkSize(0.30, 0.34, 0.10);
// Thickness, width (r_hist = 0.15), height.
inline const Eigen::Vector3d kPlateSize(0.01, 0.30, 0.08);
constexpr double kPlateMass_kg = 0.05;  // 3D-printed plate and arms
constexpr double kYawLever_m = 0.15;    // traction torque arm for turning

constexpr double kGroundFriction = 0.8;  // Bullet multiplies the two friction coefficients

/// A pose at (x, y, z) turned by `yaw` [rad] about z.
inline Eigen::Isometry3d planarPose(double x, double y, double z, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

/// Heading of T's x axis in the x-y plane [rad].
inline double yawOf(const Eigen::Isometry3d& T) {
  return std::atan2(T.linear()(1, 0), T.linear()(0, 0));
}

}  // namespace haptic_exploration::sim::detail
