#pragma once
// Simulator::Impl, the Bullet world behind the public Simulator (private to the sim target).
// Its parts live in their own files:
//   simulator.cpp      parameters, the step loop and time keeping, the public API
//   world_builder.cpp  the Bullet world: ground and rigid objects, robot trunk and bumper plate
//   locomotion.cpp     the gait: traction-limited tracking (fast model) or the multibody legs
//   bumper_servo.cpp   the parallelogram hinge and its PD servo (the haptic sensor)
//   cloth.cpp          cloth curtains (soft bodies) and their sleeping
//   stalks.cpp         compliant stalks (vegetation)
//   sensor_models.cpp  odometry drift and bumper torque noise
//   scene_meshes.cpp   the triangles the simulated camera renders
//
// What is modelled, and why:
// - Robot ("fast" model): one dynamic box for trunk + legs (0.30 x 0.34 x 0.10 m, the paper's
//   40 cm footprint), held at its walking height with roll/pitch locked (the gait keeps the trunk
//   level). Each step a horizontal force drives it towards a reference velocity that follows the
//   command with bounded acceleration; the force is bounded by the traction limit mu * m * g, the
//   Coulomb friction the feet can develop. Whether the robot pushes through an obstacle is thus
//   decided by the contact forces Bullet computes against that bound: a wall stalls it and takes
//   the full traction force, a curtain only slows it slightly.
// - Bumper: the paper's plate on a parallelogram hinge (Fig. 5c). A parallelogram keeps the plate
//   upright while it swings on two parallel arms of length L. We model the plate as a body on a
//   6-DoF joint that leaves only travel along base_link x (the tangent of the arms' arc) and
//   convert that travel to the arm angle exactly; the arc's vertical rise (0.4 mm at 4 deg of
//   deflection) is neglected. The servo (Dynamixel XM430, set to return to a
//   preset position) is an explicit PD torque with a torque limit, applied to plate and trunk
//   each step; its torque is the sensor reading (what the servo's current measures), so a
//   horizontal push F reads tau = F * L * cos(deflection). L = 0.165 m reproduces Table 4.
// - Cloth: btSoftBody patches pinned along the top edge, SDF rigid-soft collisions with a
//   1 cm sparse-SDF voxel (the 0.25 m default lets cloth pass through the 1 cm plate) and a
//   large box as the ground (a btStaticPlaneShape breaks the cloth contacts).
// - Stalks: each stalk is a chain of capsule segments joined to the ground and to each other by
//   6-DoF spring constraints (angular springs about the horizontal axes), colliding only with the
//   bumper plate: the plate sweeps the trunk's path and the legs step over the grass it has bent.
//   (A stalk springing back up behind the plate would otherwise wedge into the 3 cm gap between
//   plate and trunk and jam the hinge.) Their stiffness is set from the patch's push_force_N
//   (see stalkRootStiffness()). A stalk asleep and more than 0.9 m from the robot is taken out
//   of the Bullet world (Bullet integrates sleeping bodies every step) until it comes within
//   0.7 m, out of the plate's reach.

#include <BulletDynamics/Featherstone/btMultiBodySliderConstraint.h>
#include <BulletSoftBody/btSoftBodyRigidBodyCollisionConfiguration.h>
#include <BulletSoftBody/btSoftMultiBodyDynamicsWorld.h>
#include <BulletSoftBody/btSoftRigidDynamicsWorld.h>
#include <btBulletDynamicsCommon.h>

#include <chrono>
#include <deque>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "haptic_exploration/sim/simulator.hpp"
#include "multibody_hexapod.hpp"
#include "robot_geometry.hpp"

namespace haptic_exploration::sim {
namespace detail {

// Collision groups.
constexpr int kGroupStatic = 1 << 0;
constexpr int kGroupRobot = 1 << 1;
constexpr int kGroupStalk = 1 << 2;
constexpr int kGroupCloth = 1 << 3;
// The bumper plate is also in kGroupRobot; the stalks collide with it alone (stalks.cpp).
constexpr int kGroupBumper = 1 << 4;
// Hash buckets of the cloth's sparse SDF (a prime; see Simulator::Impl::build).
constexpr int kSdfHashBuckets = 65537;

inline btVector3 toBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
inline Eigen::Vector3d toEigen(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

inline Eigen::Isometry3d toEigen(const btTransform& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const btQuaternion q = t.getRotation();
  T.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).toRotationMatrix();
  T.translation() = toEigen(t.getOrigin());
  return T;
}

inline btTransform toBt(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.rotation());
  return btTransform(btQuaternion(q.x(), q.y(), q.z(), q.w()), toBt(T.translation()));
}

inline double clampAbs(double v, double limit) { return std::max(-limit, std::min(limit, v)); }

/// A cloth curtain (cloth.cpp).
struct Cloth {
  std::string name;
  btSoftBody* body = nullptr;
  Rgb8 color;
  std::vector<Eigen::Vector3d> rest_positions;
  bool sleeping = false;
};

/// One stalk of a patch (stalks.cpp).
struct Stalk {
  std::vector<btRigidBody*> segments;      // root first
  std::vector<btTypedConstraint*> joints;  // joints[i] holds segments[i] to what is below it
  Eigen::Vector2d root_xy = Eigen::Vector2d::Zero();  // [m, world]
  double segment_length_m = 0.0;
  double diameter_m = 0.0;
  Rgb8 color;
  bool parked = false;  // asleep and far from the robot: out of the Bullet world
};

}  // namespace detail

struct Simulator::Impl {
  world::WorldDescription world;
  SimulatorParams params;
  std::mt19937 rng;
  std::normal_distribution<double> unit_normal{0.0, 1.0};

  // Bullet objects, declared in construction order (destroyed in reverse by the destructor).
  std::unique_ptr<btSoftBodyRigidBodyCollisionConfiguration> collision_config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver;
  // Fast model: btSoftRigidDynamicsWorld; multibody model: btSoftMultiBodyDynamicsWorld. Both
  // own the cloth through the same soft-body solver; `dynamics` is the common base.
  std::unique_ptr<btDiscreteDynamicsWorld> dynamics;
  btSoftRigidDynamicsWorld* soft_rigid_world = nullptr;
  btSoftMultiBodyDynamicsWorld* soft_mb_world = nullptr;
  std::unique_ptr<detail::MultibodyHexapod> hexapod;
  std::unique_ptr<btMultiBodySliderConstraint> plate_slider;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  std::vector<std::unique_ptr<btTypedConstraint>> constraints;
  std::vector<detail::Cloth> cloths;
  std::vector<detail::Stalk> stalks;
  btRigidBody* ground = nullptr;
  btRigidBody* trunk = nullptr;
  btRigidBody* plate = nullptr;
  std::vector<const btCollisionObject*> robot_colliders;  // the robot's parts that touch things
  btGeneric6DofSpring2Constraint* bumper_joint = nullptr;

  std::vector<ColoredMesh> static_meshes;  // ground and rigid objects, built once

  // Time (integer step counter: no drift of the sample schedule).
  long long step_index = 0;
  long long next_bumper_step = 0;
  long long next_odom_step = 0;
  double bumper_period_steps = 1.0;
  double odom_period_steps = 1.0;
  long long bumper_samples_taken = 0;
  long long odom_samples_taken = 0;

  BaseVelocity command;
  double ref_vx = 0.0, ref_vy = 0.0, ref_yaw_rate = 0.0;  // in base_link
  btVector3 track_error_m{0, 0, 0};  // gait reference position minus body position (world)
  double track_error_yaw = 0.0;      // same for the heading [rad]
  double servo_torque_Nm = 0.0;      // last reading (noise-free), > 0 pushed back
  double gait_phase = 0.0;

  // Bounded to Simulator::kMaxQueuedSamples each (queueSample drops the oldest).
  std::deque<BumperSample> bumper_queue;
  std::deque<OdometrySample> odom_queue;
  std::size_t dropped_samples = 0;
  template <class T>
  void queueSample(std::deque<T>& queue, const T& sample) {
    if (queue.size() >= Simulator::kMaxQueuedSamples) {
      queue.pop_front();
      ++dropped_samples;
    }
    queue.push_back(sample);
  }
  Eigen::Isometry3d T_world_odom = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_odom_base_est = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_world_base_at_last_odom = Eigen::Isometry3d::Identity();

  std::chrono::steady_clock::time_point wall_start;
  double sim_time_at_wall_start = 0.0;
  bool wall_started = false;

  Impl(const world::WorldDescription& w, const SimulatorParams& p);
  ~Impl();

  // ---- simulator.cpp: the soft-body world of either model, the base, time
  btSoftBodyWorldInfo& softInfo();
  void addSoftBody(btSoftBody* sb, int group, int mask);
  void removeSoftBody(btSoftBody* sb);
  // The robot base, whichever model carries it.
  btTransform baseTransform() const;
  btVector3 baseLinearVelocity() const;
  btVector3 baseAngularVelocity() const;
  void applyBaseForce(const btVector3& f);
  /// The world-frame AABB of every robot part that touches things (trunk or base and feet,
  /// bumper plate).
  void robotBounds(btVector3& lo, btVector3& hi) const;
  Eigen::Isometry3d worldBase() const { return detail::toEigen(baseTransform()); }
  double dt() const { return params.physics_step_s; }
  double time() const { return static_cast<double>(step_index) * dt(); }
  double totalMass() const { return params.robot_mass_kg + detail::kPlateMass_kg; }
  void step();
  void throttle();

  // ---- world_builder.cpp
  btRigidBody* addBody(std::unique_ptr<btCollisionShape> shape, double mass,
                       const Eigen::Isometry3d& T_world, int group, int mask);
  void build();
  void buildRigid(const world::WorldObject& o);
  void buildRobot();
  void buildPlate(const Eigen::Isometry3d& T_world_base, int robot_mask);
  Eigen::Isometry3d nominalBasePlate() const;

  // ---- locomotion.cpp
  void applyControl();
  // Fast model: the gait as a traction-limited tracking force on the trunk.
  void applyTraction(const btMatrix3x3& R, double h);
  // The legs cycle while the robot walks or turns (0 when standing still).
  double gaitRate() const;

  // ---- bumper_servo.cpp
  /// Arm angle of the parallelogram from its preset position [rad] (> 0 plate pushed back) and
  /// its rate, from the plate's travel along base_link x.
  void hingeState(double& angle, double& rate) const;
  void applyServo(const btMatrix3x3& R);
  Eigen::Isometry3d basePlateNow() const;
  Eigen::Isometry3d baseBumperNow() const;

  // ---- cloth.cpp
  void buildCloth(const world::WorldObject& o);
  void updateClothSleep();
  void appendCloths(std::vector<ColoredMesh>& out) const;

  // ---- stalks.cpp
  void buildStalks(const world::WorldObject& o);
  /// Takes sleeping stalks far from the robot out of the Bullet world and puts them back when it
  /// comes near (Bullet integrates and sorts sleeping bodies and joints every step).
  void updateStalkParking();
  void appendStalks(std::vector<ColoredMesh>& out) const;

  // ---- sensor_models.cpp
  void sampleBumper();
  void sampleOdometry();

  // ---- scene_meshes.cpp
  void appendRobot(std::vector<ColoredMesh>& out) const;
};

}  // namespace haptic_exploration::sim
