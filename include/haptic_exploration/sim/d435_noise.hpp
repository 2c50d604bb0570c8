#pragma once
// What an Intel RealSense D435 does to an exact depth frame: the error model of the simulated
// camera (RgbdCamera), and of the noisy frames the map tests and bench/map_bench fuse.
//   - axial noise along each pixel's ray, sigma(r) = a + b r^2 with r the range: the model
//     ElevationMapParams fuses with (noise_sigma_base_m, noise_sigma_range2_per_m);
//   - stereo mismatches: a share of the pixels whose disparity is off by up to a few pixels (the
//     heavy tail real frames show on weak texture), a depth error of z^2 dd / (f B);
//   - depth discontinuities: of the farther pixel of two neighbours whose depths jump, some give
//     no return (the left-right check fails where one imager sees what the other cannot) and some
//     are flying pixels, their depth anywhere between the foreground and the background;
//   - holes: round blobs of pixels without a return, anywhere in the frame;
//   - dark surfaces: a pixel whose colour luminance (OpenCV's RGB -> grey, Rec. 601 weights) is at
//     most dark_luminance_max returns nothing with probability dark_invalid_fraction: black
//     plastic, rubber and dark fabric absorb the projector's pattern and show no texture to
//     match. The scene meshes carry a colour and no material, so specular surfaces are not
//     modelled apart from what the mismatches and holes stand for.
// With test_support's values (test_support/d435_noise.hpp: b = 0.005, 1 % mismatches, 60 % flying
// edge pixels) about a quarter of a frame's points go through ElevationMap's rejection paths
// (outlier gate and top band, IntegrationStats::points_gated) on bench/map_bench's scene.
//
// Invalid pixels come out as depth 0 in a depth image and NaN in an organised cloud, as
// realsense2_camera delivers them. Deterministic: the same seed gives the same frame (SplitMix64
// and a fixed table of normal deviates, so the same on every platform).

#include <cstdint>
#include <string>
#include <vector>

#include "haptic_exploration/common/rgb8.hpp"
#include "haptic_exploration/common/rgbd_frame.hpp"
#include "haptic_exploration/map/colored_point_cloud.hpp"

namespace haptic_exploration::sim {

struct D435NoiseParams {
  /// false: frames stay exact (the tests of exact geometry switch it off).
  bool enabled = true;
  /// a of sigma(r) = a + b r^2 [m], as ElevationMapParams::noise_sigma_base_m.
  double sigma_base_m = 0.001;
  /// b [1/m]. Intel's stereo RMS error z^2 subpixel / (f B) (Grunnet-Jepsen et al., "Tuning
  /// depth cameras for best performance", D400 series) with subpixel 0.08, B = 50 mm and the
  /// f = 446.8 px of realsense2_camera's default 848 x 480 depth stream: 0.0036, so 4.6 mm at 1 m,
  /// 15 mm at 2 m, 59 mm at 4 m. ElevationMapParams' 0.005 is the same formula at 640 x 480, the
  /// bound the map fuses with (test_support's frames use it).
  double sigma_range2_per_m = 0.0036;
  /// Share of valid pixels with a disparity mismatch. The robot's side removes them before the
  /// map (DepthEdgeFilter, map/depth_edge_filter.hpp); without that the map turns wrong depths
  /// of the walls into phantom obstacles (docs/architecture.md, "Simulated camera").
  double mismatch_fraction = 0.01;
  double mismatch_max_px = 1.75;       ///< mismatch disparity error, uniform in +-[0.5, max] px
  double focal_baseline_px_m = 16.85;  ///< f B: 337 px x 0.050 m (D435 depth imager at 640x480)
  /// Two neighbouring pixels whose depths differ by more than this share of the nearer one form a
  /// depth edge; its farther pixel is an edge pixel.
  double edge_relative_jump = 0.10;
  /// Of the edge pixels: depth anywhere between the foreground and the background (removed
  /// before the map as the mismatches are).
  double edge_flying_fraction = 0.6;
  double edge_hole_fraction = 0.3;  ///< of the edge pixels: no return
  int hole_blobs = 60;              ///< round blobs of missing depth per frame
  /// Blob radius, uniform in [1, max] px with max = this x the image width (8 px at 640 px wide),
  /// so the holes cover the same share of the view at any resolution (~1.6%).
  double hole_max_radius_width_fraction = 0.0125;
  /// Grey level [0, 255] at or below which a pixel is dark; -1: no pixel is. Every material of
  /// the worlds is brighter (the purple curtains are at 72, wood at 104).
  int dark_luminance_max = 25;
  double dark_invalid_fraction = 0.9;  ///< of the dark pixels: no return

  /// Empty if valid, else a message naming the first bad field.
  std::string validate() const;
};

/// The config keys of D435NoiseParams (common/field_list.hpp).
template <class V>
void visitFields(V& v, D435NoiseParams& p) {
  v("enabled", p.enabled);
  v("sigma_base_m", p.sigma_base_m);
  v("sigma_range2_per_m", p.sigma_range2_per_m);
  v("mismatch_fraction", p.mismatch_fraction);
  v("mismatch_max_px", p.mismatch_max_px);
  v("focal_baseline_px_m", p.focal_baseline_px_m);
  v("edge_relative_jump", p.edge_relative_jump);
  v("edge_flying_fraction", p.edge_flying_fraction);
  v("edge_hole_fraction", p.edge_hole_fraction);
  v("hole_blobs", p.hole_blobs);
  v("hole_max_radius_width_fraction", p.hole_max_radius_width_fraction);
  v("dark_luminance_max", p.dark_luminance_max);
  v("dark_invalid_fraction", p.dark_invalid_fraction);
}

/// Applies the model of D435NoiseParams to frames. Holds reused buffers: not thread-safe, one
/// per thread. With enabled = false both apply() calls leave the frame as it is.
class D435Noise {
 public:
  /// @throws std::invalid_argument with params.validate()'s message.
  explicit D435Noise(D435NoiseParams params = {});

  const D435NoiseParams& params() const { return params_; }

  /// The depth image `depth_m` (width x height, row-major, z [m], 0 or non-finite = no return) as
  /// a D435 would return it, in place; invalid pixels become 0. range_per_depth[i] is r / z of
  /// pixel i (see rangePerDepth); `color` is the image aligned to the depth (empty: no pixel is
  /// dark). The same seed and input give the same output.
  /// @throws std::invalid_argument if the sizes do not match width x height.
  void apply(std::vector<float>& depth_m, int width, int height,
             const std::vector<float>& range_per_depth, const std::vector<Rgb8>& color,
             std::uint64_t seed);

  /// The organised cloud `exact` (width x height points, optical frame, NaN = no return) as a
  /// D435 would return it: each point moves along its ray; invalid points become NaN.
  /// @throws std::invalid_argument if exact does not hold width * height points.
  ColoredPointCloud apply(const ColoredPointCloud& exact, int width, int height,
                          std::uint64_t seed);

  /// r / z of each pixel of a pinhole camera: the norm of ((u - cx) / fx, (v - cy) / fy, 1).
  static std::vector<float> rangePerDepth(const CameraIntrinsics& intrinsics);

 private:
  D435NoiseParams params_;
  std::vector<float> across_;       ///< per pixel: the nearer depth across an edge, 0 if none
  std::vector<std::uint8_t> grey_;  ///< luminance of the colour image
  /// per pixel: the axial noise's N(0, 1) deviate as an index into the normal table, read in a
  /// pass of its own, where the table's cache misses overlap instead of stalling the draws
  std::vector<std::uint32_t> deviate_index_;
  std::vector<float> cloud_depth_;  ///< apply(cloud): z of each point
  std::vector<float> cloud_ratio_;  ///< apply(cloud): r / z of each point
};

}  // namespace haptic_exploration::sim
