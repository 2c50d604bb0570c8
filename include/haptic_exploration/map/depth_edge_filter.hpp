#pragma once
// Depth edges out of a camera frame before it reaches the map. Stereo depth is worst where depth
// jumps: a D435 puts flying pixels between a foreground edge and the background behind it (the
// block matcher's window straddles both), and its mismatches are isolated pixels whose
// disparity is off by a pixel or more. In a 2.5D map both are phantom obstacles: a flying pixel
// behind a box's top edge lies at about the box's height over floor cells, a mismatch on a wall
// moves a wall point metres along its ray. The filter works in inverse depth w = 1 / z, where a
// plane is an affine function of the pixel (u, v) whatever its slope, so a floor seen at a
// grazing angle is as smooth as a wall seen face on, and where stereo noise is nearly uniform.
// A pixel is removed when, measured in its own noise (ElevationMapParams' sigma(r) = a + b r^2,
// the model the map fuses with) times ElevationMapParams::depth_edge_sigmas, it
//   - has a 4-neighbour nearer than itself by more than that (the far side of a jump: flying
//     pixels and the background's rim), or
//   - bends: along a row or a column, w_left - 2 w + w_right exceeds it (both rims of an edge,
//     flying pixels anywhere between, a mismatch and the pixels beside it), or
//   - agrees with none of its valid 4-neighbours (a mismatch, a speckle in a hole);
// and then every 4-neighbour of a removed pixel goes too: a flying pixel close to the
// foreground's depth bends too little to be found, but the background pixel beside it does. So
// an edge costs about two pixels on either side and a mismatch its 3 x 3 block and a ring; a
// surface loses nothing away from its edges. On the simulated camera's frames (320 x 240, the
// D435 model with 1 % mismatches and 60 % flying edge pixels) that is about 11 % of the valid
// pixels, and the points more than 5 sigma off their surface fall from 1 % of the frame to 0.02 %.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "haptic_exploration/common/rgbd_frame.hpp"
#include "haptic_exploration/map/colored_point_cloud.hpp"
#include "haptic_exploration/map/elevation_map.hpp"

namespace haptic_exploration {

class DepthEdgeFilter {
 public:
  /// Uses params' noise model and depth_edge_sigmas (0: the filter removes nothing).
  /// @throw std::invalid_argument naming the bad field of params.
  explicit DepthEdgeFilter(const ElevationMapParams& params);

  bool enabled() const { return sigmas_ > 0.0f; }

  /// A depth image aligned to the camera of `intrinsics` (width x height, row-major, z [m]; 0 or
  /// non-finite = no return). Removed pixels become 0. Returns how many were removed.
  /// @throw std::invalid_argument if depth_m does not hold width * height pixels.
  std::size_t apply(std::vector<float>& depth_m, const CameraIntrinsics& intrinsics);

  /// An organised cloud (width x height points in the optical frame, z forward; NaN or z <= 0 =
  /// no return), e.g. realsense2_camera's with ordered_pc. Removed points become NaN.
  /// @throw std::invalid_argument if the cloud does not hold width * height points.
  std::size_t apply(ColoredPointCloud& organized, int width, int height);

 private:
  /// Sizes the padded buffers for width x height (a rim of one pixel with no return).
  void resize(int width, int height);
  /// Marks remove_ from inverse_ and variance_; returns the count.
  std::size_t mark();

  float sigmas_ = 0.0f;
  float sigma_base_m_ = 0.0f;
  float sigma_range2_per_m_ = 0.0f;
  int width_ = -1, height_ = -1;
  std::size_t stride_ = 0;                      ///< width + 2: the padded row
  std::vector<float> inverse_;                  ///< w = 1 / z per padded pixel, 0 = no return
  std::vector<float> variance_;                 ///< variance of w per padded pixel [1/m^2]
  std::vector<std::int32_t> bent_, near_side_;  ///< per axis: significant / and negative bend
  std::vector<std::int32_t> remove_, grown_;    ///< removed, and with its ring
  std::vector<float> ray_ratio_;                ///< r / z per pixel of the depth image
  double ray_fx_ = 0.0, ray_fy_ = 0.0, ray_cx_ = 0.0, ray_cy_ = 0.0;  ///< ray_ratio_'s camera
  int ray_width_ = -1;
};

}  // namespace haptic_exploration
