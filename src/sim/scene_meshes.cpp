// The triangles the simulated RGB-D camera renders: the static meshes built with the world, each
// cloth's and stalk's current shape, and optionally the robot with its animated legs.

#include <array>
#include <cmath>

#include "mesh_primitives.hpp"
#include "simulator_impl.hpp"

namespace haptic_exploration::sim {

using detail::kPlateSize;
using detail::kTrunkSize;
using detail::toEigen;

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
                               -params.robot.base_height_m + 0.01 + 0.04 * swing);
    detail::appendSegmentBox(mesh, T * hip, T * knee, 0.02, body_color);
    detail::appendSegmentBox(mesh, T * knee, T * foot, 0.015, body_color);
  }
  out.push_back(std::move(mesh));
}

void Simulator::collectSceneMeshes(std::vector<ColoredMesh>& out) const {
  out.insert(out.end(), impl_->static_meshes.begin(), impl_->static_meshes.end());
  impl_->appendCloths(out);
  impl_->appendStalks(out);
  if (impl_->params.include_robot_in_scene) impl_->appendRobot(out);
}

}  // namespace haptic_exploration::sim
