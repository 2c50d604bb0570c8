// Compliant stalks (vegetation, Section 5.3): chains of capsule segments on angular springs whose
// stiffness makes the bumper read the patch's push_force_N.

#include "stalks.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "mesh_primitives.hpp"
#include "simulator_impl.hpp"

namespace haptic_exploration::sim {

using detail::kDegToRad;
using detail::kGroupBumper;
using detail::kGroupStalk;
using detail::kPlateSize;
using detail::kStalkForceFactor;
using detail::planarPose;
using detail::Stalk;
using detail::stalkRootStiffness;
using detail::toBt;
using detail::toEigen;
using world::WorldObject;

namespace {

constexpr double kStalkSegmentMass_kg = 0.003;
constexpr double kStalkSpringDamping = 0.0005;  // [N m s/rad]
// Robot centre to a stalk's root [m]. The plate's far corner is 0.25 m from the centre and the
// check runs every 8 steps (27 ms, 8 mm at the 0.3 m/s top speed): a stalk is back in the world
// long before the plate can reach it.
constexpr double kStalkWakeDistance_m = 0.7;
constexpr double kStalkParkDistance_m = 0.9;

}  // namespace

namespace detail {

double stalkRootStiffness(const world::WorldObject& o) {
  const double density_per_m2 = 1.0 / (o.stalk_spacing_m * o.stalk_spacing_m);
  return o.push_force_N / (density_per_m2 * kPlateSize.y() * kStalkForceFactor);
}

}  // namespace detail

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
      stalk.root_xy = root.head<2>();
      btRigidBody* below = ground;
      btVector3 joint_in_below = toBt(root) - ground->getWorldTransform().getOrigin();
      for (int s = 0; s < o.stalk_segments; ++s) {
        const Eigen::Vector3d centre = root + Eigen::Vector3d(0, 0, (s + 0.5) * seg_len);
        auto shape = std::make_unique<btCapsuleShapeZ>(radius, std::max(0.0, seg_len - 2 * radius));
        btRigidBody* seg =
            addBody(std::move(shape), kStalkSegmentMass_kg,
                    planarPose(centre.x(), centre.y(), centre.z(), 0.0), kGroupStalk, kGroupBumper);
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
        // Bending about x and y up to 80 deg; the twist about the stalk's own axis is free (lower
        // above upper): a locked twist couples into the bending of the x-y-z Euler decomposition
        // and makes a stalk pushed at 40 deg to the x axis read a third of one pushed along it.
        joint->setAngularLowerLimit(btVector3(-1.4, -1.4, 1));
        joint->setAngularUpperLimit(btVector3(1.4, 1.4, -1));
        for (int axis = 3; axis <= 4; ++axis) {
          joint->enableSpring(axis, true);
          joint->setStiffness(axis, k);
          joint->setDamping(axis, kStalkSpringDamping);
          joint->setEquilibriumPoint(axis, 0.0);
        }
        dynamics->addConstraint(joint.get(), true);
        stalk.joints.push_back(joint.get());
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

void Simulator::Impl::updateStalkParking() {
  const Eigen::Vector2d robot = toEigen(baseTransform().getOrigin()).head<2>();
  for (Stalk& stalk : stalks) {
    const double distance = (stalk.root_xy - robot).norm();
    if (stalk.parked && distance < kStalkWakeDistance_m) {
      for (btRigidBody* seg : stalk.segments) {
        dynamics->addRigidBody(seg, kGroupStalk, kGroupBumper);
        seg->setActivationState(ISLAND_SLEEPING);
      }
      for (btTypedConstraint* joint : stalk.joints) dynamics->addConstraint(joint, true);
      stalk.parked = false;
    } else if (!stalk.parked && distance > kStalkParkDistance_m) {
      // Only a stalk Bullet has put to sleep (at rest for 2 s) is parked: it is where its
      // springs hold it, so leaving the world changes nothing until the robot returns.
      const bool asleep = std::none_of(stalk.segments.begin(), stalk.segments.end(),
                                       [](const btRigidBody* seg) { return seg->isActive(); });
      if (!asleep) continue;
      for (btTypedConstraint* joint : stalk.joints) dynamics->removeConstraint(joint);
      for (btRigidBody* seg : stalk.segments) dynamics->removeRigidBody(seg);
      stalk.parked = true;
    }
  }
}

void Simulator::Impl::appendStalks(std::vector<ColoredMesh>& out) const {
  if (stalks.empty()) return;
  // Sized once for every segment (a few thousand boxes each frame).
  std::size_t segments = 0;
  for (const Stalk& s : stalks) segments += s.segments.size();
  ColoredMesh mesh;
  mesh.vertices_world.resize(3, static_cast<Eigen::Index>(8 * segments));
  mesh.triangles.reserve(36 * segments);
  mesh.triangle_colors.reserve(12 * segments);
  int vertices = 0;
  for (const Stalk& s : stalks) {
    for (const btRigidBody* seg : s.segments) {
      const btTransform& t = seg->getWorldTransform();
      const btVector3 half = t.getBasis().getColumn(2) * (0.5 * s.segment_length_m);
      vertices += detail::writeSegmentBox(mesh, vertices, toEigen(t.getOrigin() - half),
                                          toEigen(t.getOrigin() + half),
                                          std::max(0.01, s.diameter_m), s.color);
    }
  }
  if (vertices < mesh.vertices_world.cols()) mesh.vertices_world.conservativeResize(3, vertices);
  out.push_back(std::move(mesh));
}

}  // namespace haptic_exploration::sim
