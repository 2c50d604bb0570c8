#include "haptic_exploration/common/depth_projection.hpp"

#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>

namespace haptic_exploration {

namespace {

void checkImages(const CameraIntrinsics& intrinsics, const std::vector<float>& depth_m,
                 const std::vector<Rgb8>& color) {
  const int width = intrinsics.width;
  const int height = intrinsics.height;
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("projectDepthImage: intrinsics width and height must be > 0");
  }
  if (!(intrinsics.fx > 0.0 && intrinsics.fy > 0.0)) {
    throw std::invalid_argument("projectDepthImage: intrinsics fx and fy must be > 0");
  }
  const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (depth_m.size() != pixels || color.size() != pixels) {
    throw std::invalid_argument("projectDepthImage: " + std::to_string(width) + " x " +
                                std::to_string(height) + " intrinsics, but " +
                                std::to_string(depth_m.size()) + " depth and " +
                                std::to_string(color.size()) + " colour pixels");
  }
}

}  // namespace

void projectDepthImage(const CameraIntrinsics& intrinsics, const std::vector<float>& depth_m,
                       const std::vector<Rgb8>& color, ColoredPointCloud& out) {
  checkImages(intrinsics, depth_m, color);
  const int width = intrinsics.width;
  const int height = intrinsics.height;
  std::size_t valid = 0;
  for (const float z : depth_m) valid += (z > 0.0f && std::isfinite(z)) ? 1 : 0;
  if (out.points.cols() != static_cast<Eigen::Index>(valid)) {
    out.points.resize(3, static_cast<Eigen::Index>(valid));
  }
  out.colors.resize(valid);

  const float inv_fx = static_cast<float>(1.0 / intrinsics.fx);
  const float inv_fy = static_cast<float>(1.0 / intrinsics.fy);
  const float cx = static_cast<float>(intrinsics.cx);
  const float cy = static_cast<float>(intrinsics.cy);
  float* point = out.points.data();
  std::size_t k = 0;
  for (int v = 0; v < height; ++v) {
    const float y_over_z = (static_cast<float>(v) - cy) * inv_fy;
    const std::size_t row = static_cast<std::size_t>(v) * static_cast<std::size_t>(width);
    for (int u = 0; u < width; ++u) {
      const float z = depth_m[row + static_cast<std::size_t>(u)];
      if (!(z > 0.0f && std::isfinite(z))) continue;
      point[0] = (static_cast<float>(u) - cx) * inv_fx * z;
      point[1] = y_over_z * z;
      point[2] = z;
      point += 3;
      out.colors[k++] = color[row + static_cast<std::size_t>(u)];
    }
  }
}

void projectDepthImageOrganized(const CameraIntrinsics& intrinsics,
                                const std::vector<float>& depth_m, const std::vector<Rgb8>& color,
                                ColoredPointCloud& out) {
  checkImages(intrinsics, depth_m, color);
  const int width = intrinsics.width;
  const int height = intrinsics.height;
  const auto pixels = static_cast<Eigen::Index>(depth_m.size());
  if (out.points.cols() != pixels) out.points.resize(3, pixels);
  out.colors.assign(color.begin(), color.end());
  const float inv_fx = static_cast<float>(1.0 / intrinsics.fx);
  const float inv_fy = static_cast<float>(1.0 / intrinsics.fy);
  const float cx = static_cast<float>(intrinsics.cx);
  const float cy = static_cast<float>(intrinsics.cy);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  float* point = out.points.data();
  for (int v = 0; v < height; ++v) {
    const float y_over_z = (static_cast<float>(v) - cy) * inv_fy;
    const std::size_t row = static_cast<std::size_t>(v) * static_cast<std::size_t>(width);
    for (int u = 0; u < width; ++u, point += 3) {
      const float z = depth_m[row + static_cast<std::size_t>(u)];
      if (!(z > 0.0f && std::isfinite(z))) {
        point[0] = point[1] = point[2] = nan;
        continue;
      }
      point[0] = (static_cast<float>(u) - cx) * inv_fx * z;
      point[1] = y_over_z * z;
      point[2] = z;
    }
  }
}

}  // namespace haptic_exploration
