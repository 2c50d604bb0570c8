#pragma once
// The core's point-cloud type: what a PointCloud2 XYZRGB or the simulated RGB-D camera becomes
// before it reaches the map. Plain Eigen, no ROS or PCL.

#include <Eigen/Core>
#include <vector>

#include "haptic_exploration/common/rgb8.hpp"

namespace haptic_exploration {

/// Coloured points in one frame (the frame is the caller's to know, e.g. `cloud_sensor`).
/// Invariant: colors.size() == points.cols(). Points may be NaN (invalid depth pixels).
struct ColoredPointCloud {
  Eigen::Matrix3Xf points;   ///< [m], one point a column
  std::vector<Rgb8> colors;  ///< one colour per point

  Eigen::Index size() const { return points.cols(); }
  void resize(Eigen::Index n) {
    points.resize(3, n);
    colors.resize(static_cast<std::size_t>(n));
  }
};

}  // namespace haptic_exploration
