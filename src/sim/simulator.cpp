// The public Simulator: parameter checks, the step loop with its sample schedule, real-time
// throttling and the accessors. What the world holds and how each part behaves is described in
// simulator_impl.hpp and lives in the files it lists.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "simulator_impl.hpp"

namespace haptic_exploration::sim {

using detail::clampAbs;
using detail::kDegToRad;
using detail::kPlateSize;
using detail::kTrunkSize;
using detail::toEigen;
using world::ObjectKind;
using world::WorldDescription;

RobotModel robotModelFromString(const std::string& name) {
  if (name == "fast") return RobotModel::kFast;
  if (name == "multibody") return RobotModel::kMultibody;
  throw std::invalid_argument("robot_model must be 'fast' or 'multibody', got '" + name + "'");
}

namespace {

// What the simulated body needs of a robot description beyond its own validity: a plate that
// faces forward, ahead of the trunk and above the floor, on a trunk that stands on its legs.
std::string validateSimulatedRobot(const RobotDescription& robot) {
  if (std::string m = robot.validate(); !m.empty()) return "robot/" + m;
  const MountPose& b = robot.bumper_mount;
  if (b.roll_rad != 0.0 || b.pitch_rad != 0.0 || b.yaw_rad != 0.0) {
    return "robot/bumper_mount: the simulated plate faces forward: its angles must be 0";
  }
  if (!(robot.base_height_m > kTrunkSize.z() / 2 && robot.base_height_m < 0.5)) {
    return "robot/base_height_m must be in (0.05, 0.5) for the simulated trunk";
  }
  if (!(b.x_m - kPlateSize.x() > 0.5 * kTrunkSize.x())) {
    return "robot/bumper_mount/x_m must put the plate ahead of the trunk's front face (> 0.16 m)";
  }
  if (!(robot.base_height_m + b.z_m - 0.5 * kPlateSize.z() > 0.0)) {
    return "robot/bumper_mount/z_m puts the plate into the floor";
  }
  return {};
}

}  // namespace

std::string SimulatorParams::validate() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!positive(physics_step_s) || physics_step_s > 0.02) {
    return "physics_step_s must be in (0, 0.02]";
  }
  if (!positive(bumper_rate_Hz)) return "bumper_rate_Hz must be > 0";
  if (bumper_rate_Hz * physics_step_s > 1.0 + 1e-9) {
    return "bumper_rate_Hz must not exceed 1 / physics_step_s";
  }
  if (!positive(odometry_rate_Hz)) return "odometry_rate_Hz must be > 0";
  if (odometry_rate_Hz * physics_step_s > 1.0 + 1e-9) {
    return "odometry_rate_Hz must not exceed 1 / physics_step_s";
  }
  if (!non_negative(real_time_factor)) return "real_time_factor must be >= 0";
  if (!non_negative(bumper_torque_noise_Nm)) return "bumper_torque_noise_Nm must be >= 0";
  if (!std::isfinite(odom_scale_drift) || std::abs(odom_scale_drift) >= 0.5) {
    return "odom_scale_drift must be in (-0.5, 0.5)";
  }
  if (!std::isfinite(odom_yaw_drift_rad_per_m)) return "odom_yaw_drift_rad_per_m must be finite";
  if (!non_negative(odom_noise_m)) return "odom_noise_m must be >= 0";
  if (!positive(robot_mass_kg)) return "robot_mass_kg must be > 0";
  if (!positive(traction_coefficient)) return "traction_coefficient must be > 0";
  if (!positive(velocity_time_constant_s)) return "velocity_time_constant_s must be > 0";
  if (!positive(max_speed_mps)) return "max_speed_mps must be > 0";
  if (!positive(max_yaw_rate_radps)) return "max_yaw_rate_radps must be > 0";
  if (!positive(gait_cycle_s)) return "gait_cycle_s must be > 0";
  if (!positive(bumper_kp_Nm_per_rad)) return "bumper_kp_Nm_per_rad must be > 0";
  if (!non_negative(bumper_kd_Nms_per_rad)) return "bumper_kd_Nms_per_rad must be >= 0";
  if (!positive(bumper_torque_limit_Nm)) return "bumper_torque_limit_Nm must be > 0";
  if (!(bumper_max_deflection_deg > 0.0 && bumper_max_deflection_deg < 60.0)) {
    return "bumper_max_deflection_deg must be in (0, 60)";
  }
  return validateSimulatedRobot(robot);
}

Simulator::Impl::Impl(const WorldDescription& w, const SimulatorParams& p)
    : world(w), params(p), rng(p.seed) {}

Simulator::Impl::~Impl() {
  if (!dynamics) return;
  for (auto& c : constraints) dynamics->removeConstraint(c.get());
  if (plate_slider) soft_mb_world->removeMultiBodyConstraint(plate_slider.get());
  for (auto& cloth : cloths) {
    removeSoftBody(cloth.body);
    delete cloth.body;
  }
  hexapod.reset();
  for (auto& b : bodies) dynamics->removeRigidBody(b.get());
  for (auto& b : bodies) delete b->getMotionState();
}

btSoftBodyWorldInfo& Simulator::Impl::softInfo() {
  return soft_mb_world ? soft_mb_world->getWorldInfo() : soft_rigid_world->getWorldInfo();
}

void Simulator::Impl::addSoftBody(btSoftBody* sb, int group, int mask) {
  if (soft_mb_world) {
    soft_mb_world->addSoftBody(sb, group, mask);
  } else {
    soft_rigid_world->addSoftBody(sb, group, mask);
  }
}

void Simulator::Impl::removeSoftBody(btSoftBody* sb) {
  if (soft_mb_world) {
    soft_mb_world->removeSoftBody(sb);
  } else {
    soft_rigid_world->removeSoftBody(sb);
  }
}

btTransform Simulator::Impl::baseTransform() const {
  return hexapod ? hexapod->baseTransform() : trunk->getWorldTransform();
}

btVector3 Simulator::Impl::baseLinearVelocity() const {
  return hexapod ? hexapod->baseVelocity() : trunk->getLinearVelocity();
}

btVector3 Simulator::Impl::baseAngularVelocity() const {
  return hexapod ? hexapod->baseOmega() : trunk->getAngularVelocity();
}

void Simulator::Impl::applyBaseForce(const btVector3& f) {
  if (hexapod) {
    hexapod->body()->addBaseForce(f);
  } else {
    trunk->applyCentralForce(f);
  }
}

void Simulator::Impl::robotBounds(btVector3& lo, btVector3& hi) const {
  lo.setValue(BT_LARGE_FLOAT, BT_LARGE_FLOAT, BT_LARGE_FLOAT);
  hi = -lo;
  for (const btCollisionObject* part : robot_colliders) {
    btVector3 part_lo, part_hi;
    part->getCollisionShape()->getAabb(part->getWorldTransform(), part_lo, part_hi);
    lo.setMin(part_lo);
    hi.setMax(part_hi);
  }
}

void Simulator::Impl::step() {
  if ((step_index & 7) == 0) {
    updateClothSleep();
    updateStalkParking();
  }
  applyControl();
  dynamics->stepSimulation(static_cast<btScalar>(dt()), 0, static_cast<btScalar>(dt()));
  ++step_index;
  gait_phase = std::fmod(gait_phase + dt() * gaitRate() / params.gait_cycle_s, 1.0);
  if (step_index >= next_bumper_step) {
    sampleBumper();
    ++bumper_samples_taken;
    next_bumper_step =
        static_cast<long long>(std::ceil(bumper_samples_taken * bumper_period_steps - 1e-9));
  }
  if (step_index >= next_odom_step) {
    sampleOdometry();
    ++odom_samples_taken;
    next_odom_step =
        static_cast<long long>(std::ceil(odom_samples_taken * odom_period_steps - 1e-9));
  }
}

void Simulator::Impl::throttle() {
  if (params.real_time_factor <= 0.0) return;
  const auto now = std::chrono::steady_clock::now();
  if (!wall_started) {
    wall_started = true;
    wall_start = now;
    sim_time_at_wall_start = time();
    return;
  }
  const double target_wall_s = (time() - sim_time_at_wall_start) / params.real_time_factor;
  const auto target = wall_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                       std::chrono::duration<double>(target_wall_s));
  if (target > now) std::this_thread::sleep_until(target);
}

// ---- public API
// --------------------------------------------------------------------------------------------------

Simulator::Simulator(const WorldDescription& world, SimulatorParams params) {
  const std::string error = params.validate();
  if (!error.empty()) throw std::invalid_argument("SimulatorParams: " + error);
  if (!(world.ground_size_m > 0.0)) {
    throw std::invalid_argument("WorldDescription: ground_size_m must be > 0");
  }
  for (const auto& o : world.objects) {
    if (!o.size_m.allFinite() || !o.position_m.allFinite()) {
      throw std::invalid_argument("WorldDescription: object '" + o.name +
                                  "' has non-finite pose/size");
    }
    if (o.kind == ObjectKind::kCloth && !(o.mass_kg > 0.0)) {
      throw std::invalid_argument("WorldDescription: cloth '" + o.name + "' needs mass_kg > 0");
    }
    if (o.kind == ObjectKind::kStalks && !(o.push_force_N > 0.0)) {
      throw std::invalid_argument("WorldDescription: stalks '" + o.name +
                                  "' need push_force_N > 0");
    }
  }
  impl_ = std::make_unique<Impl>(world, params);
  impl_->bumper_period_steps = 1.0 / (params.bumper_rate_Hz * params.physics_step_s);
  impl_->odom_period_steps = 1.0 / (params.odometry_rate_Hz * params.physics_step_s);
  impl_->next_bumper_step = static_cast<long long>(std::ceil(impl_->bumper_period_steps - 1e-9));
  impl_->next_odom_step = static_cast<long long>(std::ceil(impl_->odom_period_steps - 1e-9));
  impl_->bumper_samples_taken = 1;
  impl_->odom_samples_taken = 1;
  impl_->build();
}

Simulator::~Simulator() = default;

void Simulator::setCommand(const BaseVelocity& command) {
  if (!std::isfinite(command.vx_mps) || !std::isfinite(command.vy_mps) ||
      !std::isfinite(command.yaw_rate_rps)) {
    throw std::invalid_argument("Simulator::setCommand: non-finite velocity");
  }
  BaseVelocity c = command;
  const double speed = std::hypot(c.vx_mps, c.vy_mps);
  if (speed > impl_->params.max_speed_mps) {
    c.vx_mps *= impl_->params.max_speed_mps / speed;
    c.vy_mps *= impl_->params.max_speed_mps / speed;
  }
  c.yaw_rate_rps = clampAbs(c.yaw_rate_rps, impl_->params.max_yaw_rate_radps);
  impl_->command = c;
}

const BaseVelocity& Simulator::command() const { return impl_->command; }

void Simulator::advance(double duration_s) {
  if (!(duration_s >= 0.0) || !std::isfinite(duration_s)) {
    throw std::invalid_argument("Simulator::advance: duration_s must be finite and >= 0");
  }
  const long long steps = std::llround(duration_s / impl_->dt());
  for (long long i = 0; i < steps; ++i) impl_->step();
  impl_->throttle();
}

double Simulator::time() const { return impl_->time(); }

std::vector<BumperSample> Simulator::takeBumperSamples() {
  std::vector<BumperSample> out(impl_->bumper_queue.begin(), impl_->bumper_queue.end());
  impl_->bumper_queue.clear();
  return out;
}

std::vector<OdometrySample> Simulator::takeOdometrySamples() {
  std::vector<OdometrySample> out(impl_->odom_queue.begin(), impl_->odom_queue.end());
  impl_->odom_queue.clear();
  return out;
}

std::size_t Simulator::droppedSamples() const { return impl_->dropped_samples; }

Eigen::Isometry3d Simulator::T_world_base() const { return impl_->worldBase(); }
Eigen::Isometry3d Simulator::T_world_odom() const { return impl_->T_world_odom; }
Eigen::Isometry3d Simulator::T_odom_base() const { return impl_->T_odom_base_est; }

Eigen::Isometry3d Simulator::T_base_camera_optical() const {
  return impl_->params.robot.T_base_camera_link() * T_camera_link_optical();
}

Eigen::Isometry3d Simulator::T_base_bumper() const { return impl_->baseBumperNow(); }
Eigen::Isometry3d Simulator::cameraPose() const { return T_world_base() * T_base_camera_optical(); }
double Simulator::bumperTorqueNow() const { return impl_->servo_torque_Nm; }

double Simulator::bumperDeflectionRad() const {
  double angle = 0.0, rate = 0.0;
  impl_->hingeState(angle, rate);
  return angle;
}

Eigen::Vector3d Simulator::baseVelocityWorld() const {
  return toEigen(impl_->baseLinearVelocity());
}

const WorldDescription& Simulator::world() const { return impl_->world; }
const SimulatorParams& Simulator::params() const { return impl_->params; }

}  // namespace haptic_exploration::sim
