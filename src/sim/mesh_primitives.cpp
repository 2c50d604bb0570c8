#include "mesh_primitives.hpp"

#include <cmath>

namespace haptic_exploration::sim::detail {
namespace {

int addVertex(ColoredMesh& mesh, const Eigen::Vector3d& v) {
  const int index = static_cast<int>(mesh.vertices_world.cols());
  mesh.vertices_world.conservativeResize(3, index + 1);
  mesh.vertices_world.col(index) = v.cast<float>();
  return index;
}

void addTriangle(ColoredMesh& mesh, int a, int b, int c, Rgb8 color) {
  mesh.triangles.insert(mesh.triangles.end(), {a, b, c});
  mesh.triangle_colors.push_back(color);
}

}  // namespace

void appendBox(ColoredMesh& mesh, const Eigen::Isometry3d& T_world_box,
               const Eigen::Vector3d& size_m, Rgb8 color) {
  const int base = static_cast<int>(mesh.vertices_world.cols());
  mesh.vertices_world.conservativeResize(3, base + 8);
  writeBox(mesh, base, T_world_box, size_m, color);
}

void writeBox(ColoredMesh& mesh, int base, const Eigen::Isometry3d& T_world_box,
              const Eigen::Vector3d& size_m, Rgb8 color) {
  const Eigen::Vector3d h = 0.5 * size_m;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                                 (i & 4) ? h.z() : -h.z());
    mesh.vertices_world.col(base + i) = (T_world_box * corner).cast<float>();
  }
  // Faces as corner-bit quads, listed counter-clockwise seen from outside.
  static const int kQuads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6},   // -z, +z
                                   {0, 1, 5, 4}, {2, 6, 7, 3},   // -y, +y
                                   {0, 4, 6, 2}, {1, 3, 7, 5}};  // -x, +x
  for (const auto& q : kQuads) {
    addTriangle(mesh, base + q[0], base + q[1], base + q[2], color);
    addTriangle(mesh, base + q[0], base + q[2], base + q[3], color);
  }
}

void appendCylinder(ColoredMesh& mesh, const Eigen::Isometry3d& T_world_cyl, double radius_m,
                    double height_m, int segments, Rgb8 color) {
  const double hz = 0.5 * height_m;
  const int bottom_centre = addVertex(mesh, T_world_cyl * Eigen::Vector3d(0, 0, -hz));
  const int top_centre = addVertex(mesh, T_world_cyl * Eigen::Vector3d(0, 0, hz));
  const int ring = static_cast<int>(mesh.vertices_world.cols());
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * M_PI * i / segments;
    const double x = radius_m * std::cos(a);
    const double y = radius_m * std::sin(a);
    addVertex(mesh, T_world_cyl * Eigen::Vector3d(x, y, -hz));
    addVertex(mesh, T_world_cyl * Eigen::Vector3d(x, y, hz));
  }
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    const int b0 = ring + 2 * i, t0 = b0 + 1, b1 = ring + 2 * j, t1 = b1 + 1;
    addTriangle(mesh, b0, b1, t1, color);
    addTriangle(mesh, b0, t1, t0, color);
    addTriangle(mesh, top_centre, t0, t1, color);
    addTriangle(mesh, bottom_centre, b1, b0, color);
  }
}

void appendFloor(ColoredMesh& mesh, double size_m, double tile_m, Rgb8 color) {
  const int n = std::max(1, static_cast<int>(std::ceil(size_m / tile_m)));
  const double step = size_m / n;
  const double origin = -0.5 * size_m;
  const int base = static_cast<int>(mesh.vertices_world.cols());
  mesh.vertices_world.conservativeResize(3, base + (n + 1) * (n + 1));
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      mesh.vertices_world.col(base + j * (n + 1) + i) = Eigen::Vector3f(
          static_cast<float>(origin + i * step), static_cast<float>(origin + j * step), 0.0f);
    }
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int v00 = base + j * (n + 1) + i;
      const int v10 = v00 + 1, v01 = v00 + (n + 1), v11 = v01 + 1;
      addTriangle(mesh, v00, v10, v11, color);
      addTriangle(mesh, v00, v11, v01, color);
    }
  }
}

namespace {
// The pose of the box spanning a-b (local z along the segment), false if a = b.
bool segmentPose(const Eigen::Vector3d& a, const Eigen::Vector3d& b, Eigen::Isometry3d& T,
                 double& length) {
  const Eigen::Vector3d d = b - a;
  length = d.norm();
  if (length < 1e-9) return false;
  T = Eigen::Isometry3d::Identity();
  T.linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d / length).toRotationMatrix();
  T.translation() = 0.5 * (a + b);
  return true;
}
}  // namespace

void appendSegmentBox(ColoredMesh& mesh, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                      double width_m, Rgb8 color) {
  Eigen::Isometry3d T;
  double length = 0.0;
  if (!segmentPose(a, b, T, length)) return;
  appendBox(mesh, T, Eigen::Vector3d(width_m, width_m, length), color);
}

int writeSegmentBox(ColoredMesh& mesh, int base, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                    double width_m, Rgb8 color) {
  Eigen::Isometry3d T;
  double length = 0.0;
  if (!segmentPose(a, b, T, length)) return 0;
  writeBox(mesh, base, T, Eigen::Vector3d(width_m, width_m, length), color);
  return 8;
}

}  // namespace haptic_exploration::sim::detail
