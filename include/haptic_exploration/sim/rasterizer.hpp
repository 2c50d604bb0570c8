#pragma once
// CPU z-buffer rasteriser of coloured triangles into a pinhole image: the engine behind the
// simulated RGB-D camera (RgbdCamera). Kept separate so its geometry can be tested on its own.
//
// Pipeline per triangle: transform to the optical frame (REP-103: z forward, x right, y down),
// reject it when all three vertices lie outside one frustum plane, clip it against the near plane
// z = near_clip_m (Sutherland-Hodgman; a triangle crossing the plane becomes one or two triangles,
// never dropped), project, snap to 1/256 pixel, then fill with exact integer edge functions over
// its bounding box, one span per row, with a top-left-style tie-break so a pixel centre on an edge
// shared by two triangles is drawn by exactly one of them (no cracks, no double hits). Depth is
// perspective-correct: 1/z is affine in image coordinates, so it is stepped linearly along each
// span, with its coefficients taken from the triangle's 3D plane (exact at every pixel centre,
// unaffected by snapping and clipping), and the z-buffer keeps the largest 1/z (the nearest
// surface).
//
// Back faces are drawn: every triangle is two-sided. Cloth is seen from both sides, and a rigid
// closed mesh loses nothing because its front faces are nearer and win the depth test; the price
// is the back-face culling saving (about half of a closed mesh's triangles) that a one-sided
// renderer would have.

#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "haptic_exploration/common/rgb8.hpp"
#include "haptic_exploration/common/rgbd_frame.hpp"
#include "haptic_exploration/sim/scene_mesh.hpp"

namespace haptic_exploration::sim {

/// Directional light + ambient, Lambertian and two-sided: a triangle of colour c with unit normal
/// n is drawn as c * (ambient + diffuse * |n . toward_light|), clamped to 255. With `enabled` false
/// every triangle keeps its colour exactly.
struct RasterizerLight {
  bool enabled = true;
  Eigen::Vector3f toward_light_optical =
      Eigen::Vector3f(0.0f, -1.0f, 0.0f);  ///< unit, optical frame
  float ambient = 0.75f;                   ///< [0, 1] fraction of the colour that every face gets
  float diffuse = 0.25f;  ///< [0, 1] extra fraction for a face turned fully toward the light
};

/// Counters of the last frame (since clear()), for tests and benchmarks.
struct RasterizerStats {
  std::size_t triangles = 0;   ///< triangles submitted
  std::size_t culled = 0;      ///< rejected: all vertices outside one frustum plane
  std::size_t clipped = 0;     ///< crossed the near plane and were clipped
  std::size_t rasterized = 0;  ///< (sub-)triangles that reached the edge-function fill
  std::size_t invalid = 0;     ///< skipped: a vertex (or its projection) not finite
};

class Rasterizer {
 public:
  /// Smallest near-plane distance accepted [m]; nearer clip planes lose 1/z precision.
  static constexpr float kMinNearClipM = 1e-4f;

  /// @param intrinsics image size and pinhole parameters; pixel (u, v) is centred at image
  ///        coordinates (u, v) as in ROS/OpenCV (so a symmetric camera has cx = (width - 1) / 2).
  /// @param near_clip_m distance of the near clip plane in front of the camera [m].
  /// @throws std::invalid_argument if width/height <= 0, fx/fy <= 0 or not finite, or
  ///         near_clip_m < kMinNearClipM; the message names the field.
  Rasterizer(const CameraIntrinsics& intrinsics, float near_clip_m);

  /// Empties the z-buffer (1/z = 0: nothing) and paints the colour image with `background`.
  void clear(Rgb8 background);

  /// Draws every triangle of `mesh_world` seen from the camera whose pose is T_world_optical
  /// (the argument is its inverse, T_optical_world). Shading uses `light`. Triangles with a
  /// non-finite vertex (a diverged soft body) are skipped and counted in stats().invalid.
  /// @throws std::invalid_argument if the mesh is malformed (triangles not a multiple of 3,
  ///         a colour count that differs from the triangle count, an index out of range).
  void drawMesh(const ColoredMesh& mesh_world, const Eigen::Isometry3f& T_optical_world,
                const RasterizerLight& light);

  /// Draws one triangle given in the optical frame with its final (already shaded) colour.
  void drawTriangle(const Eigen::Vector3f& a_optical, const Eigen::Vector3f& b_optical,
                    const Eigen::Vector3f& c_optical, Rgb8 color);

  /// Row-major width*height inverse depth 1/z [1/m] of the nearest surface; 0 where nothing was
  /// drawn. (Also geometry nearer than any sensor minimum range is here: range limits are the
  /// camera's business.)
  const std::vector<float>& inverseDepth() const { return inverse_depth_; }
  /// Row-major width*height colour of the nearest surface (background where nothing was drawn).
  const std::vector<Rgb8>& color() const { return color_; }
  const RasterizerStats& stats() const { return stats_; }
  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  float nearClip() const { return near_clip_m_; }

 private:
  /// A vertex in the optical frame with its frustum outcode and, if in front of the near plane,
  /// its projection snapped to 1/256 pixel.
  struct Vertex {
    Eigen::Vector3f p;
    std::int64_t x = 0;  ///< fixed-point image u (pixel centre u <-> u * 256)
    std::int64_t y = 0;  ///< fixed-point image v
    float inv_z = 0.0f;
    std::uint8_t outcode = 0;
  };

  /// 1/z = du * u + dv * v + c over the image (u, v in pixels) for one triangle's plane.
  struct InverseDepthPlane {
    double du = 0.0, dv = 0.0, c = 0.0;
  };

  Vertex makeVertex(const Eigen::Vector3f& p_optical) const;
  void project(Vertex& v) const;
  void drawTriangle(const Vertex& a, const Vertex& b, const Vertex& c, Rgb8 color);
  void clipAndDraw(const Vertex& a, const Vertex& b, const Vertex& c, Rgb8 color,
                   const InverseDepthPlane& plane);
  void fill(const Vertex& a, const Vertex& b, const Vertex& c, Rgb8 color,
            const InverseDepthPlane& plane);

  CameraIntrinsics intrinsics_;
  float near_clip_m_ = 0.0f;
  // Frustum side planes through the optical centre, as bounds on x/z and y/z (widened by two
  // pixels so culling can only be conservative).
  float min_x_over_z_ = 0.0f, max_x_over_z_ = 0.0f, min_y_over_z_ = 0.0f, max_y_over_z_ = 0.0f;
  std::vector<float> inverse_depth_;
  std::vector<Rgb8> color_;
  std::vector<Vertex> vertices_;  ///< per-mesh scratch, reused across meshes and frames
  RasterizerStats stats_;
};

}  // namespace haptic_exploration::sim
