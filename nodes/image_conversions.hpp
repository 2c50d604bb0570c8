#pragma once
// The simulated RGB-D frame as realsense2_camera publishes it: rgb8 colour, 16UC1 depth in
// millimetres aligned to colour (0 = no return), and the pinhole camera_info of both.

#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/Header.h>

#include <vector>

#include "haptic_exploration/common/rgb8.hpp"
#include "haptic_exploration/common/rgbd_frame.hpp"

namespace haptic_exploration::nodes {

/// Row-major colour pixels as an rgb8 image.
/// @throw std::invalid_argument if color.size() != width * height.
sensor_msgs::Image toColorImage(const std::vector<Rgb8>& color, int width, int height,
                                const std_msgs::Header& header);
/// An rgb8 or bgr8 image as row-major colours.
/// @throw std::invalid_argument for another encoding or a data size that does not match.
std::vector<Rgb8> fromColorImage(const sensor_msgs::Image& msg);

/// Depth [m] (0 or non-finite = no return) as a 16UC1 image in millimetres, the realsense
/// aligned_depth_to_color convention; depths beyond 65.535 m saturate.
/// @throw std::invalid_argument if depth_m.size() != width * height.
sensor_msgs::Image toDepthImage(const std::vector<float>& depth_m, int width, int height,
                                const std_msgs::Header& header);
/// A 16UC1 [mm] or 32FC1 [m] depth image as depth [m] (0 = no return).
/// @throw std::invalid_argument for another encoding or a data size that does not match.
std::vector<float> fromDepthImage(const sensor_msgs::Image& msg);

/// Pinhole intrinsics as an undistorted ("plumb_bob", zero D) camera_info.
sensor_msgs::CameraInfo toCameraInfo(const CameraIntrinsics& intrinsics,
                                     const std_msgs::Header& header);
/// @throw std::invalid_argument if K is not a pinhole matrix (zero focal length).
CameraIntrinsics fromCameraInfo(const sensor_msgs::CameraInfo& msg);

}  // namespace haptic_exploration::nodes
