// ElevationMap::integrate: the per-cloud height fusion (range test, transform, cell index, the
// per-cloud top band and the gated per-cell Kalman update with its colour), after the carving.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "common/x86_kernels.hpp"
#include "haptic_exploration/map/elevation_map.hpp"

namespace haptic_exploration {

namespace {

// Truncation towards -inf without calling floorf (no SSE4.1 assumed): the hot path.
inline int floorToInt(float v) {
  const int i = static_cast<int>(v);
  return i - (v < static_cast<float>(i) ? 1 : 0);
}

// v with its bits and-ed with the mask m: v or +0 (a select that keeps the loop branch-free).
inline float bitAnd(float v, std::int32_t m) {
  std::int32_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  bits &= m;
  float out;
  std::memcpy(&out, &bits, sizeof out);
  return out;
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

// A point's window key: below FrameConstants::window it is the point's cell in the dense window
// around the sensor that holds this cloud's per-cell top (ly * 2^stride_log2 + lx); window + one
// of these codes says why it has none (spare slots of the window, so the top pass indexes with
// every key without testing it).
constexpr std::uint32_t kNoReturn = 0;       // NaN/Inf point
constexpr std::uint32_t kOutOfRange = 1;     // outside [min_range_m, max_range_m] or the index
constexpr std::uint32_t kOutsideWindow = 2;  // in range, but outside the window (rounding only)
constexpr std::uint32_t kCodes = 3;

// Points are classified a block at a time into small arrays that stay in L1.
constexpr int kBlock = 256;

struct FrameConstants {
  float r00, r01, r02, r10, r11, r12, r20, r21, r22, tx, ty, tz;
  float inv_cell, limit, min2, max2, sa, sb;
  std::int32_t ox, oy;   // window origin [cells]
  std::uint32_t side;    // window edge [cells]
  int stride_log2;       // row stride of the window: 2^stride_log2 >= side
  std::uint32_t window;  // side << stride_log2: the first code
};

// The de-interleaved points of a block (SSE2 has no shuffle for stride-3 loads).
struct Block {
  alignas(16) float x[kBlock];
  alignas(16) float y[kBlock];
  alignas(16) float z[kBlock];
};

// Per-point values of one cloud, computed once (structure of arrays, reused between clouds).
struct PointValues {
  std::uint32_t* key;
  float* z;
  float* sigma;
  float* inv_var;
};

// The per-point arithmetic of integrate, branch-free so that it vectorises (four or more points
// an instruction): range, transform, cell, window key, sigma(r) and 1/sigma^2 of the points
// [i0, i0 + m). Each value is the same IEEE expression the per-point rule evaluates, so the
// results are identical to computing them one point at a time, at any vector width.
__attribute__((always_inline)) inline void classifyBlockBody(const float* __restrict p,
                                                             Eigen::Index i0, int m,
                                                             const FrameConstants& k,
                                                             Block& __restrict b,
                                                             const PointValues& out) {
  p += 3 * i0;
  for (int j = 0; j < m; ++j) {
    b.x[j] = p[3 * j];
    b.y[j] = p[3 * j + 1];
    b.z[j] = p[3 * j + 2];
  }
  std::uint32_t* __restrict key_out = out.key + i0;
  float* __restrict z_out = out.z + i0;
  float* __restrict sigma_out = out.sigma + i0;
  float* __restrict inv_var_out = out.inv_var + i0;
  for (int j = 0; j < m; ++j) {
    const float px = b.x[j], py = b.y[j], pz = b.z[j];
    const float r2 = px * px + py * py + pz * pz;
    const float fx = (k.r00 * px + k.r01 * py + k.r02 * pz + k.tx) * k.inv_cell;
    const float fy = (k.r10 * px + k.r11 * py + k.r12 * pz + k.ty) * k.inv_cell;
    z_out[j] = k.r20 * px + k.r21 * py + k.r22 * pz + k.tz;
    const float sigma = k.sa + k.sb * r2;
    sigma_out[j] = sigma;
    inv_var_out[j] = 1.0f / (sigma * sigma);
    // Selects as int masks (all ones or zero; bools would be bytes): no control flow, and one
    // lane width throughout, so the loop vectorises.
    const auto mask = [](bool c) { return -static_cast<std::int32_t>(c); };
    const std::int32_t in_range = mask(r2 >= k.min2) & mask(r2 <= k.max2);
    const std::int32_t finite = mask(r2 <= std::numeric_limits<float>::max());
    const std::int32_t in_index = mask(std::fabs(fx) < k.limit) & mask(std::fabs(fy) < k.limit);
    // Only indexable values reach the float -> int conversion.
    const float sx = bitAnd(fx, in_index), sy = bitAnd(fy, in_index);
    const std::int32_t lx = floorToInt(sx) - k.ox, ly = floorToInt(sy) - k.oy;
    const std::int32_t in_window = mask(static_cast<std::uint32_t>(lx) < k.side) &
                                   mask(static_cast<std::uint32_t>(ly) < k.side);
    // Unsigned: a point outside the window may have a negative lx or ly (wraps, then masked).
    const std::uint32_t key =
        (static_cast<std::uint32_t>(ly) << k.stride_log2) + static_cast<std::uint32_t>(lx);
    // Not in range: kNoReturn or kOutOfRange; in range: kOutOfRange or kOutsideWindow.
    const auto u = [](std::int32_t m) { return static_cast<std::uint32_t>(m); };
    const std::uint32_t code = k.window + ((u(in_range) & (kOutOfRange + (u(in_index) & 1u))) |
                                           (~u(in_range) & (u(finite) & kOutOfRange)));
    const std::uint32_t ok = u(in_range & in_index & in_window);
    key_out[j] = (key & ok) | (code & ~ok);
  }
}

using ClassifyBlock = void (*)(const float*, Eigen::Index, int, const FrameConstants&, Block&,
                               const PointValues&);

void classifyBlockBaseline(const float* p, Eigen::Index i0, int m, const FrameConstants& k,
                           Block& b, const PointValues& out) {
  classifyBlockBody(p, i0, m, k, b, out);
}

#if defined(HAPTIC_EXPLORATION_X86_KERNELS)
// The same body, eight points an instruction. AVX2 without FMA: no multiply-add is contracted,
// so every value keeps its rounding and the map is the same as on the baseline path.
__attribute__((target("avx2"))) void classifyBlockAvx2(const float* p, Eigen::Index i0, int m,
                                                       const FrameConstants& k, Block& b,
                                                       const PointValues& out) {
  classifyBlockBody(p, i0, m, k, b, out);
}
#endif

ClassifyBlock selectClassifyBlock() {
#if defined(HAPTIC_EXPLORATION_X86_KERNELS)
  if (detail::cpuHasAvx2()) return classifyBlockAvx2;
#endif
  return classifyBlockBaseline;
}

struct FusionConstants {
  float min_var;      // [m^2]
  float color_w_min;  // ElevationMapParams::color_min_weight
};

// Applies a run's accepted points to its cell in information form, with the colour. h0: the cell
// height at the start of the run; v0: its variance, inflated by rejected taller points; sum_w,
// sum_wd: sums of 1 / var_z and (z - h0) / var_z over the n accepted points; r, g, b: their
// colour sums. Out of line (once a run): the hot loop keeps its scalars in registers.
__attribute__((noinline)) void flushRun(ElevationCell& c, float h0, float v0, float sum_w,
                                        float sum_wd, int n, int r, int g, int b,
                                        const FusionConstants& fc) {
  struct {
    float h0, v0, sum_w, sum_wd;
    int n, r, g, b;
  } u{h0, v0, sum_w, sum_wd, n, r, g, b};
  if (u.n == 0) {
    c.variance_m2 = u.v0;
    return;
  }
  const float info0 = 1.0f / u.v0;
  const float info = info0 + u.sum_w;
  const float gain = u.sum_w / info;  // share of the new evidence: the gain of the batch
  c.height_m = u.h0 + u.sum_wd / info;
  c.variance_m2 = std::max(1.0f / info, fc.min_var);
  const int obs = std::min(255, c.observations + u.n);
  c.observations = static_cast<std::uint8_t>(obs);
  // Colour of the top surface: running mean over the first 1/color_w_min points, then an
  // exponential moving average; as fast as the height when the height jumps (gain near 1).
  const float w_mean = static_cast<float>(u.n) / static_cast<float>(obs);
  const float w_ema = std::min(1.0f, fc.color_w_min * static_cast<float>(u.n));
  const float w = std::min(1.0f, std::max(gain, std::max(w_mean, w_ema)));
  const float inv_n = 1.0f / static_cast<float>(u.n);
  const Rgb8 mean{static_cast<std::uint8_t>(u.r * inv_n + 0.5f),
                  static_cast<std::uint8_t>(u.g * inv_n + 0.5f),
                  static_cast<std::uint8_t>(u.b * inv_n + 0.5f)};
  c.color = blend(c.color, mean, static_cast<int>(w * 65536.0f + 0.5f));
}

// Largest |z| of the sensor [m]: far inside float range (3.4e38) for its points' heights, which
// are metres coarse long before (float's spacing at 1e9 is 64 m).
constexpr double kMaxSensorHeight_m = 1e9;

}  // namespace

void ElevationMap::requireWithinExtent(const Eigen::Vector3d& sensor_map) const {
  const double reach = params_.max_range_m + params_.cell_size_m;
  Eigen::Vector2d lo = sensor_map.head<2>().array() - reach;
  Eigen::Vector2d hi = sensor_map.head<2>().array() + reach;
  if (has_bounds_ && !cells_.empty()) {
    const double half = 0.5 * params_.cell_size_m;
    const Eigen::Vector2d corner = Eigen::Vector2d::Constant(half);
    lo = lo.cwiseMin(cellCenter(bounds_min_) - corner);
    hi = hi.cwiseMax(cellCenter(bounds_max_) + corner);
  }
  const Eigen::Vector2d span = hi - lo;
  if (!(span.maxCoeff() <= params_.max_extent_m)) {
    std::ostringstream s;
    s << "ElevationMap::integrate: a cloud from the sensor at (" << sensor_map.x() << ", "
      << sensor_map.y() << ") m would make the map span " << span.x() << " x " << span.y()
      << " m, beyond max_extent_m = " << params_.max_extent_m
      << " m (an odometry jump?): cloud refused";
    throw std::invalid_argument(s.str());
  }
}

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
  // The cells keep heights and update times (relative to the epoch) as float, and the map file
  // stores them so: what float cannot hold is refused here rather than saved as Inf, a file that
  // would not load. Every in-range point lies within max_range_m of the sensor.
  if (!(std::abs(T_map_sensor.translation().z()) <= kMaxSensorHeight_m)) {
    throw std::invalid_argument("ElevationMap::integrate: T_map_sensor's z = " +
                                std::to_string(T_map_sensor.translation().z()) +
                                " m is beyond +-1e9 m (the cells' float heights)");
  }
  if (has_epoch_ &&
      !(std::abs(stamp_s - epoch_s_) <= static_cast<double>(std::numeric_limits<float>::max()))) {
    throw std::invalid_argument("ElevationMap::integrate: stamp_s = " + std::to_string(stamp_s) +
                                " s is too far from the map's epoch " + std::to_string(epoch_s_) +
                                " s for the cells' float update times");
  }
  if (cloud_sensor.size() > 0) requireWithinExtent(T_map_sensor.translation());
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

  // Per point: a range test, a transform, a cell index, the top band and a scalar Kalman
  // update. The arithmetic is done a block of points at a time, vectorised (classifyBlock);
  // what stays scalar is what depends on the previous point: the per-cell top, the runs and the
  // gate. Nothing allocates once warm.
  const float inv_cell = static_cast<float>(1.0 / params_.cell_size_m);
  const float min_var = static_cast<float>(params_.min_variance_m2);
  const float gate2 = static_cast<float>(params_.outlier_gate_sigmas * params_.outlier_gate_sigmas);
  const float growth = static_cast<float>(params_.rejection_variance_growth);
  const float max_var = 1.0f;  // [m^2]: inflation stops here (1 m sigma is "unknown" enough)
  const float color_w_min = static_cast<float>(params_.color_min_weight);

  // The window of the top band: a dense square of cells centred on the sensor (every in-range
  // point lies within max_range_m of it), rows 2^stride_log2 apart so that a key decodes with a
  // shift. A sensor far beyond the index range is clamped: none of its points is indexable then.
  const int half = static_cast<int>(std::ceil(params_.max_range_m * inv_cell)) + 2;
  FrameConstants k{};
  k.r00 = R(0, 0), k.r01 = R(0, 1), k.r02 = R(0, 2);
  k.r10 = R(1, 0), k.r11 = R(1, 1), k.r12 = R(1, 2);
  k.r20 = R(2, 0), k.r21 = R(2, 1), k.r22 = R(2, 2);
  k.tx = t.x(), k.ty = t.y(), k.tz = t.z();
  k.inv_cell = inv_cell;
  k.limit = static_cast<float>(kIndexLimit - 1);
  k.min2 = static_cast<float>(params_.min_range_m * params_.min_range_m);
  k.max2 = static_cast<float>(params_.max_range_m * params_.max_range_m);
  k.sa = static_cast<float>(params_.noise_sigma_base_m);
  k.sb = static_cast<float>(params_.noise_sigma_range2_per_m);
  const float sensor_limit = static_cast<float>(2 * kIndexLimit);
  k.ox = floorToInt(std::max(-sensor_limit, std::min(sensor_limit, k.tx * inv_cell))) - half;
  k.oy = floorToInt(std::max(-sensor_limit, std::min(sensor_limit, k.ty * inv_cell))) - half;
  k.side = static_cast<std::uint32_t>(2 * half + 1);
  k.stride_log2 = 0;
  while ((1u << k.stride_log2) < k.side) ++k.stride_log2;
  k.window = k.side << k.stride_log2;
  const std::uint32_t key_mask = (1u << k.stride_log2) - 1u;

  int min_x = stats.changed_min.x, min_y = stats.changed_min.y;
  int max_x = stats.changed_max.x, max_y = stats.changed_max.y;
  std::size_t used = 0, invalid = 0, out_of_range = 0, gated = 0, created = 0, updated = 0;

  const float* const points = cloud_sensor.points.data();
  const Rgb8* const colors = cloud_sensor.colors.data();
  const auto n_points = static_cast<std::size_t>(n);
  key_scratch_.resize(n_points);
  value_scratch_.resize(3 * n_points);
  // int32 storage read as uint32 (signed and unsigned variants may alias).
  const PointValues values{reinterpret_cast<std::uint32_t*>(key_scratch_.data()),
                           value_scratch_.data(), value_scratch_.data() + n_points,
                           value_scratch_.data() + 2 * n_points};

  // Pass 1: the per-point values and, for the top band, the highest z of every cell this cloud
  // hits. Without the band the tops stay -inf, so that the band test below is always false.
  const bool top_band = params_.top_band_sigmas > 0.0;
  const float band_sigmas = static_cast<float>(params_.top_band_sigmas);
  // A surface sloping across a cell spans up to one cell of height at 45 deg; what the band must
  // reject is a face metres tall, so half a cell of slack keeps ramps and sloped floors whole.
  const float band_slack = static_cast<float>(0.5 * params_.cell_size_m);
  top_scratch_.assign(k.window + kCodes, -std::numeric_limits<float>::infinity());
  float* const top = top_scratch_.data();
  {
    static const ClassifyBlock classifyBlock = selectClassifyBlock();
    Block block;  // 3 KiB on the stack, filled before every use
    // The top of the current run of points in one cell stays in a register and is stored when
    // the run ends: a store per point would make every point wait for the previous one's store
    // (consecutive pixels mostly share a cell). Codes land in spare slots, never read.
    std::uint32_t run_key = k.window + kNoReturn;
    float run_top = top[run_key];
    for (Eigen::Index i0 = 0; i0 < n; i0 += kBlock) {
      const int m = static_cast<int>(std::min<Eigen::Index>(kBlock, n - i0));
      classifyBlock(points, i0, m, k, block, values);
      if (!top_band) continue;
      const std::uint32_t* key = values.key + i0;
      const float* z = values.z + i0;
      for (int j = 0; j < m; ++j) {
        if (key[j] != run_key) {
          top[run_key] = run_top;
          run_key = key[j];
          run_top = top[run_key];
        }
        run_top = std::max(run_top, z[j]);
      }
    }
    top[run_key] = run_top;
  }

  // Pass 2: the fusion. Consecutive pixels mostly fall into the same cell (at 1 m a 5 cm cell
  // spans ~20 pixels of a row). Such a run is fused as one batch: each point is gated against
  // the cell as it was when the run began (a rejected taller point still inflates the variance
  // at once, so a run on a new object opens the gate within the run), the accepted ones are
  // summed in information form and applied together when the run ends (flushRun). For a static
  // height this equals the sequential Kalman updates, and it takes the division chain height ->
  // gain -> height out of the loop. The run's state lives in locals (registers); the cell
  // pointer stays valid: nothing is inserted while a run lasts.
  const FusionConstants fc{min_var, color_w_min};
  ElevationCell* cell = nullptr;
  // Starts a run on cell ci (the previous one flushed); returns true when the point created the
  // cell (it is then the cell's first measurement, not gated).
  const auto startRun = [&](CellIndex ci, float z, float meas_var, Rgb8 color) {
    min_x = std::min(min_x, ci.x);
    max_x = std::max(max_x, ci.x);
    min_y = std::min(min_y, ci.y);
    max_y = std::max(max_y, ci.y);
    bool inserted = false;
    ElevationCell& c = cells_.insert(ci, inserted);
    cell = &c;
    if (inserted) {
      c.height_m = z;
      c.variance_m2 = std::max(meas_var, min_var);
      c.color = color;
      c.observations = 1;
      c.last_update_s = t_rel;
      ++created;
      ++updated;
    } else if (c.last_update_s != t_rel) {
      c.last_update_s = t_rel;
      ++updated;
    }
    return inserted;
  };
  std::uint32_t last_key = k.window;  // no cell
  CellIndex last{std::numeric_limits<int>::min(), std::numeric_limits<int>::min()};
  float h0 = 0.0f, v0 = 0.0f, sum_w = 0.0f, sum_wd = 0.0f;
  int acc_n = 0, acc_r = 0, acc_g = 0, acc_b = 0;
  for (std::size_t i = 0; i < n_points; ++i) {
    const std::uint32_t key = values.key[i];
    const float z = values.z[i];
    const float sigma = values.sigma[i];
    const float meas_var = sigma * sigma;
    if (key < k.window) {
      ++used;
      if (z < top[key] - band_sigmas * sigma - band_slack) {
        ++gated;  // a side face below this cloud's top of the cell
        continue;
      }
      if (key != last_key) {
        last_key = key;
        last = {static_cast<int>(key & key_mask) + k.ox,
                static_cast<int>(key >> k.stride_log2) + k.oy};
        if (cell != nullptr) flushRun(*cell, h0, v0, sum_w, sum_wd, acc_n, acc_r, acc_g, acc_b, fc);
        const bool created_cell = startRun(last, z, meas_var, colors[i]);
        h0 = cell->height_m;
        v0 = cell->variance_m2;
        sum_w = sum_wd = 0.0f;
        acc_n = acc_r = acc_g = acc_b = 0;
        if (created_cell) continue;
      }
    } else if (key == k.window + kOutsideWindow) {
      // Rare (rounding at the window's rim): the cell from the point itself, no top band.
      const float* q = points + 3 * i;
      const CellIndex ci{
          floorToInt((k.r00 * q[0] + k.r01 * q[1] + k.r02 * q[2] + k.tx) * inv_cell),
          floorToInt((k.r10 * q[0] + k.r11 * q[1] + k.r12 * q[2] + k.ty) * inv_cell)};
      ++used;
      if (ci != last) {
        last = ci;
        last_key = k.window;
        if (cell != nullptr) flushRun(*cell, h0, v0, sum_w, sum_wd, acc_n, acc_r, acc_g, acc_b, fc);
        const bool created_cell = startRun(ci, z, meas_var, colors[i]);
        h0 = cell->height_m;
        v0 = cell->variance_m2;
        sum_w = sum_wd = 0.0f;
        acc_n = acc_r = acc_g = acc_b = 0;
        if (created_cell) continue;
      }
    } else {
      ++(key == k.window + kNoReturn ? invalid : out_of_range);
      continue;
    }
    const float d = z - h0;
    if (d * d <= gate2 * (v0 + meas_var)) {
      const float w = values.inv_var[i];
      const Rgb8 color = colors[i];
      sum_w += w;
      sum_wd += w * d;
      ++acc_n;
      acc_r += color.r;
      acc_g += color.g;
      acc_b += color.b;
    } else {
      ++gated;
      if (d > 0.0f) v0 = std::min(v0 * growth, max_var);
    }
  }
  if (cell != nullptr) flushRun(*cell, h0, v0, sum_w, sum_wd, acc_n, acc_r, acc_g, acc_b, fc);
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
