#include "haptic_exploration/map/depth_edge_filter.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace haptic_exploration {

namespace {

const ElevationMapParams& validated(const ElevationMapParams& params) {
  if (const std::string m = params.validate(); !m.empty()) {
    throw std::invalid_argument("DepthEdgeFilter: " + m);
  }
  return params;
}

void checkSize(std::size_t n, int width, int height, const char* what) {
  if (width < 0 || height < 0 ||
      n != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    throw std::invalid_argument(std::string("DepthEdgeFilter::apply: ") + what + " holds " +
                                std::to_string(n) + " pixels, not " + std::to_string(width) +
                                " x " + std::to_string(height));
  }
}

}  // namespace

DepthEdgeFilter::DepthEdgeFilter(const ElevationMapParams& params)
    : sigmas_(static_cast<float>(validated(params).depth_edge_sigmas)),
      sigma_base_m_(static_cast<float>(params.noise_sigma_base_m)),
      sigma_range2_per_m_(static_cast<float>(params.noise_sigma_range2_per_m)) {}

std::size_t DepthEdgeFilter::apply(std::vector<float>& depth_m,
                                   const CameraIntrinsics& intrinsics) {
  const int width = intrinsics.width, height = intrinsics.height;
  checkSize(depth_m.size(), width, height, "depth_m");
  if (!enabled()) return 0;
  if (!(intrinsics.fx > 0.0 && intrinsics.fy > 0.0)) {
    throw std::invalid_argument("DepthEdgeFilter::apply: intrinsics fx and fy must be > 0");
  }
  const std::size_t n = depth_m.size();
  inverse_.resize(n);
  variance_.resize(n);
  const float ifx = static_cast<float>(1.0 / intrinsics.fx);
  const float ify = static_cast<float>(1.0 / intrinsics.fy);
  const float cx = static_cast<float>(intrinsics.cx), cy = static_cast<float>(intrinsics.cy);
  for (int v = 0; v < height; ++v) {
    const float y = (static_cast<float>(v) - cy) * ify;
    const std::size_t row = static_cast<std::size_t>(v) * static_cast<std::size_t>(width);
    for (int u = 0; u < width; ++u) {
      const std::size_t i = row + static_cast<std::size_t>(u);
      const float z = depth_m[i];
      if (!(z > 0.0f && std::isfinite(z))) {
        inverse_[i] = 0.0f;
        variance_[i] = 0.0f;
        continue;
      }
      const float x = (static_cast<float>(u) - cx) * ifx;
      const float q = std::sqrt(x * x + y * y + 1.0f);  // r / z along the pixel's ray
      const float r = z * q;
      // The range error moves the point along its ray: dz = dr / q, dw = -dz / z^2.
      const float sigma_w = (sigma_base_m_ + sigma_range2_per_m_ * r * r) / (q * z * z);
      inverse_[i] = 1.0f / z;
      variance_[i] = sigma_w * sigma_w;
    }
  }
  const std::size_t removed = mark(width, height);
  if (removed == 0) return 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (remove_[i] != 0) depth_m[i] = 0.0f;
  }
  return removed;
}

std::size_t DepthEdgeFilter::apply(ColoredPointCloud& organized, int width, int height) {
  const auto n = static_cast<std::size_t>(organized.size());
  checkSize(n, width, height, "the organised cloud");
  if (!enabled()) return 0;
  inverse_.resize(n);
  variance_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto p = organized.points.col(static_cast<Eigen::Index>(i));
    const float z = p.z();
    const float r = p.norm();
    if (!(z > 0.0f && std::isfinite(r))) {
      inverse_[i] = 0.0f;
      variance_[i] = 0.0f;
      continue;
    }
    const float q = r / z;
    const float sigma_w = (sigma_base_m_ + sigma_range2_per_m_ * r * r) / (q * z * z);
    inverse_[i] = 1.0f / z;
    variance_[i] = sigma_w * sigma_w;
  }
  const std::size_t removed = mark(width, height);
  if (removed == 0) return 0;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < n; ++i) {
    if (remove_[i] != 0) organized.points.col(static_cast<Eigen::Index>(i)).setConstant(nan);
  }
  return removed;
}

std::size_t DepthEdgeFilter::mark(int width, int height) {
  const std::size_t n = inverse_.size();
  remove_.assign(n, 0);
  const float k2 = sigmas_ * sigmas_;
  const float* const w = inverse_.data();
  const float* const var = variance_.data();
  const auto stride = static_cast<std::ptrdiff_t>(width);
  // The bend at pixel c between a and b: w_a - 2 w_c + w_b, zero on any plane; positive where c
  // is farther than the line through its neighbours. Its variance is var_a + 4 var_c + var_b.
  const auto bend = [&](std::ptrdiff_t a, std::ptrdiff_t c, std::ptrdiff_t b, float& bend_value) {
    bend_value = w[a] - 2.0f * w[c] + w[b];
    return bend_value * bend_value > k2 * (var[a] + 4.0f * var[c] + var[b]);
  };
  std::size_t removed = 0;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const std::ptrdiff_t i = static_cast<std::ptrdiff_t>(v) * stride + u;
      const float wp = w[i];
      if (wp == 0.0f) continue;
      bool remove = false, testable = false, agrees = false;
      float b = 0.0f;
      // The four directions: (step in the index, room for one pixel, room for two).
      const std::ptrdiff_t step[4] = {-1, 1, -stride, stride};
      const bool one[4] = {u > 0, u + 1 < width, v > 0, v + 1 < height};
      const bool two[4] = {u > 1, u + 2 < width, v > 1, v + 2 < height};
      for (int d = 0; d < 4 && !remove; ++d) {
        if (!one[d]) continue;
        const std::ptrdiff_t j = i + step[d];
        const float wn = w[j];
        if (wn == 0.0f) continue;
        const float diff = wn - wp;
        agrees = agrees || diff * diff <= k2 * (var[j] + var[i]);
        // Bends here, along the axis of d (each axis once, from its first direction).
        if ((d == 0 || d == 2) && one[d + 1] && w[i + step[d + 1]] != 0.0f) {
          testable = true;
          remove = bend(j, i, i + step[d + 1], b);
        }
        // The far side of a bend at the nearer neighbour j: j continues its own surface
        // (j - step) and this pixel drops behind it (a flying pixel, the background's rim).
        if (!remove && diff > 0.0f && two[d] && w[j + step[d]] != 0.0f) {
          remove = bend(j + step[d], j, i, b) && b < 0.0f;
        }
      }
      // A pixel no bend can be measured at (its neighbours along both axes are holes) stays if
      // it agrees with one neighbour.
      if (!remove && !testable && !agrees) remove = true;
      if (remove) {
        remove_[static_cast<std::size_t>(i)] = 1;
        ++removed;
      }
    }
  }
  // One ring more: a flying pixel near the foreground's depth bends too little to be found,
  // but the background pixel beside it bends; so do the rims. Every 4-neighbour of a removed
  // pixel goes too (a one-pixel erosion of each edge).
  grown_.assign(remove_.begin(), remove_.end());
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const std::ptrdiff_t i = static_cast<std::ptrdiff_t>(v) * stride + u;
      if (remove_[static_cast<std::size_t>(i)] != 0 || w[i] == 0.0f) continue;
      const bool beside = (u > 0 && remove_[static_cast<std::size_t>(i - 1)] != 0) ||
                          (u + 1 < width && remove_[static_cast<std::size_t>(i + 1)] != 0) ||
                          (v > 0 && remove_[static_cast<std::size_t>(i - stride)] != 0) ||
                          (v + 1 < height && remove_[static_cast<std::size_t>(i + stride)] != 0);
      if (beside) {
        grown_[static_cast<std::size_t>(i)] = 1;
        ++removed;
      }
    }
  }
  remove_.swap(grown_);
  return removed;
}

}  // namespace haptic_exploration
