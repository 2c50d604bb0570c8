// The simulated sensors' readings: odometry with scale and yaw drift and a random walk (T265),
// the bumper servo's torque with Gaussian noise, both at their own rates.

#include "sensor_models.hpp"

#include "simulator_impl.hpp"

namespace haptic_exploration::sim {

using detail::composePlanar;
using detail::measuredBumperTorque;
using detail::measuredOdometryIncrement;
using detail::planarPose;
using detail::toEigen;
using detail::yawOf;

namespace detail {

Eigen::Isometry3d measuredOdometryIncrement(const Eigen::Isometry3d& delta_true,
                                            const SimulatorParams& params, std::mt19937& rng,
                                            std::normal_distribution<double>& unit_normal) {
  Eigen::Vector3d t = delta_true.translation();
  t.z() = 0.0;
  const double dist = t.norm();
  t *= 1.0 + params.odom_scale_drift;
  if (params.odom_noise_m > 0.0) {
    t.x() += params.odom_noise_m * unit_normal(rng);
    t.y() += params.odom_noise_m * unit_normal(rng);
  }
  const double dyaw = yawOf(delta_true) + params.odom_yaw_drift_rad_per_m * dist;
  return planarPose(t.x(), t.y(), 0.0, dyaw);
}

Eigen::Isometry3d composePlanar(const Eigen::Isometry3d& T_odom_base,
                                const Eigen::Isometry3d& delta) {
  Eigen::Isometry3d T = T_odom_base * delta;
  T.linear() = Eigen::AngleAxisd(yawOf(T), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

double measuredBumperTorque(double torque_Nm, const SimulatorParams& params, std::mt19937& rng,
                            std::normal_distribution<double>& unit_normal) {
  return torque_Nm + params.bumper_torque_noise_Nm * unit_normal(rng);
}

}  // namespace detail

void Simulator::Impl::sampleBumper() {
  BumperSample s;
  s.stamp_s = time();
  s.torque_Nm = measuredBumperTorque(servo_torque_Nm, params, rng, unit_normal);
  // Where the stack fuses a reading: bumper_link at its preset angle, as robot_frames publishes
  // it (a push of 2 N deflects the plate by 2 mm).
  s.T_odom_bumper = T_odom_base_est * params.robot.T_base_bumper(0.0);
  queueSample(bumper_queue, s);
}

void Simulator::Impl::sampleOdometry() {
  const Eigen::Isometry3d T_now = worldBase();
  // True planar increment since the previous sample, expressed in the previous base frame.
  const Eigen::Isometry3d delta = T_world_base_at_last_odom.inverse() * T_now;
  T_world_base_at_last_odom = T_now;
  T_odom_base_est =
      composePlanar(T_odom_base_est, measuredOdometryIncrement(delta, params, rng, unit_normal));

  OdometrySample o;
  o.stamp_s = time();
  o.T_odom_base = T_odom_base_est;
  const Eigen::Vector3d v_world = toEigen(baseLinearVelocity());
  o.linear_velocity_base_mps = T_now.linear().transpose() * v_world;
  o.yaw_rate_rps = baseAngularVelocity().z();
  queueSample(odom_queue, o);
}

}  // namespace haptic_exploration::sim
