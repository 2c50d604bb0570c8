#pragma once
// Simulated forward RGB-D camera like an Intel RealSense D435 (issue 5, "Camera"): a CPU z-buffer
// rasteriser of the scene's triangles (see rasterizer.hpp) gives the colour image and the depth
// aligned to it; range limits and the D435's errors follow (d435_noise.hpp: range-dependent
// noise, invalid and flying pixels at depth edges, holes, no return on dark surfaces); the coloured
// point cloud is the back-projection of the valid depth pixels in the optical frame, so a pixel
// without a return reads depth 0 and gives no point, as realsense2_camera's.
//
// Use with the simulator, every camera.period_s() of sim time:
//   RgbdCamera camera(params);
//   RgbdFrame frame;                     // reused: no per-frame allocation of the images
//   std::vector<ColoredMesh> scene;
//   scene.clear();
//   sim.collectSceneMeshes(scene);       // world-frame triangles, cloth as deformed now
//   camera.render(scene, sim.cameraPose(), sim.time(), frame);
// camera_info: K = [fx 0 cx; 0 fy cy; 0 0 1] from intrinsics(), no distortion.

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "haptic_exploration/common/field_list.hpp"
#include "haptic_exploration/common/rgb8.hpp"
#include "haptic_exploration/common/rgbd_frame.hpp"
#include "haptic_exploration/sim/d435_noise.hpp"
#include "haptic_exploration/sim/rasterizer.hpp"
#include "haptic_exploration/sim/scene_mesh.hpp"

namespace haptic_exploration::sim {

struct RgbdCameraParams {
  int width = 320;                   ///< [px] image columns (D435 colour stream 320x240 mode)
  int height = 240;                  ///< [px] image rows
  double horizontal_fov_deg = 87.0;  ///< D435 depth FoV 87 x 58 deg; fx = (width/2) / tan(hfov/2)
  double vertical_fov_deg = 58.0;    ///< fy = (height/2) / tan(vfov/2)
  /// Depth returns with z outside [min_range_m, max_range_m] read 0 (no return), as the D435's
  /// MinZ at its default resolution (~0.2 m) and the 4 m the issue asks for. Nearer geometry is
  /// still drawn (it occludes and has colour), it just gives no depth.
  double min_range_m = 0.2;
  double max_range_m = 4.0;
  double rate_Hz = 5.0;  ///< [Hz] frame rate; the simulator decides when to render
  /// What a D435 does to the exact depth (sim/d435_noise.hpp): axial noise sigma(r) = a + b r^2
  /// as the map models it, stereo mismatches, no return and flying pixels at depth edges, hole
  /// blobs, no return on dark surfaces. On by default; noise.enabled = false gives exact frames.
  D435NoiseParams noise{};
  /// Geometry nearer than this plane is clipped away (not drawn at all) [m]; must be in
  /// [1e-4, min_range_m]. Triangles crossing it are clipped, never dropped.
  double near_clip_m = 0.01;
  /// Lighting: one directional light plus ambient, two-sided Lambertian, so one material varies a
  /// little with surface orientation, as it does in a real image: colour * (ambient + diffuse *
  /// |cos(angle between the face normal and the light)|). With the defaults a face turned to the
  /// light keeps its colour, a face edge-on to it is 25% darker; a floor under the default light
  /// gets 0.98, an axis-aligned wall 0.80-0.82. false keeps every triangle's colour exactly.
  bool lighting_enabled = true;
  Eigen::Vector3d light_direction_world = Eigen::Vector3d(0.3, 0.2, -1.0);  ///< light travel, world
  double ambient = 0.75;                                                    ///< [0, 1]
  double diffuse = 0.25;                                                    ///< [0, 1]
  Rgb8 background_color{0, 0, 0};  ///< colour of pixels that see no triangle
  std::uint32_t seed = 1;          ///< noise seed: same seed, same frames
  /// render() back-projects the valid pixels into RgbdFrame::cloud_optical. A consumer that
  /// filters the depth image first and projects it itself (the mission tool, with the map's
  /// DepthEdgeFilter) turns this off and gets an empty cloud. Not a config key.
  bool project_cloud = true;

  /// Empty if valid, else a message naming the first bad field.
  std::string validate() const;
};

/// The config keys of RgbdCameraParams (common/field_list.hpp).
template <class V>
void visitFields(V& v, RgbdCameraParams& p) {
  v("width", p.width);
  v("height", p.height);
  v("horizontal_fov_deg", p.horizontal_fov_deg);
  v("vertical_fov_deg", p.vertical_fov_deg);
  v("min_range_m", p.min_range_m);
  v("max_range_m", p.max_range_m);
  v("rate_Hz", p.rate_Hz);
  v("near_clip_m", p.near_clip_m);
  v("lighting_enabled", p.lighting_enabled);
  v("ambient", p.ambient);
  v("diffuse", p.diffuse);
  v("seed", p.seed);
  visitNamespace(v, "noise", p.noise);
}

/// Renders RGB-D frames of a triangle scene. Not thread-safe (holds reused buffers); one camera per
/// thread. Deterministic: two cameras with the same params rendering the same sequence of calls
/// produce bit-identical frames; the noise of frame k depends on the seed and on k.
class RgbdCamera {
 public:
  /// @throws std::invalid_argument with params.validate()'s message.
  explicit RgbdCamera(RgbdCameraParams params = {});

  const RgbdCameraParams& params() const { return params_; }
  /// fx = (width/2) / tan(hfov/2), fy = (height/2) / tan(vfov/2), cx = (width-1)/2,
  /// cy = (height-1)/2: pixel (u, v) is centred at image coordinate (u, v) (ROS/OpenCV).
  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  /// Time between frames [s] = 1 / rate_Hz.
  double period_s() const { return 1.0 / params_.rate_Hz; }

  /// Renders the scene seen from the optical frame at T_world_optical (REP-103: z forward, x right,
  /// y down). Depth is z (not range along the ray), as RealSense's aligned depth.
  /// @throws std::invalid_argument if a mesh is malformed (names scene_world[i] and the field).
  RgbdFrame render(const std::vector<ColoredMesh>& scene_world,
                   const Eigen::Isometry3d& T_world_optical, double stamp_s);
  /// Same, into `out`, reusing its storage: colour and depth never reallocate once sized; the
  /// cloud's Eigen matrix reallocates only when the number of valid pixels changes (Eigen
  /// matrices have no spare capacity).
  void render(const std::vector<ColoredMesh>& scene_world, const Eigen::Isometry3d& T_world_optical,
              double stamp_s, RgbdFrame& out);

  /// Counters of the last render (triangles culled, clipped, rasterised).
  const RasterizerStats& lastStats() const { return rasterizer_.stats(); }

 private:
  RgbdCameraParams params_;
  CameraIntrinsics intrinsics_;
  Rasterizer rasterizer_;
  D435Noise noise_;
  std::vector<float> range_per_depth_;  ///< r / z of each pixel, for the noise
  std::uint64_t frame_count_ = 0;
};

}  // namespace haptic_exploration::sim
