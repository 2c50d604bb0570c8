#pragma once
// Triangles of the simulated scene in the world frame, as the physics holds them at one instant:
// what the RGB-D camera renders. Rigid bodies and deforming cloth alike become a ColoredMesh.

#include <Eigen/Core>
#include <vector>

#include "haptic_exploration/common/rgb8.hpp"

namespace haptic_exploration::sim {

struct ColoredMesh {
  Eigen::Matrix3Xf vertices_world;  ///< [m], one vertex a column
  std::vector<int>
      triangles;  ///< 3 vertex indices per triangle (counter-clockwise seen from outside)
  std::vector<Rgb8> triangle_colors;  ///< one colour per triangle
};

}  // namespace haptic_exploration::sim
