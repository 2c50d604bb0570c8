#pragma once
// A depth image aligned to colour (realsense2_camera's aligned_depth_to_color) back-projected
// with the pinhole intrinsics of its camera_info into the coloured cloud the map integrates: the
// cloud realsense's pointcloud filter would publish, without running that filter on the camera
// host. The simulated camera builds its cloud with the same function.

#include <vector>

#include "haptic_exploration/common/rgb8.hpp"
#include "haptic_exploration/common/rgbd_frame.hpp"
#include "haptic_exploration/map/colored_point_cloud.hpp"

namespace haptic_exploration {

/// Pixel (u, v) with depth z > 0 becomes ((u - cx) z / fx, (v - cy) z / fy, z) in the optical
/// frame (REP-103: z forward, x right, y down), coloured by colour pixel (u, v). Depth 0 or
/// non-finite is no return and gives no point. `out` keeps its capacity between frames.
/// @throw std::invalid_argument if depth_m or color does not hold width * height pixels or the
///        focal lengths are not positive.
void projectDepthImage(const CameraIntrinsics& intrinsics, const std::vector<float>& depth_m,
                       const std::vector<Rgb8>& color, ColoredPointCloud& out);

/// The same back-projection as an organised cloud: width x height points in row-major pixel
/// order, NaN where there is no return (realsense2_camera's pointcloud with ordered_pc), so that
/// a consumer can still find a point's pixel neighbours (DepthEdgeFilter). Same throws.
void projectDepthImageOrganized(const CameraIntrinsics& intrinsics,
                                const std::vector<float>& depth_m, const std::vector<Rgb8>& color,
                                ColoredPointCloud& out);

}  // namespace haptic_exploration
