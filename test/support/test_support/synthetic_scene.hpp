#pragma once
// Synthetic worlds with analytic ground truth for the map tests, the map benchmark and the map
// demo: a floor plane and axis-aligned coloured boxes, rendered by exact ray casting into the
// coloured point cloud a pinhole RGB-D camera (REP-103 optical frame) would deliver.

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "haptic_exploration/common/rgb8.hpp"
#include "haptic_exploration/common/rgbd_frame.hpp"
#include "haptic_exploration/map/colored_point_cloud.hpp"

namespace haptic_exploration::synthetic {

struct Box {
  Eigen::Vector3d min;
  Eigen::Vector3d max;
  Rgb8 color;
};

struct Scene {
  bool has_floor = true;
  double floor_z_m = 0.0;
  Rgb8 floor_color{200, 200, 200};
  std::vector<Box> boxes;

  /// Height of the top surface at (x, y): the analytic truth of a 2.5D map.
  double topHeight(double x, double y) const {
    double h = has_floor ? floor_z_m : -std::numeric_limits<double>::infinity();
    for (const Box& b : boxes) {
      if (x >= b.min.x() && x <= b.max.x() && y >= b.min.y() && y <= b.max.y())
        h = std::max(h, b.max.z());
    }
    return h;
  }
};

/// Intrinsics of a D435-like colour stream at width x height with the given horizontal FOV.
inline CameraIntrinsics intrinsics(int width = 640, int height = 480, double hfov_deg = 69.4) {
  CameraIntrinsics k;
  k.width = width;
  k.height = height;
  k.fx = 0.5 * width / std::tan(0.5 * hfov_deg * M_PI / 180.0);
  k.fy = k.fx;
  k.cx = 0.5 * width - 0.5;
  k.cy = 0.5 * height - 0.5;
  return k;
}

/// Pose of the optical frame (z forward, x right, y down) of a camera at position_world whose
/// forward axis has the given yaw (about world z) and pitch (positive looks down) [rad].
inline Eigen::Isometry3d cameraPose(const Eigen::Vector3d& position_world, double yaw_rad,
                                    double pitch_rad) {
  Eigen::Matrix3d R_body_optical;
  R_body_optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix() *
               R_body_optical;
  T.translation() = position_world;
  return T;
}

/// Distance along the unit ray (o, d) to the first surface, or +inf; sets color.
inline double castRay(const Scene& scene, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                      Rgb8& color) {
  double best = std::numeric_limits<double>::infinity();
  if (scene.has_floor && d.z() < 0.0 && o.z() > scene.floor_z_m) {
    best = (scene.floor_z_m - o.z()) / d.z();
    color = scene.floor_color;
  }
  for (const Box& b : scene.boxes) {
    double t0 = 0.0, t1 = best;
    bool hit = true;
    for (int a = 0; a < 3 && hit; ++a) {
      if (std::fabs(d[a]) < 1e-12) {
        hit = o[a] >= b.min[a] && o[a] <= b.max[a];
        continue;
      }
      double ta = (b.min[a] - o[a]) / d[a];
      double tb = (b.max[a] - o[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      hit = t0 <= t1;
    }
    if (hit && t0 > 1e-9 && t0 < best) {
      best = t0;
      color = b.color;
    }
  }
  return best;
}

struct RenderOptions {
  double max_range_m = 4.0;         ///< no return beyond (as the D435 reports 0 depth)
  bool keep_invalid = false;        ///< emit NaN points for pixels without a return
  double noise_sigma_base_m = 0.0;  ///< depth noise sigma = base + range2 * z^2 along the ray
  double noise_sigma_range2_per_m = 0.0;
  int pixel_stride = 1;  ///< render every n-th pixel in both directions
};

/// The coloured cloud the camera at T_world_optical sees, in the optical frame.
inline ColoredPointCloud render(const Scene& scene, const Eigen::Isometry3d& T_world_optical,
                                const CameraIntrinsics& k, const RenderOptions& options = {},
                                std::mt19937* rng = nullptr) {
  std::vector<Eigen::Vector3f> pts;
  std::vector<Rgb8> cols;
  pts.reserve(static_cast<std::size_t>(k.width) * k.height);
  cols.reserve(pts.capacity());
  std::normal_distribution<double> unit(0.0, 1.0);
  const Eigen::Vector3d o = T_world_optical.translation();
  const Eigen::Matrix3d R = T_world_optical.linear();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < k.height; v += options.pixel_stride) {
    for (int u = 0; u < k.width; u += options.pixel_stride) {
      const Eigen::Vector3d ray_optical((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      const Eigen::Vector3d d = (R * ray_optical).normalized();
      Rgb8 color;
      const double t = castRay(scene, o, d, color);
      Eigen::Vector3d p_optical = t * ray_optical.normalized();
      if (!(p_optical.z() <= options.max_range_m)) {
        if (options.keep_invalid) {
          pts.emplace_back(nan, nan, nan);
          cols.push_back({0, 0, 0});
        }
        continue;
      }
      if (rng != nullptr &&
          (options.noise_sigma_base_m > 0 || options.noise_sigma_range2_per_m > 0)) {
        const double z = p_optical.z();
        const double sigma = options.noise_sigma_base_m + options.noise_sigma_range2_per_m * z * z;
        p_optical *= (z + sigma * unit(*rng)) / z;
      }
      pts.push_back(p_optical.cast<float>());
      cols.push_back(color);
    }
  }
  ColoredPointCloud cloud;
  cloud.resize(static_cast<Eigen::Index>(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i)
    cloud.points.col(static_cast<Eigen::Index>(i)) = pts[i];
  cloud.colors = std::move(cols);
  return cloud;
}

}  // namespace haptic_exploration::synthetic
