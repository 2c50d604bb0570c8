// The haptic bumper: the parallelogram hinge's state from the plate's travel and the servo's
// explicit PD torque, whose value is the sensor reading (see simulator_impl.hpp).

#include <algorithm>
#include <cmath>

#include "simulator_impl.hpp"

namespace haptic_exploration::sim {

using detail::clampAbs;
using detail::kDegToRad;
using detail::kPlateSize;
using detail::toBt;
using detail::toEigen;

void Simulator::Impl::hingeState(double& angle, double& rate) const {
  const btTransform Tt = baseTransform();
  const btVector3 axis_x = Tt.getBasis().getColumn(0);
  const btVector3 nominal = Tt * toBt(nominalBasePlate().translation());
  const double x = (plate->getWorldTransform().getOrigin() - nominal).dot(axis_x);
  // Relative velocity of the plate along x (the trunk's yaw rate moves the nominal point too).
  const btVector3 v_nominal =
      baseLinearVelocity() + baseAngularVelocity().cross(nominal - Tt.getOrigin());
  const double xdot = (plate->getLinearVelocity() - v_nominal).dot(axis_x);
  const double L = params.robot.bumper_arm_length_m;
  const double s = std::max(-1.0, std::min(1.0, -x / L));
  angle = std::asin(s);
  rate = -xdot / (L * std::max(0.2, std::cos(angle)));
}

void Simulator::Impl::applyServo(const btMatrix3x3& R) {
  // Bumper servo: explicit PD torque towards the preset position, limited.
  double angle = 0.0, rate = 0.0;
  hingeState(angle, rate);
  const double servo =
      clampAbs(-params.bumper_kp_Nm_per_rad * angle - params.bumper_kd_Nms_per_rad * rate,
               params.bumper_torque_limit_Nm);
  // The servo torque reaches the plate through the arm as a force along x:
  // F = tau / (L cos theta) (virtual work, dx = L cos theta dtheta).
  const double force_x =
      -servo / (params.robot.bumper_arm_length_m * std::max(0.2, std::cos(angle)));
  const btVector3 axis_x = R.getColumn(0);
  double stop_force = 0.0;
  if (hexapod) {
    // The slider of the multibody model has no limits: the hinge's mechanical stop as a stiff
    // one-sided spring-damper (the fast model's 6-DoF joint has real limits).
    const double stop = params.bumper_max_deflection_deg * kDegToRad;
    const double x = -params.robot.bumper_arm_length_m * std::sin(angle);
    const double x_stop = params.robot.bumper_arm_length_m * std::sin(stop);
    if (std::abs(x) > x_stop) {
      const double xdot = -rate * params.robot.bumper_arm_length_m * std::cos(angle);
      stop_force = -(x - std::copysign(x_stop, x)) * 5000.0 - 20.0 * xdot;
    }
  }
  plate->applyCentralForce(axis_x * (force_x + stop_force));
  applyBaseForce(-axis_x * (force_x + stop_force));
  servo_torque_Nm = -servo;
}

Eigen::Isometry3d Simulator::Impl::basePlateNow() const {
  return worldBase().inverse() * toEigen(plate->getWorldTransform());
}

Eigen::Isometry3d Simulator::Impl::baseBumperNow() const {
  Eigen::Isometry3d T = basePlateNow();
  T.translate(Eigen::Vector3d(0.5 * kPlateSize.x(), 0, 0));
  return T;
}

}  // namespace haptic_exploration::sim
