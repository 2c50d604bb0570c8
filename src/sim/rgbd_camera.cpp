#include "haptic_exploration/sim/rgbd_camera.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "haptic_exploration/common/depth_projection.hpp"

namespace haptic_exploration::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
const RgbdCameraParams& validated(const RgbdCameraParams& params) {
  const std::string error = params.validate();
  if (!error.empty()) throw std::invalid_argument("RgbdCameraParams: " + error);
  return params;
}

CameraIntrinsics makeIntrinsics(const RgbdCameraParams& p) {
  CameraIntrinsics k;
  k.width = p.width;
  k.height = p.height;
  k.fx = 0.5 * p.width / std::tan(0.5 * p.horizontal_fov_deg * kPi / 180.0);
  k.fy = 0.5 * p.height / std::tan(0.5 * p.vertical_fov_deg * kPi / 180.0);
  k.cx = 0.5 * (p.width - 1);
  k.cy = 0.5 * (p.height - 1);
  return k;
}

}  // namespace

std::string RgbdCameraParams::validate() const {
  std::ostringstream msg;
  const auto finite = [](double v) { return std::isfinite(v); };
  if (width <= 0 || width > 16384) {
    msg << "width = " << width << " must be in [1, 16384]";
  } else if (height <= 0 || height > 16384) {
    msg << "height = " << height << " must be in [1, 16384]";
  } else if (!(horizontal_fov_deg > 0.0 && horizontal_fov_deg < 180.0)) {
    msg << "horizontal_fov_deg = " << horizontal_fov_deg << " must be in (0, 180)";
  } else if (!(vertical_fov_deg > 0.0 && vertical_fov_deg < 180.0)) {
    msg << "vertical_fov_deg = " << vertical_fov_deg << " must be in (0, 180)";
  } else if (!(min_range_m > 0.0) || !finite(min_range_m)) {
    msg << "min_range_m = " << min_range_m << " must be positive and finite";
  } else if (!(max_range_m > min_range_m) || !finite(max_range_m)) {
    msg << "max_range_m = " << max_range_m
        << " must be finite and greater than min_range_m = " << min_range_m;
  } else if (!(rate_Hz > 0.0) || !finite(rate_Hz)) {
    msg << "rate_Hz = " << rate_Hz << " must be positive and finite";
  } else if (!(near_clip_m >= Rasterizer::kMinNearClipM && near_clip_m <= min_range_m)) {
    msg << "near_clip_m = " << near_clip_m << " must be in [" << Rasterizer::kMinNearClipM
        << ", min_range_m = " << min_range_m << "]";
  } else if (!light_direction_world.allFinite() || !(light_direction_world.norm() > 0.0)) {
    msg << "light_direction_world must be a finite non-zero vector";
  } else if (!(ambient >= 0.0 && ambient <= 1.0)) {
    msg << "ambient = " << ambient << " must be in [0, 1]";
  } else if (!(diffuse >= 0.0 && diffuse <= 1.0)) {
    msg << "diffuse = " << diffuse << " must be in [0, 1]";
  } else if (const std::string m = noise.validate(); !m.empty()) {
    msg << "noise/" << m;
  }
  return msg.str();
}

RgbdCamera::RgbdCamera(RgbdCameraParams params)
    : params_(validated(params)),
      intrinsics_(makeIntrinsics(params_)),
      rasterizer_(intrinsics_, static_cast<float>(params_.near_clip_m)),
      noise_(params_.noise),
      range_per_depth_(params_.noise.enabled ? D435Noise::rangePerDepth(intrinsics_)
                                             : std::vector<float>{}) {}

RgbdFrame RgbdCamera::render(const std::vector<ColoredMesh>& scene_world,
                             const Eigen::Isometry3d& T_world_optical, double stamp_s) {
  RgbdFrame frame;
  render(scene_world, T_world_optical, stamp_s, frame);
  return frame;
}

void RgbdCamera::render(const std::vector<ColoredMesh>& scene_world,
                        const Eigen::Isometry3d& T_world_optical, double stamp_s, RgbdFrame& out) {
  const Eigen::Isometry3f T_optical_world = T_world_optical.inverse().cast<float>();
  RasterizerLight light;
  light.enabled = params_.lighting_enabled;
  light.toward_light_optical =
      -(T_optical_world.linear() * params_.light_direction_world.normalized().cast<float>());
  light.ambient = static_cast<float>(params_.ambient);
  light.diffuse = static_cast<float>(params_.diffuse);

  rasterizer_.clear(params_.background_color);
  for (std::size_t i = 0; i < scene_world.size(); ++i) {
    try {
      rasterizer_.drawMesh(scene_world[i], T_optical_world, light);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("RgbdCamera::render: scene_world[" + std::to_string(i) +
                                  "]: " + e.what());
    }
  }

  out.stamp_s = stamp_s;
  out.intrinsics = intrinsics_;
  out.T_world_optical = T_world_optical;
  out.color = rasterizer_.color();  // copy-assignment keeps the capacity

  // Depth: z of the nearest surface, range-limited, then the D435's errors (issue 5: "range
  // limits applied; noise added after").
  const std::vector<float>& inverse_depth = rasterizer_.inverseDepth();
  const std::size_t n = inverse_depth.size();
  out.depth_m.resize(n);
  const float min_z = static_cast<float>(params_.min_range_m);
  const float max_z = static_cast<float>(params_.max_range_m);
  for (std::size_t i = 0; i < n; ++i) {
    const float iz = inverse_depth[i];
    const float z = iz > 0.0f ? 1.0f / iz : 0.0f;
    out.depth_m[i] = z >= min_z && z <= max_z ? z : 0.0f;
  }
  if (params_.noise.enabled) {
    noise_.apply(out.depth_m, params_.width, params_.height, range_per_depth_, out.color,
                 (static_cast<std::uint64_t>(params_.seed) << 32) ^ frame_count_);
  }
  ++frame_count_;

  // Back-projection with the same intrinsics the consumer receives, as a depth-input node does.
  if (params_.project_cloud) {
    projectDepthImage(intrinsics_, out.depth_m, out.color, out.cloud_optical);
  } else {
    out.cloud_optical.resize(0);
  }
}

}  // namespace haptic_exploration::sim
