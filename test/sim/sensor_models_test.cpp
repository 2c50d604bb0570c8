// The simulated sensors' error models (src/sim/sensor_models.hpp): odometry scale and yaw drift,
// its random walk, the planar dead reckoning and the bumper torque noise, with hand-computed
// values.

#include "sensor_models.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace hs = haptic_exploration::sim;
namespace hd = haptic_exploration::sim::detail;

namespace {

Eigen::Isometry3d pose(double x, double y, double z, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

double yaw(const Eigen::Isometry3d& T) { return std::atan2(T.linear()(1, 0), T.linear()(0, 0)); }

}  // namespace

TEST(OdometryModel, WithoutDriftTheIncrementIsThePlanarTruth) {
  hs::SimulatorParams p;
  std::mt19937 rng(42);
  std::normal_distribution<double> n(0.0, 1.0);
  // Height is dropped (the T265's pose is planar here), x, y and yaw kept.
  const Eigen::Isometry3d d = hd::measuredOdometryIncrement(pose(0.3, -0.4, 0.2, 0.25), p, rng, n);
  EXPECT_NEAR(d.translation().x(), 0.3, 1e-12);
  EXPECT_NEAR(d.translation().y(), -0.4, 1e-12);
  EXPECT_EQ(d.translation().z(), 0.0);
  EXPECT_NEAR(yaw(d), 0.25, 1e-12);
}

TEST(OdometryModel, ScaleDriftStretchesAndYawDriftGrowsPerMetre) {
  hs::SimulatorParams p;
  p.odom_scale_drift = 0.02;
  p.odom_yaw_drift_rad_per_m = 0.01;
  std::mt19937 rng(42);
  std::normal_distribution<double> n(0.0, 1.0);
  // 0.3 m forward, 0.4 m left: 0.5 m travelled -> 0.51 m measured, 0.005 rad of extra yaw.
  const Eigen::Isometry3d d = hd::measuredOdometryIncrement(pose(0.3, 0.4, 0.0, 0.1), p, rng, n);
  EXPECT_NEAR(d.translation().x(), 0.306, 1e-12);
  EXPECT_NEAR(d.translation().y(), 0.408, 1e-12);
  EXPECT_NEAR(yaw(d), 0.105, 1e-12);
}

TEST(OdometryModel, RandomWalkDrawsTwoNormalsOnlyWhenConfigured) {
  hs::SimulatorParams quiet;
  hs::SimulatorParams noisy;
  noisy.odom_noise_m = 0.001;
  std::mt19937 rng(7), reference(7);
  std::normal_distribution<double> n(0.0, 1.0), reference_n(0.0, 1.0);
  hd::measuredOdometryIncrement(pose(1.0, 0.0, 0.0, 0.0), quiet, rng, n);
  EXPECT_EQ(rng, reference);  // no draw without noise
  const Eigen::Isometry3d d =
      hd::measuredOdometryIncrement(pose(1.0, 0.0, 0.0, 0.0), noisy, rng, n);
  const double nx = reference_n(reference), ny = reference_n(reference);
  EXPECT_NEAR(d.translation().x(), 1.0 + 0.001 * nx, 1e-15);
  EXPECT_NEAR(d.translation().y(), 0.001 * ny, 1e-15);
}

TEST(OdometryModel, DeadReckoningComposesIncrementsInTheBaseFrameAndStaysPlanar) {
  // Facing +y at (1, 0), a 0.5 m step forward ends at (1, 0.5); a quarter turn then faces -x.
  Eigen::Isometry3d T = pose(1.0, 0.0, 0.0, M_PI / 2);
  T = hd::composePlanar(T, pose(0.5, 0.0, 0.0, 0.0));
  EXPECT_NEAR(T.translation().x(), 1.0, 1e-12);
  EXPECT_NEAR(T.translation().y(), 0.5, 1e-12);
  T = hd::composePlanar(T, pose(0.0, 0.0, 0.0, M_PI / 2));
  EXPECT_NEAR(yaw(T), M_PI, 1e-12);
  // A rotation with roll in it is reduced to its yaw.
  Eigen::Isometry3d tilted = Eigen::Isometry3d::Identity();
  tilted.linear() = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()))
                        .toRotationMatrix();
  const Eigen::Isometry3d flat = hd::composePlanar(Eigen::Isometry3d::Identity(), tilted);
  EXPECT_NEAR(yaw(flat), 0.3, 1e-12);
  EXPECT_NEAR(flat.linear()(2, 2), 1.0, 1e-12);
}

TEST(BumperTorqueModel, AddsOneNormalDrawScaledByTheConfiguredNoise) {
  hs::SimulatorParams p;
  p.bumper_torque_noise_Nm = 0.005;
  std::mt19937 rng(3), reference(3);
  std::normal_distribution<double> n(0.0, 1.0), reference_n(0.0, 1.0);
  const double reading = hd::measuredBumperTorque(0.34, p, rng, n);
  EXPECT_NEAR(reading, 0.34 + 0.005 * reference_n(reference), 1e-15);
  p.bumper_torque_noise_Nm = 0.0;
  EXPECT_EQ(hd::measuredBumperTorque(0.34, p, rng, n), 0.34);
}
