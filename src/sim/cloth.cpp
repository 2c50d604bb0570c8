// Cloth curtains: btSoftBody patches pinned along their top edge, put to sleep while settled
// and clear of the robot, rendered as their current deformed mesh.

#include <BulletSoftBody/btSoftBodyHelpers.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "simulator_impl.hpp"

namespace haptic_exploration::sim {

using detail::Cloth;
using detail::kDegToRad;
using detail::kGroupCloth;
using detail::kGroupRobot;
using detail::kGroupStatic;
using detail::planarPose;
using detail::toBt;
using detail::toEigen;
using world::WorldObject;

namespace {

// Cloth material (calibrated at physics_step_s = 1/300 s, see docs/performance.md).
constexpr double kClothMargin_m = 0.01;
constexpr double kClothLinkStiffness = 0.8;
constexpr double kClothDamping = 0.02;
constexpr double kClothFriction = 0.2;
constexpr int kClothIterations = 4;

// A settled curtain the robot is not near is put to sleep (Bullet then skips its integration,
// like rigid-body island sleeping). Near = the gap between the bounding boxes of the robot's
// parts (trunk or base and feet, bumper plate) and of the curtain. The curtain wakes at a gap
// the robot needs at least kClothWakeLead_s to close at max_speed_mps (checked every 8 physics
// steps, 27 ms), and sleeps again once settled with the robot kClothSleepHysteresis_m further.
constexpr double kClothWakeLead_s = 0.5;
constexpr double kClothWakeMargin_m = 0.1;
constexpr double kClothSleepHysteresis_m = 0.15;
constexpr double kClothSleepSpeed_mps = 0.01;  // every node slower than this to sleep
// (and never in the first simulated second, in which the freshly built sheet settles)

// Distance between two axis-aligned boxes (0 if they overlap).
double boxGap(const btVector3& a_lo, const btVector3& a_hi, const btVector3& b_lo,
              const btVector3& b_hi) {
  btVector3 separation = (b_lo - a_hi);
  separation.setMax(a_lo - b_hi);
  separation.setMax(btVector3(0, 0, 0));
  return separation.length();
}

}  // namespace

void Simulator::Impl::buildCloth(const WorldObject& o) {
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
  btSoftBody* sb = btSoftBodyHelpers::CreatePatch(softInfo(), c00, c10, c01, c11, nx, nz, 0, true);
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
  for (int i = 0; i < sb->m_nodes.size(); ++i) {
    cloth.rest_positions.push_back(toEigen(sb->m_nodes[i].m_x));
  }
  cloths.push_back(std::move(cloth));
}

void Simulator::Impl::updateClothSleep() {
  if (cloths.empty()) return;
  const double wake_gap = kClothWakeMargin_m + kClothWakeLead_s * params.max_speed_mps;
  const double sleep_gap = wake_gap + kClothSleepHysteresis_m;
  btVector3 robot_lo, robot_hi;
  robotBounds(robot_lo, robot_hi);
  for (Cloth& cloth : cloths) {
    btVector3 cloth_lo, cloth_hi;
    cloth.body->getAabb(cloth_lo, cloth_hi);
    const double gap = boxGap(robot_lo, robot_hi, cloth_lo, cloth_hi);
    if (cloth.sleeping && gap < wake_gap) {
      cloth.sleeping = false;
      cloth.body->forceActivationState(DISABLE_DEACTIVATION);
    } else if (!cloth.sleeping && gap > sleep_gap && time() > 1.0) {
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

void Simulator::Impl::appendCloths(std::vector<ColoredMesh>& out) const {
  for (const Cloth& cloth : cloths) {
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
}

namespace {

const Cloth& clothNamed(const std::vector<Cloth>& cloths, const std::string& name,
                        const char* caller) {
  for (const Cloth& cloth : cloths) {
    if (cloth.name == name) return cloth;
  }
  throw std::invalid_argument(std::string("Simulator::") + caller + ": no cloth named '" + name +
                              "'");
}

}  // namespace

bool Simulator::clothAsleep(const std::string& name) const {
  return clothNamed(impl_->cloths, name, "clothAsleep").sleeping;
}

double Simulator::clothMaxDisplacement_m(const std::string& name) const {
  const Cloth& cloth = clothNamed(impl_->cloths, name, "clothMaxDisplacement_m");
  double max_d = 0.0;
  for (int i = 0; i < cloth.body->m_nodes.size(); ++i) {
    max_d = std::max(max_d, (toEigen(cloth.body->m_nodes[i].m_x) - cloth.rest_positions[i]).norm());
  }
  return max_d;
}

}  // namespace haptic_exploration::sim
