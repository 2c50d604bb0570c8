// The gait: the reference velocity follows the command with bounded acceleration; the fast model
// drives its trunk towards it with a traction-limited tracking force, the multibody model walks
// its legs.

#include <algorithm>
#include <cmath>

#include "simulator_impl.hpp"

namespace haptic_exploration::sim {

using detail::clampAbs;
using detail::kGravity;
using detail::kYawLever_m;

namespace {

constexpr double kMaxAccel_mps2 = 1.5;  // reference velocity slew rate
constexpr double kMaxYawAccel_rps2 = 6.0;

double slew(double current, double target, double max_step) {
  return current + clampAbs(target - current, max_step);
}

}  // namespace

void Simulator::Impl::applyControl() {
  const double h = dt();
  // Reference velocity: the command with bounded acceleration (in base_link).
  ref_vx = slew(ref_vx, command.vx_mps, kMaxAccel_mps2 * h);
  ref_vy = slew(ref_vy, command.vy_mps, kMaxAccel_mps2 * h);
  ref_yaw_rate = slew(ref_yaw_rate, command.yaw_rate_rps, kMaxYawAccel_rps2 * h);

  const btMatrix3x3 R = baseTransform().getBasis();
  if (hexapod) {
    hexapod->control(ref_vx, ref_vy, ref_yaw_rate, h);
  } else {
    applyTraction(R, h);
  }
  applyServo(R);
}

void Simulator::Impl::applyTraction(const btMatrix3x3& R, double h) {
  const btVector3 v_ref_world = R * btVector3(ref_vx, ref_vy, 0);
  btVector3 v = trunk->getLinearVelocity();
  v.setZ(0);
  // The stance legs are position controlled: the body is pulled towards where the gait
  // reference has carried it (spring-damper on the tracking error) with at most the Coulomb
  // traction mu * m * g the feet can develop. Beyond it the feet slip: the error is clipped,
  // so a stalled robot keeps pushing at the traction limit whatever speed it was commanded.
  const double m = totalMass();
  const double traction = params.traction_coefficient * m * kGravity;
  const double wn = 2.0 / params.velocity_time_constant_s;  // critically damped, settles ~tau
  const double k_pos = m * wn * wn;
  const double k_vel = 2.0 * m * wn;
  track_error_m += (v_ref_world - v) * h;
  track_error_m.setZ(0);
  if (k_pos * track_error_m.length() > traction) {
    track_error_m *= traction / (k_pos * track_error_m.length());
  }
  btVector3 force = track_error_m * k_pos + (v_ref_world - v) * k_vel;
  const double norm = force.length();
  if (norm > traction) force *= traction / norm;
  trunk->applyCentralForce(force);

  const double izz =
      1.0 / std::max(1e-9, static_cast<double>(trunk->getInvInertiaTensorWorld()[2][2]));
  const double wz = trunk->getAngularVelocity().z();
  const double yaw_traction = traction * kYawLever_m;
  track_error_yaw += (ref_yaw_rate - wz) * h;
  track_error_yaw = clampAbs(track_error_yaw, yaw_traction / (izz * wn * wn));
  const double torque = clampAbs(
      izz * wn * wn * track_error_yaw + 2.0 * izz * wn * (ref_yaw_rate - wz), yaw_traction);
  trunk->applyTorque(btVector3(0, 0, torque));
}

double Simulator::Impl::gaitRate() const {
  const double speed = std::hypot(ref_vx, ref_vy) + std::abs(ref_yaw_rate) * kYawLever_m;
  return std::min(1.0, speed / std::max(1e-6, 0.5 * params.max_speed_mps));
}

}  // namespace haptic_exploration::sim
