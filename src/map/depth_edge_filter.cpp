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

void DepthEdgeFilter::resize(int width, int height) {
  width_ = width;
  height_ = height;
  stride_ = static_cast<std::size_t>(width) + 2;
  const std::size_t padded = stride_ * (static_cast<std::size_t>(height) + 2);
  // The rim stays w = 0 (no return) and unflagged: no pass needs a bounds test.
  inverse_.assign(padded, 0.0f);
  variance_.assign(padded, 0.0f);
  bent_.assign(padded, 0);
  near_side_.assign(padded, 0);
  remove_.assign(padded, 0);
  grown_.assign(padded, 0);
}

std::size_t DepthEdgeFilter::apply(std::vector<float>& depth_m,
                                   const CameraIntrinsics& intrinsics) {
  const int width = intrinsics.width, height = intrinsics.height;
  checkSize(depth_m.size(), width, height, "depth_m");
  if (!enabled()) return 0;
  if (!(intrinsics.fx > 0.0 && intrinsics.fy > 0.0)) {
    throw std::invalid_argument("DepthEdgeFilter::apply: intrinsics fx and fy must be > 0");
  }
  if (width != width_ || height != height_) resize(width, height);
  // r / z of every pixel's ray, kept while the intrinsics stay the same.
  if (ray_fx_ != intrinsics.fx || ray_fy_ != intrinsics.fy || ray_cx_ != intrinsics.cx ||
      ray_cy_ != intrinsics.cy || ray_width_ != width || ray_ratio_.size() != depth_m.size()) {
    ray_fx_ = intrinsics.fx, ray_fy_ = intrinsics.fy;
    ray_cx_ = intrinsics.cx, ray_cy_ = intrinsics.cy;
    ray_width_ = width;
    ray_ratio_.resize(depth_m.size());
    for (int v = 0; v < height; ++v) {
      const double y = (v - intrinsics.cy) / intrinsics.fy;
      for (int u = 0; u < width; ++u) {
        const double x = (u - intrinsics.cx) / intrinsics.fx;
        ray_ratio_[static_cast<std::size_t>(v) * static_cast<std::size_t>(width) +
                   static_cast<std::size_t>(u)] =
            static_cast<float>(std::sqrt(x * x + y * y + 1.0));
      }
    }
  }
  const float a = sigma_base_m_, b = sigma_range2_per_m_;
  const float max_z = std::numeric_limits<float>::max();
  for (int v = 0; v < height; ++v) {
    const std::size_t row = static_cast<std::size_t>(v) * static_cast<std::size_t>(width);
    const float* z_row = depth_m.data() + row;
    const float* q_row = ray_ratio_.data() + row;
    float* w_row = inverse_.data() + static_cast<std::size_t>(v + 1) * stride_ + 1;
    float* var_row = variance_.data() + static_cast<std::size_t>(v + 1) * stride_ + 1;
    for (int u = 0; u < width; ++u) {
      const float z = z_row[u];
      const bool valid = (z > 0.0f) & (z <= max_z);  // false for 0, NaN and Inf
      const float inv_z = 1.0f / (valid ? z : 1.0f);
      const float q = q_row[u];
      // The range error moves the point along its ray: dz = dr / q, dw = -dz / z^2, so with
      // r = z q: sigma_w = (a + b r^2) / (q z^2) = a / (q z^2) + b q.
      const float sigma_w = a * inv_z * inv_z / q + b * q;
      w_row[u] = valid ? inv_z : 0.0f;
      var_row[u] = valid ? sigma_w * sigma_w : 0.0f;
    }
  }
  const std::size_t removed = mark();
  if (removed == 0) return 0;
  for (int v = 0; v < height; ++v) {
    float* z_row = depth_m.data() + static_cast<std::size_t>(v) * static_cast<std::size_t>(width);
    const std::int32_t* out = remove_.data() + static_cast<std::size_t>(v + 1) * stride_ + 1;
    for (int u = 0; u < width; ++u) z_row[u] = out[u] != 0 ? 0.0f : z_row[u];
  }
  return removed;
}

std::size_t DepthEdgeFilter::apply(ColoredPointCloud& organized, int width, int height) {
  const auto n = static_cast<std::size_t>(organized.size());
  checkSize(n, width, height, "the organised cloud");
  if (!enabled()) return 0;
  if (width != width_ || height != height_) resize(width, height);
  const float a = sigma_base_m_, b = sigma_range2_per_m_;
  const float max_r = std::numeric_limits<float>::max();
  const float* xyz = organized.points.data();
  for (int v = 0; v < height; ++v) {
    const float* p = xyz + 3 * static_cast<std::size_t>(v) * static_cast<std::size_t>(width);
    float* w_row = inverse_.data() + static_cast<std::size_t>(v + 1) * stride_ + 1;
    float* var_row = variance_.data() + static_cast<std::size_t>(v + 1) * stride_ + 1;
    for (int u = 0; u < width; ++u) {
      const float x = p[3 * u], y = p[3 * u + 1], z = p[3 * u + 2];
      const float r2 = x * x + y * y + z * z;
      const bool valid = (z > 0.0f) & (r2 <= max_r);  // false for NaN and Inf
      const float inv_z = 1.0f / (valid ? z : 1.0f);
      const float r2s = valid ? r2 : 1.0f;
      // sigma_w = sigma(r) / (q z^2) with q = r / z: var_w = sigma(r)^2 / (r^2 z^2).
      const float sigma_r = a + b * r2s;
      const float var_w = sigma_r * sigma_r * inv_z * inv_z / r2s;
      w_row[u] = valid ? inv_z : 0.0f;
      var_row[u] = valid ? var_w : 0.0f;
    }
  }
  const std::size_t removed = mark();
  if (removed == 0) return 0;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  float* out_xyz = organized.points.data();
  for (int v = 0; v < height; ++v) {
    const std::int32_t* out = remove_.data() + static_cast<std::size_t>(v + 1) * stride_ + 1;
    float* p = out_xyz + 3 * static_cast<std::size_t>(v) * static_cast<std::size_t>(width);
    for (int u = 0; u < width; ++u, p += 3) {
      if (out[u] != 0) p[0] = p[1] = p[2] = nan;
    }
  }
  return removed;
}

std::size_t DepthEdgeFilter::mark() {
  const float k2 = sigmas_ * sigmas_;
  const float* const w = inverse_.data();
  const float* const var = variance_.data();
  std::int32_t* const bent = bent_.data();
  std::int32_t* const near_side = near_side_.data();
  std::int32_t* const remove = remove_.data();
  std::int32_t* const grown = grown_.data();
  const auto P = static_cast<std::ptrdiff_t>(stride_);
  // Locals: the byte stores below may alias the members, which would reload them every pixel.
  const int width = width_, height = height_;
  // The bend at c between a and b, w_a - 2 w_c + w_b: zero on any plane, positive where c is
  // farther than the line through its neighbours; variance var_a + 4 var_c + var_b. Per axis,
  // bit 0 = horizontal, bit 1 = vertical: bent_ where it is significant, near_side_ where it is
  // significant and negative (c nearer than that line: the far side is a neighbour). Written
  // without branches (& and | on the comparisons) so that the compiler vectorises the rows.
  for (int v = 0; v < height; ++v) {
    const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(v + 1) * P + 1;
    for (std::ptrdiff_t i = row, end = row + width; i < end; ++i) {
      const float wc = w[i], vc4 = 4.0f * var[i];
      const float wl = w[i - 1], wr = w[i + 1], wu = w[i - P], wd = w[i + P];
      const float ch = wl - 2.0f * wc + wr, cv = wu - 2.0f * wc + wd;
      const int valid_c = wc > 0.0f;
      const int h_sig =
          valid_c & (wl > 0.0f) & (wr > 0.0f) & (ch * ch > k2 * (var[i - 1] + vc4 + var[i + 1]));
      const int v_sig =
          valid_c & (wu > 0.0f) & (wd > 0.0f) & (cv * cv > k2 * (var[i - P] + vc4 + var[i + P]));
      bent[i] = static_cast<std::int32_t>(h_sig | (v_sig << 1));
      near_side[i] =
          static_cast<std::int32_t>((h_sig & (ch < 0.0f)) | ((v_sig & (cv < 0.0f)) << 1));
    }
  }
  // A pixel goes when it bends, when it is the far side of a bend at a nearer neighbour along
  // that axis (a flying pixel, the background's rim), or when no bend can be measured at it
  // (holes on both axes) and it agrees with no neighbour.
  for (int v = 0; v < height; ++v) {
    const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(v + 1) * P + 1;
    for (std::ptrdiff_t i = row, end = row + width; i < end; ++i) {
      const float wp = w[i], vp = var[i];
      const float wl = w[i - 1], wr = w[i + 1], wu = w[i - P], wd = w[i + P];
      const std::int32_t nl = near_side[i - 1] & 1, nr = near_side[i + 1] & 1;
      const std::int32_t nu = near_side[i - P] >> 1, nd = near_side[i + P] >> 1;
      const float vl = var[i - 1], vr = var[i + 1], vu = var[i - P], vd = var[i + P];
      const std::int32_t bent_here = bent[i];
      const std::int32_t far_side =
          ((wl > wp) ? nl : 0) | ((wr > wp) ? nr : 0) | ((wu > wp) ? nu : 0) | ((wd > wp) ? nd : 0);
      const std::int32_t testable =
          ((wl > 0.0f) & (wr > 0.0f)) | ((wu > 0.0f) & (wd > 0.0f)) ? 1 : 0;
      const float dl = wl - wp, dr = wr - wp, du = wu - wp, dd = wd - wp;
      const std::int32_t agrees = (((wl > 0.0f) & (dl * dl <= k2 * (vp + vl))) |
                                   ((wr > 0.0f) & (dr * dr <= k2 * (vp + vr))) |
                                   ((wu > 0.0f) & (du * du <= k2 * (vp + vu))) |
                                   ((wd > 0.0f) & (dd * dd <= k2 * (vp + vd))))
                                      ? 1
                                      : 0;
      const std::int32_t flagged = bent_here | far_side | ((testable | agrees) ^ 1);
      remove[i] = wp > 0.0f ? (flagged != 0 ? 1 : 0) : 0;
    }
  }
  // One ring more: a flying pixel near the foreground's depth bends too little to be found, but
  // the background pixel beside it bends; so do the rims. Every valid 4-neighbour of a removed
  // pixel goes too (a one-pixel erosion of each edge).
  std::size_t removed = 0;
  for (int v = 0; v < height; ++v) {
    const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(v + 1) * P + 1;
    for (std::ptrdiff_t i = row, end = row + width; i < end; ++i) {
      const int beside = (remove[i - 1] | remove[i + 1] | remove[i - P] | remove[i + P]) != 0;
      grown[i] = static_cast<std::int32_t>(remove[i] | (beside & (w[i] > 0.0f)));
      removed += grown[i];
    }
  }
  remove_.swap(grown_);
  return removed;
}

}  // namespace haptic_exploration
