// Hexapod of Section 5.1 (Faigl and Cizek 2019): six legs of three servos each, fitting a 40 cm
// square, about 2 kg. The gait is the classic tripod: legs {front left, middle right, rear left}
// and {front right, middle left, rear right} alternate between stance (the foot moves backwards
// in base_link at the body velocity, so the body advances at the commanded speed if the feet do
// not slip) and swing (the foot returns forwards along a raised arc). Joint targets come from an
// analytic 3-DoF IK; the joints are Bullet position motors limited to the servo stall torque.
// Traction is physical here: feet are spheres with Coulomb friction on the ground box.

#include "multibody_hexapod.hpp"

#include <cmath>

namespace haptic_exploration::sim::detail {
namespace {

constexpr double kFootRadius_m = 0.012;
constexpr double kMotorPositionGain = 0.2;  // fraction of the position error closed per step
constexpr double kMotorVelocityGain = 1.0;

btVector3 boxInertia(double mass, const btVector3& size) {
  return btVector3(mass / 12.0 * (size.y() * size.y() + size.z() * size.z()),
                   mass / 12.0 * (size.x() * size.x() + size.z() * size.z()),
                   mass / 12.0 * (size.x() * size.x() + size.y() * size.y()));
}

}  // namespace

MultibodyHexapod::MultibodyHexapod(btMultiBodyDynamicsWorld* world, const btTransform& T_world_base,
                                   const MultibodyHexapodConfig& config)
    : world_(world), config_(config) {
  const btVector3 base_size(kBaseLength_m, kBaseWidth_m, kBaseHeight_m);
  body_ = new btMultiBody(3 * kLegs, config.base_mass_kg,
                          boxInertia(config.base_mass_kg, base_size), false, false);
  body_->setBaseWorldTransform(T_world_base);
  body_->setHasSelfCollision(false);
  body_->setLinearDamping(0.0);
  body_->setAngularDamping(0.0);

  const double m_coxa = 0.25 * config.leg_mass_kg;
  const double m_femur = 0.4 * config.leg_mass_kg;
  const double m_tibia = 0.35 * config.leg_mass_kg;
  // Legs: index = 2 * row + side; row 0 front, 1 middle, 2 rear; side 0 left (+y), 1 right.
  for (int leg = 0; leg < kLegs; ++leg) {
    const int row = leg / 2;
    const double side = (leg % 2 == 0) ? 1.0 : -1.0;
    const double hip_x = (1 - row) * 0.09;
    const double hip_y = side * 0.5 * kBaseWidth_m;
    const double yaw = side * (row == 0 ? M_PI / 4 : (row == 1 ? M_PI / 2 : 3 * M_PI / 4));
    hips_[leg] = btVector3(hip_x, hip_y, 0.0);
    mount_yaw_[leg] = yaw;
    // Neutral foot: 0.12 m out from the hip along the leg direction, on the floor.
    const double reach = kCoxa_m + 0.075;
    neutral_[leg] = btVector3(hip_x + reach * std::cos(yaw), hip_y + reach * std::sin(yaw),
                              -config.body_height_m + kFootRadius_m);
    targets_[leg] = neutral_[leg];

    const int coxa = 3 * leg, femur = coxa + 1, tibia = coxa + 2;
    const btQuaternion parent_to_coxa(btVector3(0, 0, 1), -yaw);
    body_->setupRevolute(coxa, m_coxa, boxInertia(m_coxa, btVector3(kCoxa_m, 0.03, 0.03)), -1,
                         parent_to_coxa, btVector3(0, 0, 1), hips_[leg],
                         btVector3(0.5 * kCoxa_m, 0, 0), true);
    body_->setupRevolute(femur, m_femur, boxInertia(m_femur, btVector3(kFemur_m, 0.03, 0.03)), coxa,
                         btQuaternion::getIdentity(), btVector3(0, 1, 0),
                         btVector3(0.5 * kCoxa_m, 0, 0), btVector3(0.5 * kFemur_m, 0, 0), true);
    body_->setupRevolute(tibia, m_tibia, boxInertia(m_tibia, btVector3(kTibia_m, 0.02, 0.02)),
                         femur, btQuaternion::getIdentity(), btVector3(0, 1, 0),
                         btVector3(0.5 * kFemur_m, 0, 0), btVector3(0.5 * kTibia_m, 0, 0), true);
  }
  body_->finalizeMultiDof();

  // Start in the standing pose so the robot does not drop.
  for (int leg = 0; leg < kLegs; ++leg) {
    double q[3];
    inverseKinematics(leg, neutral_[leg], q);
    for (int j = 0; j < 3; ++j) body_->setJointPos(3 * leg + j, q[j]);
  }
  world_->addMultiBody(body_);

  // Colliders: the trunk box and a sphere at each foot; the leg segments themselves do not
  // collide (they are thin and keep clear of the obstacles the bumper probes).
  auto base_shape = std::make_unique<btBoxShape>(0.5 * base_size);
  auto base_collider = std::make_unique<btMultiBodyLinkCollider>(body_, -1);
  base_collider->setCollisionShape(base_shape.get());
  base_collider->setWorldTransform(T_world_base);
  base_collider->setFriction(0.2);
  world_->addCollisionObject(base_collider.get(), config.collision_group, config.collision_mask);
  body_->setBaseCollider(base_collider.get());
  shapes_.push_back(std::move(base_shape));
  colliders_.push_back(std::move(base_collider));
  for (int leg = 0; leg < kLegs; ++leg) {
    const int tibia = 3 * leg + 2;
    auto compound = std::make_unique<btCompoundShape>();
    auto sphere = std::make_unique<btSphereShape>(kFootRadius_m);
    btTransform at_foot;
    at_foot.setIdentity();
    at_foot.setOrigin(btVector3(0.5 * kTibia_m, 0, 0));
    compound->addChildShape(at_foot, sphere.get());
    auto collider = std::make_unique<btMultiBodyLinkCollider>(body_, tibia);
    collider->setCollisionShape(compound.get());
    collider->setFriction(config.foot_friction);
    world_->addCollisionObject(collider.get(), config.collision_group, config.collision_mask);
    body_->getLink(tibia).m_collider = collider.get();
    shapes_.push_back(std::move(sphere));
    shapes_.push_back(std::move(compound));
    colliders_.push_back(std::move(collider));
  }
  // Coxa and femur get colliders too, though they collide with nothing (mask 0): a joint motor
  // is only solved in the simulation island of its link's collider.
  for (int leg = 0; leg < kLegs; ++leg) {
    for (int j = 0; j < 2; ++j) {
      const int link = 3 * leg + j;
      const double length = j == 0 ? kCoxa_m : kFemur_m;
      auto shape = std::make_unique<btBoxShape>(btVector3(0.5 * length, 0.01, 0.01));
      auto collider = std::make_unique<btMultiBodyLinkCollider>(body_, link);
      collider->setCollisionShape(shape.get());
      world_->addCollisionObject(collider.get(), config.collision_group, 0);
      body_->getLink(link).m_collider = collider.get();
      shapes_.push_back(std::move(shape));
      colliders_.push_back(std::move(collider));
    }
  }
  btAlignedObjectArray<btQuaternion> world_to_local;
  btAlignedObjectArray<btVector3> local_origin;
  body_->forwardKinematics(world_to_local, local_origin);
  body_->updateCollisionObjectWorldTransforms(world_to_local, local_origin);

  for (int link = 0; link < 3 * kLegs; ++link) {
    auto motor = std::make_unique<btMultiBodyJointMotor>(body_, link, 0.0, 0.0);
    world_->addMultiBodyConstraint(motor.get());
    motors_.push_back(std::move(motor));
  }
}

void MultibodyHexapod::appendContactColliders(std::vector<const btCollisionObject*>& out) const {
  for (const auto& c : colliders_) {
    if (c->getBroadphaseHandle()->m_collisionFilterMask != 0) out.push_back(c.get());
  }
}

MultibodyHexapod::~MultibodyHexapod() {
  for (auto& m : motors_) world_->removeMultiBodyConstraint(m.get());
  for (auto& c : colliders_) world_->removeCollisionObject(c.get());
  world_->removeMultiBody(body_);
  delete body_;
}

void MultibodyHexapod::inverseKinematics(int leg, const btVector3& foot_base, double q[3]) const {
  // Into the leg frame (x along the leg at zero coxa angle, z up, origin at the coxa joint).
  const btVector3 d = foot_base - hips_[leg];
  const double c = std::cos(mount_yaw_[leg]), s = std::sin(mount_yaw_[leg]);
  const double x = c * d.x() + s * d.y();
  const double y = -s * d.x() + c * d.y();
  const double z = d.z();
  q[0] = std::atan2(y, x);
  // Femur and tibia in the leg's vertical plane; pitch angles are positive downwards.
  const double r = std::hypot(x, y) - kCoxa_m;
  const double dist = std::min(kFemur_m + kTibia_m - 1e-4, std::hypot(r, z));
  const double cos_knee =
      (dist * dist - kFemur_m * kFemur_m - kTibia_m * kTibia_m) / (2.0 * kFemur_m * kTibia_m);
  q[2] = std::acos(std::max(-1.0, std::min(1.0, cos_knee)));  // knee up
  const double alpha = std::atan2(-z, r);
  q[1] = alpha - std::atan2(kTibia_m * std::sin(q[2]), kFemur_m + kTibia_m * std::cos(q[2]));
}

void MultibodyHexapod::control(double vx, double vy, double yaw_rate, double dt) {
  const double speed = std::hypot(vx, vy) + std::abs(yaw_rate) * 0.15;
  // The legs only step while the robot is asked to move (standing still keeps all six down).
  if (speed > 1e-4) phase_ = std::fmod(phase_ + dt / config_.gait_cycle_s, 1.0);
  const double half_cycle = 0.5 * config_.gait_cycle_s;
  const double max_impulse = config_.joint_torque_limit_Nm * dt;
  for (int leg = 0; leg < kLegs; ++leg) {
    const bool group_a = (leg == 0 || leg == 3 || leg == 4);
    const double p = std::fmod(phase_ + (group_a ? 0.0 : 0.5), 1.0);
    const btVector3& n = neutral_[leg];
    // Body displacement over one stance at the reference velocity, seen at this foot.
    const btVector3 stride(half_cycle * (vx - yaw_rate * n.y()),
                           half_cycle * (vy + yaw_rate * n.x()), 0.0);
    btVector3 foot;
    if (p < 0.5) {  // stance: from +stride/2 to -stride/2
      const double u = p / 0.5;
      foot = n + stride * (0.5 - u);
    } else {  // swing: back to +stride/2 along a raised arc
      const double u = (p - 0.5) / 0.5;
      // Cycloid profiles: the foot leaves and touches down without vertical speed and with
      // zero horizontal speed relative to the trunk, which keeps the touchdown impacts (and
      // their ripple on the bumper reading) small.
      const double s_h = u - std::sin(2.0 * M_PI * u) / (2.0 * M_PI);
      foot = n + stride * (s_h - 0.5);
      foot.setZ(n.z() + config_.step_height_m * 0.5 * (1.0 - std::cos(2.0 * M_PI * u)));
    }
    if (speed <= 1e-4) foot = n;
    targets_[leg] = foot;
    double q[3];
    inverseKinematics(leg, foot, q);
    for (int j = 0; j < 3; ++j) {
      btMultiBodyJointMotor* motor = motors_[3 * leg + j].get();
      motor->setPositionTarget(q[j], kMotorPositionGain);
      motor->setVelocityTarget(0.0, kMotorVelocityGain);
      motor->setMaxAppliedImpulse(max_impulse);
    }
  }
}

void MultibodyHexapod::legPoints(std::vector<std::array<btVector3, 4>>& out) const {
  out.clear();
  for (int leg = 0; leg < kLegs; ++leg) {
    const int coxa = 3 * leg;
    std::array<btVector3, 4> pts;
    pts[0] = body_->localPosToWorld(coxa, btVector3(-0.5 * kCoxa_m, 0, 0));
    pts[1] = body_->localPosToWorld(coxa + 1, btVector3(-0.5 * kFemur_m, 0, 0));
    pts[2] = body_->localPosToWorld(coxa + 2, btVector3(-0.5 * kTibia_m, 0, 0));
    pts[3] = body_->localPosToWorld(coxa + 2, btVector3(0.5 * kTibia_m, 0, 0));
    out.push_back(pts);
  }
}

}  // namespace haptic_exploration::sim::detail
