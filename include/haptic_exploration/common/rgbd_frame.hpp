#pragma once
// One RGB-D frame as a D435 driver delivers it: colour, depth aligned to colour, intrinsics,
// and the coloured point cloud in the camera optical frame (REP-103: z forward, x right, y down).

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "haptic_exploration/map/colored_point_cloud.hpp"

namespace haptic_exploration {

/// Pinhole intrinsics of the colour (and aligned depth) image, in pixels.
struct CameraIntrinsics {
  int width = 320;
  int height = 240;
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
};

struct RgbdFrame {
  double stamp_s = 0.0;  ///< sim time
  CameraIntrinsics intrinsics;
  std::vector<Rgb8> color;          ///< row-major, width*height
  std::vector<float> depth_m;       ///< row-major; 0 = no return (as realsense)
  ColoredPointCloud cloud_optical;  ///< valid pixels only
  Eigen::Isometry3d T_world_optical = Eigen::Isometry3d::Identity();  ///< ground-truth pose
};

}  // namespace haptic_exploration
