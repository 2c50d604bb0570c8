#pragma once
// The hexapod as a floating-base btMultiBody with 18 motorised revolute joints (coxa yaw, femur
// and tibia pitch per leg) walking a tripod gait by inverse kinematics (private to the sim target).

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include <array>
#include <memory>
#include <vector>

namespace haptic_exploration::sim::detail {

struct MultibodyHexapodConfig {
  double base_mass_kg = 1.0;           ///< trunk with electronics and battery
  double leg_mass_kg = 0.17;           ///< coxa + femur + tibia (6 legs: ~1 kg, total ~2 kg)
  double body_height_m = 0.12;         ///< commanded trunk height over the floor
  double joint_torque_limit_Nm = 1.5;  ///< Dynamixel AX-12 stall torque
  double foot_friction = 0.875;        ///< x ground friction 0.8 = 0.7 Coulomb coefficient
  double gait_cycle_s = 0.8;
  double step_height_m = 0.04;
  int collision_group = 0;
  int collision_mask = 0;
};

class MultibodyHexapod {
 public:
  static constexpr int kLegs = 6;
  static constexpr double kCoxa_m = 0.045, kFemur_m = 0.075, kTibia_m = 0.13;
  static constexpr double kBaseLength_m = 0.24, kBaseWidth_m = 0.14, kBaseHeight_m = 0.06;

  MultibodyHexapod(btMultiBodyDynamicsWorld* world, const btTransform& T_world_base,
                   const MultibodyHexapodConfig& config);
  ~MultibodyHexapod();
  MultibodyHexapod(const MultibodyHexapod&) = delete;
  MultibodyHexapod& operator=(const MultibodyHexapod&) = delete;

  /// Gait + IK for one step: body velocity reference in base_link [m/s, rad/s].
  void control(double vx, double vy, double yaw_rate, double dt);

  btMultiBody* body() const { return body_; }
  btTransform baseTransform() const { return body_->getBaseWorldTransform(); }
  btVector3 baseVelocity() const { return body_->getBaseVel(); }
  btVector3 baseOmega() const { return body_->getBaseOmega(); }
  double gaitPhase() const { return phase_; }
  /// The colliders that touch the world (the base and the feet; coxa and femur collide with
  /// nothing), appended to `out`.
  void appendContactColliders(std::vector<const btCollisionObject*>& out) const;
  /// World positions of hip, knee and foot of every leg (for the scene meshes).
  void legPoints(std::vector<std::array<btVector3, 4>>& out) const;
  /// Desired foot position of leg `leg` in base_link for the current phase (tests).
  btVector3 footTarget(int leg) const { return targets_[leg]; }

 private:
  void inverseKinematics(int leg, const btVector3& foot_base, double q[3]) const;

  btMultiBodyDynamicsWorld* world_;
  MultibodyHexapodConfig config_;
  btMultiBody* body_ = nullptr;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders_;
  std::vector<std::unique_ptr<btMultiBodyJointMotor>> motors_;
  std::array<btVector3, kLegs> hips_;      // coxa joint in base_link
  std::array<double, kLegs> mount_yaw_{};  // leg direction
  std::array<btVector3, kLegs> neutral_;   // neutral foot position in base_link
  std::array<btVector3, kLegs> targets_;
  double phase_ = 0.0;
};

}  // namespace haptic_exploration::sim::detail
