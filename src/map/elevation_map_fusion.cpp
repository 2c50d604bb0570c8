// ElevationMap::integrate: the per-cloud height fusion (range test, transform, cell index, the
// per-cloud top band and the gated per-cell Kalman update with its colour), after the carving.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "haptic_exploration/map/elevation_map.hpp"

namespace haptic_exploration {

namespace {

// Truncation towards -inf without calling floorf (no SSE4.1 assumed): the hot path.
inline int floorToInt(float v) {
  const int i = static_cast<int>(v);
  return i - (v < static_cast<float>(i) ? 1 : 0);
}

// old + w * (new - old), rounded to nearest, with w in 1/65536 (fixed point: no int<->float
// conversions per channel in the hot loop).
inline std::uint8_t blendChannel(std::uint8_t old_value, std::uint8_t new_value, int w16) {
  const int delta = (static_cast<int>(new_value) - static_cast<int>(old_value)) * w16;
  return static_cast<std::uint8_t>(old_value + ((delta + 32768) >> 16));
}
inline Rgb8 blend(Rgb8 old_value, Rgb8 new_value, int w16) {
  return {blendChannel(old_value.r, new_value.r, w16), blendChannel(old_value.g, new_value.g, w16),
          blendChannel(old_value.b, new_value.b, w16)};
}

}  // namespace

IntegrationStats ElevationMap::integrate(const Eigen::Isometry3d& T_map_sensor,
                                         const ColoredPointCloud& cloud_sensor, double stamp_s) {
  if (!T_map_sensor.matrix().allFinite()) {
    throw std::invalid_argument("ElevationMap::integrate: T_map_sensor is not finite");
  }
  if (!std::isfinite(stamp_s)) {
    throw std::invalid_argument("ElevationMap::integrate: stamp_s is not finite");
  }
  if (cloud_sensor.colors.size() != static_cast<std::size_t>(cloud_sensor.points.cols())) {
    throw std::invalid_argument("ElevationMap::integrate: cloud_sensor has " +
                                std::to_string(cloud_sensor.points.cols()) + " points but " +
                                std::to_string(cloud_sensor.colors.size()) + " colors");
  }
  IntegrationStats stats;
  stats.changed_min = {std::numeric_limits<int>::max(), std::numeric_limits<int>::max()};
  stats.changed_max = {std::numeric_limits<int>::min(), std::numeric_limits<int>::min()};
  const Eigen::Index n = cloud_sensor.size();
  if (n == 0) {
    stats.changed_min = {1, 1};
    stats.changed_max = {0, 0};
    return stats;
  }
  if (!has_epoch_) {
    epoch_s_ = stamp_s;
    has_epoch_ = true;
  }
  const float t_rel = static_cast<float>(stamp_s - epoch_s_);
  const Eigen::Matrix3f R = T_map_sensor.linear().cast<float>();
  const Eigen::Vector3f t = T_map_sensor.translation().cast<float>();

  if (carver_ && clouds_integrated_ % static_cast<std::size_t>(params_.carving_every_n_clouds) == 0)
    carve(R, t, cloud_sensor, t_rel, stats);
  ++clouds_integrated_;

  // Hot loop: per point a range test, a transform, an index, a (usually cached) tile lookup and
  // a scalar Kalman update. Everything is float and in registers; nothing allocates.
  const float min2 = static_cast<float>(params_.min_range_m * params_.min_range_m);
  const float max2 = static_cast<float>(params_.max_range_m * params_.max_range_m);
  const float inv_cell = static_cast<float>(1.0 / params_.cell_size_m);
  const float limit = static_cast<float>(kIndexLimit - 1);
  const float sa = static_cast<float>(params_.noise_sigma_base_m);
  const float sb = static_cast<float>(params_.noise_sigma_range2_per_m);
  const float min_var = static_cast<float>(params_.min_variance_m2);
  const float gate2 = static_cast<float>(params_.outlier_gate_sigmas * params_.outlier_gate_sigmas);
  const float growth = static_cast<float>(params_.rejection_variance_growth);
  const float max_var = 1.0f;  // [m^2]: inflation stops here (1 m sigma is "unknown" enough)
  const float color_w_min = static_cast<float>(params_.color_min_weight);
  const float r00 = R(0, 0), r01 = R(0, 1), r02 = R(0, 2);
  const float r10 = R(1, 0), r11 = R(1, 1), r12 = R(1, 2);
  const float r20 = R(2, 0), r21 = R(2, 1), r22 = R(2, 2);
  const float tx = t.x(), ty = t.y(), tz = t.z();

  int min_x = stats.changed_min.x, min_y = stats.changed_min.y;
  int max_x = stats.changed_max.x, max_y = stats.changed_max.y;
  std::size_t used = 0, invalid = 0, out_of_range = 0, gated = 0, created = 0, updated = 0;

  // Consecutive pixels mostly fall into the same cell (at 1 m a 5 cm cell spans ~20 pixels of a
  // row). Such a run is fused as one batch: each point is gated against the cell as it was when
  // the run began (a rejected taller point still inflates the variance at once, so a run on a
  // new object opens the gate within the run), the accepted ones are summed in information form
  // and applied together when the run ends. For a static height this equals the sequential
  // Kalman updates, and it takes the division chain height -> gain -> height out of the loop.
  // The cell pointer stays valid: nothing is inserted while a run lasts.
  struct Run {
    ElevationCell* cell = nullptr;
    float h0 = 0.0f;      // cell height at the start of the run
    float v0 = 0.0f;      // cell variance, inflated by rejected taller points
    float sum_w = 0.0f;   // sum of 1 / var_z of accepted points
    float sum_wd = 0.0f;  // sum of (z - h0) / var_z
    int n = 0;            // accepted points
    int r = 0, g = 0, b = 0;
  } run;
  const auto flush = [&](Run& u) {
    if (u.cell == nullptr) return;
    ElevationCell& c = *u.cell;
    if (u.n == 0) {
      c.variance_m2 = u.v0;
      return;
    }
    const float info0 = 1.0f / u.v0;
    const float info = info0 + u.sum_w;
    const float k = u.sum_w / info;  // share of the new evidence: the gain of the batch
    c.height_m = u.h0 + u.sum_wd / info;
    c.variance_m2 = std::max(1.0f / info, min_var);
    const int obs = std::min(255, c.observations + u.n);
    c.observations = static_cast<std::uint8_t>(obs);
    // Colour of the top surface: running mean over the first 1/color_w_min points, then an
    // exponential moving average; as fast as the height when the height jumps (gain near 1).
    const float w_mean = static_cast<float>(u.n) / static_cast<float>(obs);
    const float w_ema = std::min(1.0f, color_w_min * static_cast<float>(u.n));
    const float w = std::min(1.0f, std::max(k, std::max(w_mean, w_ema)));
    const float inv_n = 1.0f / static_cast<float>(u.n);
    const Rgb8 mean{static_cast<std::uint8_t>(u.r * inv_n + 0.5f),
                    static_cast<std::uint8_t>(u.g * inv_n + 0.5f),
                    static_cast<std::uint8_t>(u.b * inv_n + 0.5f)};
    c.color = blend(c.color, mean, static_cast<int>(w * 65536.0f + 0.5f));
  };

  // Pre-pass for the top band: the highest z of every cell this cloud hits, on a dense window
  // centred on the sensor (every in-range point lies within max_range_m of it).
  const bool top_band = params_.top_band_sigmas > 0.0;
  const float band_sigmas = static_cast<float>(params_.top_band_sigmas);
  // A surface sloping across a cell spans up to one cell of height at 45 deg; what the band must
  // reject is a face metres tall, so half a cell of slack keeps ramps and sloped floors whole.
  const float band_slack = static_cast<float>(0.5 * params_.cell_size_m);
  const int half = static_cast<int>(std::ceil(params_.max_range_m * inv_cell)) + 2;
  const int side = 2 * half + 1;
  const int ox = floorToInt(tx * inv_cell) - half;
  const int oy = floorToInt(ty * inv_cell) - half;
  if (top_band) {
    top_scratch_.assign(static_cast<std::size_t>(side) * static_cast<std::size_t>(side),
                        -std::numeric_limits<float>::infinity());
    const float* q = cloud_sensor.points.data();
    for (Eigen::Index i = 0; i < n; ++i, q += 3) {
      const float px = q[0], py = q[1], pz = q[2];
      const float r2 = px * px + py * py + pz * pz;
      if (!(r2 >= min2 && r2 <= max2)) continue;
      const float fx = (r00 * px + r01 * py + r02 * pz + tx) * inv_cell;
      const float fy = (r10 * px + r11 * py + r12 * pz + ty) * inv_cell;
      if (!(std::fabs(fx) < limit && std::fabs(fy) < limit)) continue;
      const int lx = floorToInt(fx) - ox, ly = floorToInt(fy) - oy;
      if (lx < 0 || ly < 0 || lx >= side || ly >= side) continue;
      float& top = top_scratch_[static_cast<std::size_t>(ly) * side + lx];
      top = std::max(top, r20 * px + r21 * py + r22 * pz + tz);
    }
  }

  CellIndex last{std::numeric_limits<int>::min(), std::numeric_limits<int>::min()};
  const float* p = cloud_sensor.points.data();
  const Rgb8* colors = cloud_sensor.colors.data();
  for (Eigen::Index i = 0; i < n; ++i, p += 3) {
    const float px = p[0], py = p[1], pz = p[2];
    const float r2 = px * px + py * py + pz * pz;
    if (!(r2 >= min2 && r2 <= max2)) {
      if (std::isfinite(r2)) {
        ++out_of_range;
      } else {
        ++invalid;
      }
      continue;
    }
    const float fx = (r00 * px + r01 * py + r02 * pz + tx) * inv_cell;
    const float fy = (r10 * px + r11 * py + r12 * pz + ty) * inv_cell;
    const float z = r20 * px + r21 * py + r22 * pz + tz;
    if (!(std::fabs(fx) < limit && std::fabs(fy) < limit)) {
      ++out_of_range;
      continue;
    }
    const CellIndex ci{floorToInt(fx), floorToInt(fy)};
    ++used;
    const float sigma = sa + sb * r2;
    const float meas_var = sigma * sigma;
    if (top_band) {
      const int lx = ci.x - ox, ly = ci.y - oy;
      if (lx >= 0 && ly >= 0 && lx < side && ly < side &&
          z < top_scratch_[static_cast<std::size_t>(ly) * side + lx] - band_sigmas * sigma -
                  band_slack) {
        ++gated;  // a side face below this cloud's top of the cell
        continue;
      }
    }
    if (ci != last) {
      flush(run);
      last = ci;
      min_x = std::min(min_x, ci.x);
      max_x = std::max(max_x, ci.x);
      min_y = std::min(min_y, ci.y);
      max_y = std::max(max_y, ci.y);
      bool inserted = false;
      ElevationCell& c = cells_.insert(ci, inserted);
      run = Run{};
      run.cell = &c;
      if (inserted) {
        c.height_m = z;
        c.variance_m2 = std::max(meas_var, min_var);
        c.color = colors[i];
        c.observations = 1;
        c.last_update_s = t_rel;
        ++created;
        ++updated;
        run.h0 = c.height_m;
        run.v0 = c.variance_m2;
        continue;
      }
      if (c.last_update_s != t_rel) {
        c.last_update_s = t_rel;
        ++updated;
      }
      run.h0 = c.height_m;
      run.v0 = c.variance_m2;
    }
    const float d = z - run.h0;
    if (d * d <= gate2 * (run.v0 + meas_var)) {
      const float w = 1.0f / meas_var;
      run.sum_w += w;
      run.sum_wd += w * d;
      ++run.n;
      run.r += colors[i].r;
      run.g += colors[i].g;
      run.b += colors[i].b;
    } else {
      ++gated;
      if (d > 0.0f) run.v0 = std::min(run.v0 * growth, max_var);
    }
  }
  flush(run);
  stats.points_used = used;
  stats.points_invalid = invalid;
  stats.points_out_of_range = out_of_range;
  stats.points_gated = gated;
  stats.cells_created = created;
  stats.cells_updated = updated;
  stats.changed_min = {min_x, min_y};
  stats.changed_max = {max_x, max_y};
  if (!stats.changed()) {
    stats.changed_min = {1, 1};
    stats.changed_max = {0, 0};
  } else if (!has_bounds_) {
    bounds_min_ = stats.changed_min;
    bounds_max_ = stats.changed_max;
    has_bounds_ = true;
  } else {
    bounds_min_ = {std::min(bounds_min_.x, min_x), std::min(bounds_min_.y, min_y)};
    bounds_max_ = {std::max(bounds_max_.x, max_x), std::max(bounds_max_.y, max_y)};
  }
  return stats;
}

}  // namespace haptic_exploration
