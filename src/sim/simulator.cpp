// Bullet world of the hexapod and its haptic bumper.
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
//   robot. Their stiffness is set from the patch's push_force_N (see stalkRootStiffness()).

#include "haptic_exploration/sim/simulator.hpp"

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodySliderConstraint.h>
#include <BulletSoftBody/btSoftBodyHelpers.h>
#include <BulletSoftBody/btSoftBodyRigidBodyCollisionConfiguration.h>
#include <BulletSoftBody/btSoftMultiBodyDynamicsWorld.h>
#include <BulletSoftBody/btSoftRigidDynamicsWorld.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "mesh_primitives.hpp"
#include "multibody_hexapod.hpp"

namespace haptic_exploration::sim {

using world::ObjectKind;
using world::RigidShape;
using world::WorldDescription;
using world::WorldObject;
namespace {

constexpr double kGravity = 9.81;
constexpr double kDegToRad = M_PI / 180.0;

// Robot geometry [m].
const Eigen::Vector3d kTrunkSize(0.30, 0.34, 0.10);
const Eigen::Vector3d kPlateSize(0.01, 0.30, 0.08);  // thickness, width (r_hist = 0.15), height
constexpr double kPlateMass_kg = 0.05;               // 3D-printed plate and arms
constexpr double kPlateCentreHeight_m = 0.09;        // plate spans 5-13 cm above the floor
constexpr double kPlateGap_m = 0.035;                // trunk front face to plate centre
constexpr double kYawLever_m = 0.15;                 // traction torque arm for turning
constexpr double kMaxAccel_mps2 = 1.5;               // reference velocity slew rate
constexpr double kMaxYawAccel_rps2 = 6.0;

constexpr double kGroundFriction = 0.8;  // Bullet multiplies the two friction coefficients

// Collision groups.
constexpr int kGroupStatic = 1 << 0;
constexpr int kGroupRobot = 1 << 1;
constexpr int kGroupStalk = 1 << 2;
constexpr int kGroupCloth = 1 << 3;

// Stalks.
constexpr double kStalkSegmentMass_kg = 0.003;
constexpr double kStalkSpringDamping = 0.0005;  // [N m s/rad]
// The geometric factor of stalkRootStiffness() (measured: see test/sim/stalks_test.cpp).
constexpr double kStalkForceFactor = 1.0;

// Cloth material (calibrated at physics_step_s = 1/300 s, see docs/performance.md).
constexpr double kClothMargin_m = 0.01;
constexpr double kClothLinkStiffness = 0.8;
constexpr double kClothDamping = 0.02;
constexpr double kClothFriction = 0.2;
constexpr int kClothIterations = 4;

inline btVector3 toBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
inline Eigen::Vector3d toEigen(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

Eigen::Isometry3d toEigen(const btTransform& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const btQuaternion q = t.getRotation();
  T.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).toRotationMatrix();
  T.translation() = toEigen(t.getOrigin());
  return T;
}

btTransform toBt(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.rotation());
  return btTransform(btQuaternion(q.x(), q.y(), q.z(), q.w()), toBt(T.translation()));
}

Eigen::Isometry3d planarPose(double x, double y, double z, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

double yawOf(const Eigen::Isometry3d& T) { return std::atan2(T.linear()(1, 0), T.linear()(0, 0)); }

double clampAbs(double v, double limit) { return std::max(-limit, std::min(limit, v)); }

double slew(double current, double target, double max_step) {
  return current + clampAbs(target - current, max_step);
}

struct Cloth {
  std::string name;
  btSoftBody* body = nullptr;
  Rgb8 color;
  std::vector<Eigen::Vector3d> rest_positions;
  Eigen::Vector2d aabb_min = Eigen::Vector2d::Zero();  // floor footprint at rest [m]
  Eigen::Vector2d aabb_max = Eigen::Vector2d::Zero();
  bool sleeping = false;
};

// A settled curtain far from the robot is put to sleep (Bullet then skips its integration,
// like rigid-body island sleeping); it wakes well before the robot can reach it.
constexpr double kClothWakeDistance_m = 0.7;  // robot centre to the curtain's rest footprint
constexpr double kClothSleepDistance_m = 1.0;
constexpr double kClothSleepSpeed_mps = 0.01;  // every node slower than this to sleep
// (and never in the first simulated second, in which the freshly built sheet settles)

struct Stalk {
  std::vector<btRigidBody*> segments;  // root first
  double segment_length_m = 0.0;
  double diameter_m = 0.0;
  Rgb8 color;
};

}  // namespace

RobotModel robotModelFromString(const std::string& name) {
  if (name == "fast") return RobotModel::kFast;
  if (name == "multibody") return RobotModel::kMultibody;
  throw std::invalid_argument("robot_model must be 'fast' or 'multibody', got '" + name + "'");
}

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
  if (!(trunk_height_m > kTrunkSize.z() / 2 && trunk_height_m < 0.5)) {
    return "trunk_height_m must be in (0.05, 0.5)";
  }
  if (!positive(traction_coefficient)) return "traction_coefficient must be > 0";
  if (!positive(velocity_time_constant_s)) return "velocity_time_constant_s must be > 0";
  if (!positive(max_speed_mps)) return "max_speed_mps must be > 0";
  if (!positive(max_yaw_rate_radps)) return "max_yaw_rate_radps must be > 0";
  if (!positive(gait_cycle_s)) return "gait_cycle_s must be > 0";
  if (!positive(bumper_arm_length_m) || bumper_arm_length_m > 0.5) {
    return "bumper_arm_length_m must be in (0, 0.5]";
  }
  if (!positive(bumper_kp_Nm_per_rad)) return "bumper_kp_Nm_per_rad must be > 0";
  if (!non_negative(bumper_kd_Nms_per_rad)) return "bumper_kd_Nms_per_rad must be >= 0";
  if (!positive(bumper_torque_limit_Nm)) return "bumper_torque_limit_Nm must be > 0";
  if (!(bumper_max_deflection_deg > 0.0 && bumper_max_deflection_deg < 60.0)) {
    return "bumper_max_deflection_deg must be in (0, 60)";
  }
  if (!positive(camera_height_m)) return "camera_height_m must be > 0";
  if (!std::isfinite(camera_forward_m)) return "camera_forward_m must be finite";
  if (!(std::abs(camera_pitch_down_deg) < 89.0))
    return "camera_pitch_down_deg must be in (-89, 89)";
  return {};
}

struct Simulator::Impl {
  WorldDescription world;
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
  std::vector<Cloth> cloths;
  std::vector<Stalk> stalks;
  btRigidBody* ground = nullptr;
  btRigidBody* trunk = nullptr;
  btRigidBody* plate = nullptr;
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

  std::vector<BumperSample> bumper_queue;
  std::vector<OdometrySample> odom_queue;
  Eigen::Isometry3d T_world_odom = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_odom_base_est = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_world_base_at_last_odom = Eigen::Isometry3d::Identity();

  std::chrono::steady_clock::time_point wall_start;
  double sim_time_at_wall_start = 0.0;
  bool wall_started = false;

  Impl(const WorldDescription& w, const SimulatorParams& p) : world(w), params(p), rng(p.seed) {}

  ~Impl() {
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

  btSoftBodyWorldInfo& softInfo() {
    return soft_mb_world ? soft_mb_world->getWorldInfo() : soft_rigid_world->getWorldInfo();
  }
  void addSoftBody(btSoftBody* sb, int group, int mask) {
    if (soft_mb_world) {
      soft_mb_world->addSoftBody(sb, group, mask);
    } else {
      soft_rigid_world->addSoftBody(sb, group, mask);
    }
  }
  void removeSoftBody(btSoftBody* sb) {
    if (soft_mb_world) {
      soft_mb_world->removeSoftBody(sb);
    } else {
      soft_rigid_world->removeSoftBody(sb);
    }
  }

  // The robot base, whichever model carries it.
  btTransform baseTransform() const {
    return hexapod ? hexapod->baseTransform() : trunk->getWorldTransform();
  }
  btVector3 baseLinearVelocity() const {
    return hexapod ? hexapod->baseVelocity() : trunk->getLinearVelocity();
  }
  btVector3 baseAngularVelocity() const {
    return hexapod ? hexapod->baseOmega() : trunk->getAngularVelocity();
  }
  void applyBaseForce(const btVector3& f) {
    if (hexapod) {
      hexapod->body()->addBaseForce(f);
    } else {
      trunk->applyCentralForce(f);
    }
  }

  double dt() const { return params.physics_step_s; }
  double time() const { return static_cast<double>(step_index) * dt(); }
  double totalMass() const { return params.robot_mass_kg + kPlateMass_kg; }

  btRigidBody* addBody(std::unique_ptr<btCollisionShape> shape, double mass,
                       const Eigen::Isometry3d& T_world, int group, int mask) {
    btVector3 inertia(0, 0, 0);
    if (mass > 0.0) shape->calculateLocalInertia(mass, inertia);
    auto* motion = new btDefaultMotionState(toBt(T_world));
    btRigidBody::btRigidBodyConstructionInfo info(mass, motion, shape.get(), inertia);
    auto body = std::make_unique<btRigidBody>(info);
    btRigidBody* raw = body.get();
    dynamics->addRigidBody(raw, group, mask);
    shapes.push_back(std::move(shape));
    bodies.push_back(std::move(body));
    return raw;
  }

  void build() {
    collision_config = std::make_unique<btSoftBodyRigidBodyCollisionConfiguration>();
    dispatcher = std::make_unique<btCollisionDispatcher>(collision_config.get());
    broadphase = std::make_unique<btDbvtBroadphase>();
    if (params.robot_model == RobotModel::kMultibody) {
      auto mb_solver = std::make_unique<btMultiBodyConstraintSolver>();
      auto world_mb = std::make_unique<btSoftMultiBodyDynamicsWorld>(
          dispatcher.get(), broadphase.get(), mb_solver.get(), collision_config.get());
      soft_mb_world = world_mb.get();
      solver = std::move(mb_solver);
      dynamics = std::move(world_mb);
    } else {
      solver = std::make_unique<btSequentialImpulseConstraintSolver>();
      auto world_rigid = std::make_unique<btSoftRigidDynamicsWorld>(
          dispatcher.get(), broadphase.get(), solver.get(), collision_config.get());
      soft_rigid_world = world_rigid.get();
      dynamics = std::move(world_rigid);
    }
    dynamics->setGravity(btVector3(0, 0, -kGravity));
    btSoftBodyWorldInfo& info = softInfo();
    info.m_gravity = btVector3(0, 0, -kGravity);
    info.air_density = 1.2;
    info.water_density = 0;
    info.water_offset = 0;
    info.water_normal = btVector3(0, 0, 0);
    // The sparse SDF's 0.25 m default voxel lets cloth nodes pass through the 1 cm bumper plate.
    info.m_sparsesdf.setDefaultVoxelsz(0.01);
    info.m_sparsesdf.Reset();

    const int static_mask = kGroupRobot | kGroupCloth;
    // Ground: a thick box, not a btStaticPlaneShape (which breaks the cloth contacts).
    const double g = world.ground_size_m;
    ground = addBody(std::make_unique<btBoxShape>(btVector3(g / 2, g / 2, 0.5)), 0.0,
                     planarPose(0, 0, -0.5, 0), kGroupStatic, static_mask);
    ground->setFriction(kGroundFriction);
    ColoredMesh floor_mesh;
    detail::appendFloor(floor_mesh, g, 2.0, world.ground_color);
    static_meshes.push_back(std::move(floor_mesh));

    for (const WorldObject& o : world.objects) {
      switch (o.kind) {
        case ObjectKind::kRigid:
          buildRigid(o);
          break;
        case ObjectKind::kCloth:
          buildCloth(o);
          break;
        case ObjectKind::kStalks:
          buildStalks(o);
          break;
      }
    }
    buildRobot();
  }

  void buildRigid(const WorldObject& o) {
    const Eigen::Isometry3d T =
        planarPose(o.position_m.x(), o.position_m.y(), o.position_m.z(), o.yaw_deg * kDegToRad);
    ColoredMesh mesh;
    if (o.shape == RigidShape::kCylinder) {
      const double r = 0.5 * o.size_m.x();
      addBody(std::make_unique<btCylinderShapeZ>(btVector3(r, r, 0.5 * o.size_m.z())), 0.0, T,
              kGroupStatic, kGroupRobot | kGroupCloth)
          ->setFriction(0.5);
      detail::appendCylinder(mesh, T, r, o.size_m.z(), 24, o.color);
    } else {
      addBody(std::make_unique<btBoxShape>(toBt(0.5 * o.size_m)), 0.0, T, kGroupStatic,
              kGroupRobot | kGroupCloth)
          ->setFriction(0.5);
      detail::appendBox(mesh, T, o.size_m, o.color);
    }
    static_meshes.push_back(std::move(mesh));
  }

  void buildCloth(const WorldObject& o) {
    const Eigen::Isometry3d T =
        planarPose(o.position_m.x(), o.position_m.y(), o.position_m.z(), o.yaw_deg * kDegToRad);
    const double w = o.size_m.x(), h = o.size_m.z();
    const int nx = std::max(3, static_cast<int>(std::lround(w / o.node_spacing_m)) + 1);
    const int nz = std::max(3, static_cast<int>(std::lround(h / o.node_spacing_m)) + 1);
    // corner00 = top left: node row 0 is the pinned top edge.
    const btVector3 c00 = toBt(T * Eigen::Vector3d(-w / 2, 0, h / 2));
    const btVector3 c10 = toBt(T * Eigen::Vector3d(w / 2, 0, h / 2));
    const btVector3 c01 = toBt(T * Eigen::Vector3d(-w / 2, 0, -h / 2));
    const btVector3 c11 = toBt(T * Eigen::Vector3d(w / 2, 0, -h / 2));
    btSoftBody* sb =
        btSoftBodyHelpers::CreatePatch(softInfo(), c00, c10, c01, c11, nx, nz, 0, true);
    sb->getCollisionShape()->setMargin(kClothMargin_m);
    sb->m_materials[0]->m_kLST = kClothLinkStiffness;
    sb->m_cfg.kDP = kClothDamping;
    sb->m_cfg.kDF = kClothFriction;
    sb->m_cfg.kCHR = 1.0;
    sb->m_cfg.kKHR = 1.0;
    sb->m_cfg.piterations = kClothIterations;
    sb->m_cfg.collisions = btSoftBody::fCollision::SDF_RS;
    sb->setTotalMass(o.mass_kg, false);
    for (int i = 0; i < nx; ++i) sb->setMass(i, 0);  // pinned along the top edge
    sb->setActivationState(DISABLE_DEACTIVATION);
    addSoftBody(sb, kGroupCloth, kGroupStatic | kGroupRobot);
    Cloth cloth;
    cloth.name = o.name;
    cloth.body = sb;
    cloth.color = o.color;
    cloth.aabb_min = cloth.aabb_max = toEigen(sb->m_nodes[0].m_x).head<2>();
    for (int i = 0; i < sb->m_nodes.size(); ++i) {
      cloth.rest_positions.push_back(toEigen(sb->m_nodes[i].m_x));
      cloth.aabb_min = cloth.aabb_min.cwiseMin(cloth.rest_positions.back().head<2>());
      cloth.aabb_max = cloth.aabb_max.cwiseMax(cloth.rest_positions.back().head<2>());
    }
    cloths.push_back(std::move(cloth));
  }

  void buildStalks(const WorldObject& o);

  void buildRobot() {
    const double yaw = world.robot_start_yaw_deg * kDegToRad;
    const Eigen::Isometry3d T_world_base =
        planarPose(world.robot_start_position_m.x(), world.robot_start_position_m.y(),
                   params.trunk_height_m, yaw);
    const int robot_mask = kGroupStatic | kGroupStalk | kGroupCloth;
    if (params.robot_model == RobotModel::kMultibody) {
      detail::MultibodyHexapodConfig config;
      config.base_mass_kg = 0.5 * params.robot_mass_kg;
      config.leg_mass_kg = 0.5 * params.robot_mass_kg / detail::MultibodyHexapod::kLegs;
      config.body_height_m = params.trunk_height_m;
      config.foot_friction = params.traction_coefficient / kGroundFriction;
      config.gait_cycle_s = params.gait_cycle_s;
      config.collision_group = kGroupRobot;
      config.collision_mask = robot_mask;
      hexapod =
          std::make_unique<detail::MultibodyHexapod>(soft_mb_world, toBt(T_world_base), config);
      buildPlate(T_world_base, robot_mask);
      T_world_odom = T_world_base;
      T_world_base_at_last_odom = T_world_base;
      return;
    }
    trunk = addBody(std::make_unique<btBoxShape>(toBt(0.5 * kTrunkSize)), params.robot_mass_kg,
                    T_world_base, kGroupRobot, robot_mask);
    // The gait keeps the trunk level at its walking height: only x, y and yaw move.
    trunk->setLinearFactor(btVector3(1, 1, 0));
    trunk->setAngularFactor(btVector3(0, 0, 1));
    trunk->setFlags(trunk->getFlags() | BT_DISABLE_WORLD_GRAVITY);
    trunk->setGravity(btVector3(0, 0, 0));
    trunk->setFriction(0.2);
    trunk->setDamping(0, 0);
    trunk->setActivationState(DISABLE_DEACTIVATION);

    buildPlate(T_world_base, robot_mask);
    T_world_odom = T_world_base;
    T_world_base_at_last_odom = T_world_base;
  }

  void buildPlate(const Eigen::Isometry3d& T_world_base, int robot_mask) {
    const Eigen::Isometry3d T_base_plate = nominalBasePlate();
    plate = addBody(std::make_unique<btBoxShape>(toBt(0.5 * kPlateSize)), kPlateMass_kg,
                    T_world_base * T_base_plate, kGroupRobot, robot_mask);
    plate->setFriction(0.2);
    plate->setActivationState(DISABLE_DEACTIVATION);

    // Parallelogram hinge: the plate keeps its orientation and moves on an arc of radius L; we
    // keep it on the arc's tangent (a slider along base_link x; the arc's rise, L(1 - cos), is
    // 0.4 mm at 4 deg) and map slider travel to arm angle exactly, theta = asin(-x / L).
    btTransform frame_in_trunk, frame_in_plate;
    frame_in_trunk.setIdentity();
    frame_in_trunk.setOrigin(toBt(T_base_plate.translation()));
    frame_in_plate.setIdentity();
    const double stop = params.bumper_max_deflection_deg * kDegToRad;
    const double L = params.bumper_arm_length_m;
    if (hexapod) {
      // Same kinematics on the multibody base: a slider along base_link x. It has no limits;
      // the mechanical stop is a stiff spring applied in applyControl().
      plate_slider = std::make_unique<btMultiBodySliderConstraint>(
          hexapod->body(), -1, plate, toBt(T_base_plate.translation()), btVector3(0, 0, 0),
          btMatrix3x3::getIdentity(), btMatrix3x3::getIdentity(), btVector3(1, 0, 0));
      plate_slider->setMaxAppliedImpulse(1000.0);
      soft_mb_world->addMultiBodyConstraint(plate_slider.get());
      return;
    }
    auto joint = std::make_unique<btGeneric6DofSpring2Constraint>(*trunk, *plate, frame_in_trunk,
                                                                  frame_in_plate);
    joint->setLinearLowerLimit(btVector3(-L * std::sin(stop), 0, 0));
    joint->setLinearUpperLimit(btVector3(L * std::sin(stop), 0, 0));
    joint->setAngularLowerLimit(btVector3(0, 0, 0));
    joint->setAngularUpperLimit(btVector3(0, 0, 0));
    bumper_joint = joint.get();
    dynamics->addConstraint(bumper_joint, true);
    constraints.push_back(std::move(joint));
  }

  Eigen::Isometry3d nominalBasePlate() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(0.5 * kTrunkSize.x() + kPlateGap_m, 0.0,
                                      kPlateCentreHeight_m - params.trunk_height_m);
    return T;
  }

  Eigen::Isometry3d worldBase() const { return toEigen(baseTransform()); }

  /// Arm angle of the parallelogram from its preset position [rad] (> 0 plate pushed back) and
  /// its rate, from the plate's travel along base_link x.
  void hingeState(double& angle, double& rate) const {
    const btTransform Tt = baseTransform();
    const btVector3 axis_x = Tt.getBasis().getColumn(0);
    const btVector3 nominal = Tt * toBt(nominalBasePlate().translation());
    const double x = (plate->getWorldTransform().getOrigin() - nominal).dot(axis_x);
    // Relative velocity of the plate along x (the trunk's yaw rate moves the nominal point too).
    const btVector3 v_nominal =
        baseLinearVelocity() + baseAngularVelocity().cross(nominal - Tt.getOrigin());
    const double xdot = (plate->getLinearVelocity() - v_nominal).dot(axis_x);
    const double L = params.bumper_arm_length_m;
    const double s = std::max(-1.0, std::min(1.0, -x / L));
    angle = std::asin(s);
    rate = -xdot / (L * std::max(0.2, std::cos(angle)));
  }

  void applyControl() {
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

  // Fast model: the gait as a traction-limited tracking force on the trunk.
  void applyTraction(const btMatrix3x3& R, double h) {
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

  void applyServo(const btMatrix3x3& R) {
    // Bumper servo: explicit PD torque towards the preset position, limited.
    double angle = 0.0, rate = 0.0;
    hingeState(angle, rate);
    const double servo =
        clampAbs(-params.bumper_kp_Nm_per_rad * angle - params.bumper_kd_Nms_per_rad * rate,
                 params.bumper_torque_limit_Nm);
    // The servo torque reaches the plate through the arm as a force along x:
    // F = tau / (L cos theta) (virtual work, dx = L cos theta dtheta).
    const double force_x = -servo / (params.bumper_arm_length_m * std::max(0.2, std::cos(angle)));
    const btVector3 axis_x = R.getColumn(0);
    double stop_force = 0.0;
    if (hexapod) {
      // The slider of the multibody model has no limits: the hinge's mechanical stop as a stiff
      // one-sided spring-damper (the fast model's 6-DoF joint has real limits).
      const double stop = params.bumper_max_deflection_deg * kDegToRad;
      const double x = -params.bumper_arm_length_m * std::sin(angle);
      const double x_stop = params.bumper_arm_length_m * std::sin(stop);
      if (std::abs(x) > x_stop) {
        const double xdot = -rate * params.bumper_arm_length_m * std::cos(angle);
        stop_force = -(x - std::copysign(x_stop, x)) * 5000.0 - 20.0 * xdot;
      }
    }
    plate->applyCentralForce(axis_x * (force_x + stop_force));
    applyBaseForce(-axis_x * (force_x + stop_force));
    servo_torque_Nm = -servo;
  }

  void updateClothSleep() {
    const Eigen::Vector2d robot = toEigen(baseTransform().getOrigin()).head<2>();
    for (Cloth& cloth : cloths) {
      const Eigen::Vector2d outside =
          (cloth.aabb_min - robot).cwiseMax(robot - cloth.aabb_max).cwiseMax(0.0);
      const double distance = outside.norm();
      if (cloth.sleeping && distance < kClothWakeDistance_m) {
        cloth.sleeping = false;
        cloth.body->forceActivationState(DISABLE_DEACTIVATION);
      } else if (!cloth.sleeping && distance > kClothSleepDistance_m && time() > 1.0) {
        bool settled = true;
        for (int i = 0; i < cloth.body->m_nodes.size() && settled; ++i) {
          settled =
              cloth.body->m_nodes[i].m_v.length2() < kClothSleepSpeed_mps * kClothSleepSpeed_mps;
        }
        if (settled) {
          cloth.sleeping = true;
          for (int i = 0; i < cloth.body->m_nodes.size(); ++i) {
            cloth.body->m_nodes[i].m_v.setZero();
          }
          cloth.body->forceActivationState(ISLAND_SLEEPING);
        }
      }
    }
  }

  void step() {
    if ((step_index & 7) == 0) updateClothSleep();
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

  // The legs cycle while the robot walks or turns (0 when standing still).
  double gaitRate() const {
    const double speed = std::hypot(ref_vx, ref_vy) + std::abs(ref_yaw_rate) * kYawLever_m;
    return std::min(1.0, speed / std::max(1e-6, 0.5 * params.max_speed_mps));
  }

  Eigen::Isometry3d basePlateNow() const {
    return worldBase().inverse() * toEigen(plate->getWorldTransform());
  }

  Eigen::Isometry3d baseBumperNow() const {
    Eigen::Isometry3d T = basePlateNow();
    T.translate(Eigen::Vector3d(0.5 * kPlateSize.x(), 0, 0));
    return T;
  }

  void sampleBumper() {
    BumperSample s;
    s.stamp_s = time();
    s.torque_Nm = servo_torque_Nm + params.bumper_torque_noise_Nm * unit_normal(rng);
    s.T_odom_bumper = T_odom_base_est * baseBumperNow();
    bumper_queue.push_back(s);
  }

  void sampleOdometry() {
    const Eigen::Isometry3d T_now = worldBase();
    // True planar increment since the previous sample, expressed in the previous base frame.
    const Eigen::Isometry3d delta = T_world_base_at_last_odom.inverse() * T_now;
    T_world_base_at_last_odom = T_now;
    Eigen::Vector3d t = delta.translation();
    t.z() = 0.0;
    const double dist = t.norm();
    t *= 1.0 + params.odom_scale_drift;
    if (params.odom_noise_m > 0.0) {
      t.x() += params.odom_noise_m * unit_normal(rng);
      t.y() += params.odom_noise_m * unit_normal(rng);
    }
    const double dyaw = yawOf(delta) + params.odom_yaw_drift_rad_per_m * dist;
    Eigen::Isometry3d delta_est = planarPose(t.x(), t.y(), 0.0, dyaw);
    T_odom_base_est = T_odom_base_est * delta_est;
    T_odom_base_est.linear() =
        Eigen::AngleAxisd(yawOf(T_odom_base_est), Eigen::Vector3d::UnitZ()).toRotationMatrix();

    OdometrySample o;
    o.stamp_s = time();
    o.T_odom_base = T_odom_base_est;
    const Eigen::Vector3d v_world = toEigen(baseLinearVelocity());
    o.linear_velocity_base_mps = T_now.linear().transpose() * v_world;
    o.yaw_rate_rps = baseAngularVelocity().z();
    odom_queue.push_back(o);
  }

  void throttle() {
    if (params.real_time_factor <= 0.0) return;
    const auto now = std::chrono::steady_clock::now();
    if (!wall_started) {
      wall_started = true;
      wall_start = now;
      sim_time_at_wall_start = time();
      return;
    }
    const double target_wall_s = (time() - sim_time_at_wall_start) / params.real_time_factor;
    const auto target =
        wall_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                         std::chrono::duration<double>(target_wall_s));
    if (target > now) std::this_thread::sleep_until(target);
  }

  void appendRobot(std::vector<ColoredMesh>& out) const;
};

// ---- stalks
// --------------------------------------------------------------------------------------

// Root (and inter-segment) spring stiffness [N m/rad] that makes the bumper read the patch's
// push_force_N. Quasi-statically every stalk the plate bends pushes back in proportion to its
// stiffness, and the number bent at once is the stalk density times the bumper width times an
// engagement depth, so F = k * rho * w_bumper * c with c a dimensionless geometric factor
// (per unit stalk height it is engagement depth / lever arm), measured once at the shipped step
// and stalk geometry; test/sim/stalks_test.cpp checks the result against push_force_N.
double stalkRootStiffness(const WorldObject& o) {
  const double density_per_m2 = 1.0 / (o.stalk_spacing_m * o.stalk_spacing_m);
  return o.push_force_N / (density_per_m2 * kPlateSize.y() * kStalkForceFactor);
}

void Simulator::Impl::buildStalks(const WorldObject& o) {
  const Eigen::Isometry3d T =
      planarPose(o.position_m.x(), o.position_m.y(), o.position_m.z(), o.yaw_deg * kDegToRad);
  // The layout belongs to the world, not to the sensor noise: seeded from the object's name.
  std::seed_seq seq(o.name.begin(), o.name.end());
  std::mt19937 layout_rng(seq);
  std::uniform_real_distribution<double> jitter(-0.3 * o.stalk_spacing_m, 0.3 * o.stalk_spacing_m);
  std::uniform_int_distribution<std::size_t> pick(0, o.extra_colors.size());
  const double k = stalkRootStiffness(o);
  const double seg_len = o.size_m.z() / o.stalk_segments;
  const double radius = 0.5 * o.stalk_diameter_m;
  const int nx = std::max(1, static_cast<int>(std::floor(o.size_m.x() / o.stalk_spacing_m)));
  const int ny = std::max(1, static_cast<int>(std::floor(o.size_m.y() / o.stalk_spacing_m)));
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const double lx = (i + 0.5) * o.size_m.x() / nx - 0.5 * o.size_m.x() + jitter(layout_rng);
      const double ly = (j + 0.5) * o.size_m.y() / ny - 0.5 * o.size_m.y() + jitter(layout_rng);
      const std::size_t colour_index = pick(layout_rng);
      Stalk stalk;
      stalk.segment_length_m = seg_len;
      stalk.diameter_m = o.stalk_diameter_m;
      stalk.color = colour_index == 0 ? o.color : o.extra_colors[colour_index - 1];
      const Eigen::Vector3d root = T * Eigen::Vector3d(lx, ly, 0.0);
      btRigidBody* below = ground;
      btVector3 joint_in_below = toBt(root) - ground->getWorldTransform().getOrigin();
      for (int s = 0; s < o.stalk_segments; ++s) {
        const Eigen::Vector3d centre = root + Eigen::Vector3d(0, 0, (s + 0.5) * seg_len);
        auto shape = std::make_unique<btCapsuleShapeZ>(radius, std::max(0.0, seg_len - 2 * radius));
        btRigidBody* seg =
            addBody(std::move(shape), kStalkSegmentMass_kg,
                    planarPose(centre.x(), centre.y(), centre.z(), 0.0), kGroupStalk, kGroupRobot);
        // Stalks stand by their own stiffness; gravity would only turn them into inverted
        // pendulums and couple the calibration to their mass.
        seg->setFlags(seg->getFlags() | BT_DISABLE_WORLD_GRAVITY);
        seg->setGravity(btVector3(0, 0, 0));
        seg->setDamping(0.0, 0.8);
        seg->setFriction(0.3);
        btTransform frame_below, frame_seg;
        frame_below.setIdentity();
        frame_below.setOrigin(joint_in_below);
        frame_seg.setIdentity();
        frame_seg.setOrigin(btVector3(0, 0, -0.5 * seg_len));
        auto joint =
            std::make_unique<btGeneric6DofSpring2Constraint>(*below, *seg, frame_below, frame_seg);
        joint->setLinearLowerLimit(btVector3(0, 0, 0));
        joint->setLinearUpperLimit(btVector3(0, 0, 0));
        joint->setAngularLowerLimit(btVector3(-1.4, -1.4, 0));
        joint->setAngularUpperLimit(btVector3(1.4, 1.4, 0));
        for (int axis = 3; axis <= 4; ++axis) {
          joint->enableSpring(axis, true);
          joint->setStiffness(axis, k);
          joint->setDamping(axis, kStalkSpringDamping);
          joint->setEquilibriumPoint(axis, 0.0);
        }
        dynamics->addConstraint(joint.get(), true);
        constraints.push_back(std::move(joint));
        // At rest until the robot touches them (Bullet wakes them on contact).
        seg->setActivationState(ISLAND_SLEEPING);
        stalk.segments.push_back(seg);
        below = seg;
        joint_in_below = btVector3(0, 0, 0.5 * seg_len);
      }
      stalks.push_back(std::move(stalk));
    }
  }
}

void Simulator::Impl::appendRobot(std::vector<ColoredMesh>& out) const {
  ColoredMesh mesh;
  const Eigen::Isometry3d T = worldBase();
  const Rgb8 body_color{40, 40, 45};
  detail::appendBox(mesh, toEigen(plate->getWorldTransform()), kPlateSize, Rgb8{200, 30, 30});
  if (hexapod) {
    detail::appendBox(mesh, T,
                      Eigen::Vector3d(detail::MultibodyHexapod::kBaseLength_m,
                                      detail::MultibodyHexapod::kBaseWidth_m,
                                      detail::MultibodyHexapod::kBaseHeight_m),
                      body_color);
    std::vector<std::array<btVector3, 4>> legs;
    hexapod->legPoints(legs);
    for (const auto& p : legs) {
      for (int i = 0; i < 3; ++i) {
        detail::appendSegmentBox(mesh, toEigen(p[i]), toEigen(p[i + 1]), 0.02, body_color);
      }
    }
    out.push_back(std::move(mesh));
    return;
  }
  detail::appendBox(mesh, T, kTrunkSize - Eigen::Vector3d(0, 0.12, 0.04), body_color);
  // Six legs in a tripod gait: legs 0, 3, 4 swing while 1, 2, 5 stand, then the other way.
  const double lateral = 0.5 * kTrunkSize.y() - 0.06;
  for (int leg = 0; leg < 6; ++leg) {
    const double x = (leg / 2 - 1) * 0.11;
    const double side = (leg % 2 == 0) ? 1.0 : -1.0;
    const bool group_a = (leg == 0 || leg == 3 || leg == 4);
    const double phase = std::fmod(gait_phase + (group_a ? 0.0 : 0.5), 1.0);
    const double swing = phase < 0.5 ? std::sin(2.0 * M_PI * phase) : 0.0;
    const double stride = (phase < 0.5 ? (4.0 * phase - 1.0) : (3.0 - 4.0 * phase)) * 0.03;
    const Eigen::Vector3d hip(x, side * lateral, 0.0);
    const Eigen::Vector3d knee(x + 0.3 * stride, side * (lateral + 0.08), 0.04 + 0.03 * swing);
    const Eigen::Vector3d foot(x + stride, side * (lateral + 0.11),
                               -params.trunk_height_m + 0.01 + 0.04 * swing);
    detail::appendSegmentBox(mesh, T * hip, T * knee, 0.02, body_color);
    detail::appendSegmentBox(mesh, T * knee, T * foot, 0.015, body_color);
  }
  out.push_back(std::move(mesh));
}

// ---- public API
// ----------------------------------------------------------------------------------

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
  std::vector<BumperSample> out;
  out.swap(impl_->bumper_queue);
  return out;
}

std::vector<OdometrySample> Simulator::takeOdometrySamples() {
  std::vector<OdometrySample> out;
  out.swap(impl_->odom_queue);
  return out;
}

Eigen::Isometry3d Simulator::T_world_base() const { return impl_->worldBase(); }
Eigen::Isometry3d Simulator::T_world_odom() const { return impl_->T_world_odom; }
Eigen::Isometry3d Simulator::T_odom_base() const { return impl_->T_odom_base_est; }

Eigen::Isometry3d Simulator::T_base_camera_optical() const {
  const SimulatorParams& p = impl_->params;
  Eigen::Matrix3d R_body_optical;
  // Columns: optical x (right), y (down), z (forward) expressed in the camera body frame.
  R_body_optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(p.camera_pitch_down_deg * kDegToRad, Eigen::Vector3d::UnitY())
                   .toRotationMatrix() *
               R_body_optical;
  T.translation() = Eigen::Vector3d(p.camera_forward_m, 0.0, p.camera_height_m - p.trunk_height_m);
  return T;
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

void Simulator::collectSceneMeshes(std::vector<ColoredMesh>& out) const {
  out.insert(out.end(), impl_->static_meshes.begin(), impl_->static_meshes.end());
  for (const Cloth& cloth : impl_->cloths) {
    const btSoftBody* sb = cloth.body;
    ColoredMesh mesh;
    const int n = sb->m_nodes.size();
    mesh.vertices_world.resize(3, n);
    for (int i = 0; i < n; ++i) {
      const btVector3& x = sb->m_nodes[i].m_x;
      mesh.vertices_world.col(i) = Eigen::Vector3f(float(x.x()), float(x.y()), float(x.z()));
    }
    const btSoftBody::Node* first = &sb->m_nodes[0];
    mesh.triangles.reserve(6 * sb->m_faces.size());
    for (int f = 0; f < sb->m_faces.size(); ++f) {
      const btSoftBody::Face& face = sb->m_faces[f];
      const int a = static_cast<int>(face.m_n[0] - first);
      const int b = static_cast<int>(face.m_n[1] - first);
      const int c = static_cast<int>(face.m_n[2] - first);
      // Both sides: cloth is seen from either side of the doorway.
      mesh.triangles.insert(mesh.triangles.end(), {a, b, c, a, c, b});
      mesh.triangle_colors.push_back(cloth.color);
      mesh.triangle_colors.push_back(cloth.color);
    }
    out.push_back(std::move(mesh));
  }
  if (!impl_->stalks.empty()) {
    ColoredMesh mesh;
    for (const Stalk& s : impl_->stalks) {
      for (const btRigidBody* seg : s.segments) {
        const btTransform& t = seg->getWorldTransform();
        const btVector3 half = t.getBasis().getColumn(2) * (0.5 * s.segment_length_m);
        detail::appendSegmentBox(mesh, toEigen(t.getOrigin() - half), toEigen(t.getOrigin() + half),
                                 std::max(0.01, s.diameter_m), s.color);
      }
    }
    out.push_back(std::move(mesh));
  }
  if (impl_->params.include_robot_in_scene) impl_->appendRobot(out);
}

const WorldDescription& Simulator::world() const { return impl_->world; }
const SimulatorParams& Simulator::params() const { return impl_->params; }

double Simulator::clothMaxDisplacement_m(const std::string& name) const {
  for (const Cloth& cloth : impl_->cloths) {
    if (cloth.name != name) continue;
    double max_d = 0.0;
    for (int i = 0; i < cloth.body->m_nodes.size(); ++i) {
      max_d =
          std::max(max_d, (toEigen(cloth.body->m_nodes[i].m_x) - cloth.rest_positions[i]).norm());
    }
    return max_d;
  }
  throw std::invalid_argument("Simulator::clothMaxDisplacement_m: no cloth named '" + name + "'");
}

}  // namespace haptic_exploration::sim
