#pragma once
// The simulated sensors' error models: the T265's drifting dead reckoning and the bumper servo's
// torque noise (private to the sim target; no Bullet, so unit tests can include it).
//
// Both draw from the simulator's one generator and one unit normal distribution, in the order the
// samples are taken, so a seed gives the same readings whichever sensor asks first.

#include <Eigen/Geometry>
#include <random>

#include "haptic_exploration/sim/simulator.hpp"

namespace haptic_exploration::sim::detail {

/// The true planar increment `delta_true` (the base pose at this sample in the base frame of the
/// previous one) as the odometry measures it: its x-y translation scaled by 1 + odom_scale_drift,
/// plus Gaussian noise of odom_noise_m on x and then y (no draw when it is 0), and its yaw plus
/// odom_yaw_drift_rad_per_m per metre travelled. Height, roll and pitch are dropped.
Eigen::Isometry3d measuredOdometryIncrement(const Eigen::Isometry3d& delta_true,
                                            const SimulatorParams& params, std::mt19937& rng,
                                            std::normal_distribution<double>& unit_normal);

/// T_odom_base * delta with the result's rotation reduced to its yaw (dead reckoning stays
/// planar however rounding accumulates).
Eigen::Isometry3d composePlanar(const Eigen::Isometry3d& T_odom_base,
                                const Eigen::Isometry3d& delta);

/// A servo torque reading: `torque_Nm` plus Gaussian noise of bumper_torque_noise_Nm (one draw
/// per reading, also when the noise is 0).
double measuredBumperTorque(double torque_Nm, const SimulatorParams& params, std::mt19937& rng,
                            std::normal_distribution<double>& unit_normal);

}  // namespace haptic_exploration::sim::detail
