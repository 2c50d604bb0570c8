#pragma once
// Triangle builders for the scene meshes the RGB-D camera renders (private to the sim target).

#include <Eigen/Geometry>

#include "haptic_exploration/sim/scene_mesh.hpp"

namespace haptic_exploration::sim::detail {

/// Appends a box of full extents `size_m` posed by T_world_box (12 triangles, outward CCW).
void appendBox(ColoredMesh& mesh, const Eigen::Isometry3d& T_world_box,
               const Eigen::Vector3d& size_m, Rgb8 color);

/// The same into storage sized beforehand: writes the 8 corners at vertices_world's columns
/// [base, base + 8) (which must exist) and appends the 12 triangles. A mesh of many boxes (the
/// grass, every camera frame) is sized once instead of reallocated per box.
void writeBox(ColoredMesh& mesh, int base, const Eigen::Isometry3d& T_world_box,
              const Eigen::Vector3d& size_m, Rgb8 color);

/// Appends a closed cylinder along its local z, centred at the origin of T_world_cyl.
void appendCylinder(ColoredMesh& mesh, const Eigen::Isometry3d& T_world_cyl, double radius_m,
                    double height_m, int segments, Rgb8 color);

/// Appends a horizontal floor quad split into tiles of at most `tile_m` (z = 0, facing up).
void appendFloor(ColoredMesh& mesh, double size_m, double tile_m, Rgb8 color);

/// Appends a box spanning the segment a-b with a square cross-section of side `width_m`.
void appendSegmentBox(ColoredMesh& mesh, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                      double width_m, Rgb8 color);
/// appendSegmentBox into storage sized beforehand (see writeBox). Returns the vertices written:
/// 8, or 0 for a segment of zero length (nothing is written).
int writeSegmentBox(ColoredMesh& mesh, int base, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                    double width_m, Rgb8 color);

}  // namespace haptic_exploration::sim::detail
