#pragma once
// The small scene the TerrainModel and Explorer tests share: a noiseless cloud given directly in
// the map frame (identity sensor pose), a floor patch x in [0, 2], y in [-1, 1] at z = 0 and a
// 0.5 m tall wall of `wall_color` at x in [1.5, 1.6], and the bumper pose touching it.

#include <Eigen/Geometry>
#include <vector>

#include "haptic_exploration/common/rgb8.hpp"
#include "haptic_exploration/map/colored_point_cloud.hpp"

namespace haptic_exploration::test_scene {

const Rgb8 kFloor{150, 150, 145};
const Rgb8 kWood{140, 95, 55};
const Rgb8 kPurple{110, 40, 140};

inline ColoredPointCloud floorAndWall(Rgb8 wall_color) {
  std::vector<Eigen::Vector3f> pts;
  std::vector<Rgb8> cols;
  for (float x = 0.01f; x < 2.0f; x += 0.02f) {
    for (float y = -0.99f; y < 1.0f; y += 0.02f) {
      const bool wall = x >= 1.5f && x < 1.6f;
      pts.emplace_back(x, y, wall ? 0.5f : 0.0f);
      cols.push_back(wall ? wall_color : kFloor);
    }
  }
  ColoredPointCloud cloud;
  cloud.resize(static_cast<Eigen::Index>(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    cloud.points.col(static_cast<Eigen::Index>(i)) = pts[i];
    cloud.colors[i] = cols[i];
  }
  return cloud;
}

/// The bumper's pose at (x, y) on the floor [m].
inline Eigen::Isometry3d bumperAt(double x, double y) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, 0.05);
  return T;
}

}  // namespace haptic_exploration::test_scene
