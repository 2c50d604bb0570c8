// The Bullet world: the dynamics world of either robot model, the ground (a thick box, with its
// floor mesh), the rigid objects (with their meshes), the robot's trunk or multibody hexapod and
// the bumper plate on its hinge.

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>

#include <cmath>

#include "haptic_exploration/world/world_limits.hpp"
#include "mesh_primitives.hpp"
#include "simulator_impl.hpp"

namespace haptic_exploration::sim {

using detail::kDegToRad;
using detail::kGravity;
using detail::kGroundFriction;
using detail::kGroupBumper;
using detail::kGroupCloth;
using detail::kGroupRobot;
using detail::kGroupStalk;
using detail::kGroupStatic;
using detail::kPlateMass_kg;
using detail::kPlateSize;
using detail::kTrunkSize;
using detail::planarPose;
using detail::toBt;
using world::ObjectKind;
using world::RigidShape;
using world::WorldObject;

btRigidBody* Simulator::Impl::addBody(std::unique_ptr<btCollisionShape> shape, double mass,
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

void Simulator::Impl::build() {
  // A description given through the API meets the loader's budgets too (world_limits.hpp).
  world::checkWorldLimits(world);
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
  // Bounding boxes of the active bodies only: the ground and rigid objects never move, and a
  // sleeping stalk or cloth does not move until it is woken (hundreds of stalks in a meadow).
  dynamics->setForceUpdateAllAabbs(false);
  btSoftBodyWorldInfo& info = softInfo();
  info.m_gravity = btVector3(0, 0, -kGravity);
  info.air_density = 1.2;
  info.water_density = 0;
  info.water_offset = 0;
  info.water_normal = btVector3(0, 0, 0);
  // The sparse SDF's 0.25 m default voxel lets cloth nodes pass through the 1 cm bumper plate.
  // At 1 cm a pushed curtain touches ~25k SDF cells in a mission; Bullet's default 2383 hash
  // buckets then chain ~10 cells deep and every node query walks them. A cell's distances are
  // a pure function of its shape and position, so the table size changes the cost of a query,
  // never its result. Cells are kept (no garbage collection: rebuilding one costs 64 GJK
  // queries) up to Bullet's clamp of 256k cells, where the SDF starts afresh.
  info.m_sparsesdf.Initialize(detail::kSdfHashBuckets);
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

void Simulator::Impl::buildRigid(const WorldObject& o) {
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

void Simulator::Impl::buildRobot() {
  const double yaw = world.robot_start_yaw_deg * kDegToRad;
  const Eigen::Isometry3d T_world_base =
      planarPose(world.robot_start_position_m.x(), world.robot_start_position_m.y(),
                 params.robot.base_height_m, yaw);
  const int robot_mask = kGroupStatic | kGroupStalk | kGroupCloth;
  if (params.robot_model == RobotModel::kMultibody) {
    detail::MultibodyHexapodConfig config;
    config.base_mass_kg = 0.5 * params.robot_mass_kg;
    config.leg_mass_kg = 0.5 * params.robot_mass_kg / detail::MultibodyHexapod::kLegs;
    config.body_height_m = params.robot.base_height_m;
    config.foot_friction = params.traction_coefficient / kGroundFriction;
    config.gait_cycle_s = params.gait_cycle_s;
    config.collision_group = kGroupRobot;
    config.collision_mask = robot_mask;
    hexapod = std::make_unique<detail::MultibodyHexapod>(soft_mb_world, toBt(T_world_base), config);
    buildPlate(T_world_base, robot_mask);
    hexapod->appendContactColliders(robot_colliders);
    robot_colliders.push_back(plate);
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
  robot_colliders = {trunk, plate};
  T_world_odom = T_world_base;
  T_world_base_at_last_odom = T_world_base;
}

void Simulator::Impl::buildPlate(const Eigen::Isometry3d& T_world_base, int robot_mask) {
  const Eigen::Isometry3d T_base_plate = nominalBasePlate();
  plate = addBody(std::make_unique<btBoxShape>(toBt(0.5 * kPlateSize)), kPlateMass_kg,
                  T_world_base * T_base_plate, kGroupRobot | kGroupBumper, robot_mask);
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
  const double L = params.robot.bumper_arm_length_m;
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

Eigen::Isometry3d Simulator::Impl::nominalBasePlate() const {
  // The description's bumper_link is the plate's front face; the body is its centre.
  Eigen::Isometry3d T = params.robot.T_base_bumper(0.0);
  T.translate(Eigen::Vector3d(-0.5 * kPlateSize.x(), 0.0, 0.0));
  return T;
}

}  // namespace haptic_exploration::sim
