#include "haptic_exploration/map/elevation_map.hpp"

#include <fcntl.h>
#include <octomap/ColorOcTree.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

namespace haptic_exploration {

namespace {

bool finitePositive(double v) { return std::isfinite(v) && v > 0.0; }

// ---- file format helpers ---------------------------------------------------------------------

constexpr char kMagic[8] = {'H', 'X', 'E', 'M', 'A', 'P', '2', '5'};
// magic, version, record bytes, flags, cell size, epoch, cell count.
constexpr std::size_t kHeaderBytes = 8 + 4 + 4 + 4 + 8 + 8 + 8;
// x, y (int32), height, variance, last update (float32), r, g, b, observations (uint8).
constexpr std::size_t kRecordBytes = 4 + 4 + 4 + 4 + 4 + 4;
constexpr std::size_t kCrcBytes = 4;

// CRC-32 (IEEE 802.3, reflected 0xEDB88320), the checksum of zip/PNG.
std::uint32_t crc32(const unsigned char* data, std::size_t n) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) c = table[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

bool hostIsLittleEndian() {
  const std::uint16_t probe = 1;
  unsigned char b = 0;
  std::memcpy(&b, &probe, 1);
  return b == 1;
}

template <class T>
void put(std::vector<unsigned char>& out, const T& v) {
  const std::size_t at = out.size();
  out.resize(at + sizeof(T));
  std::memcpy(out.data() + at, &v, sizeof(T));
}

template <class T>
T get(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

[[noreturn]] void fail(const std::string& what, const std::string& path) {
  throw std::runtime_error("ElevationMap: '" + path + "': " + what);
}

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

std::string ElevationMapParams::validate() const {
  auto bad = [](const char* field, double v, const char* need) {
    std::ostringstream s;
    s << "ElevationMapParams." << field << " = " << v << " must be " << need;
    return s.str();
  };
  if (!finitePositive(cell_size_m)) return bad("cell_size_m", cell_size_m, "finite and > 0");
  if (!(std::isfinite(min_range_m) && min_range_m >= 0.0))
    return bad("min_range_m", min_range_m, "finite and >= 0");
  if (!(std::isfinite(max_range_m) && max_range_m > min_range_m))
    return bad("max_range_m", max_range_m, "finite and > min_range_m");
  if (!(std::isfinite(noise_sigma_base_m) && noise_sigma_base_m >= 0.0))
    return bad("noise_sigma_base_m", noise_sigma_base_m, "finite and >= 0");
  if (!(std::isfinite(noise_sigma_range2_per_m) && noise_sigma_range2_per_m >= 0.0))
    return bad("noise_sigma_range2_per_m", noise_sigma_range2_per_m, "finite and >= 0");
  if (noise_sigma_base_m + noise_sigma_range2_per_m * min_range_m * min_range_m <= 0.0)
    return bad("noise_sigma_base_m", noise_sigma_base_m,
               "> 0 (or min_range_m > 0 with noise_sigma_range2_per_m > 0): zero noise");
  if (!finitePositive(min_variance_m2))
    return bad("min_variance_m2", min_variance_m2, "finite and > 0");
  if (!(top_band_sigmas >= 0.0) || !std::isfinite(top_band_sigmas))
    return bad("top_band_sigmas", top_band_sigmas, "finite and >= 0");
  if (!finitePositive(outlier_gate_sigmas))
    return bad("outlier_gate_sigmas", outlier_gate_sigmas, "finite and > 0");
  if (!(std::isfinite(rejection_variance_growth) && rejection_variance_growth >= 1.0))
    return bad("rejection_variance_growth", rejection_variance_growth, "finite and >= 1");
  if (!(std::isfinite(color_min_weight) && color_min_weight > 0.0 && color_min_weight <= 1.0))
    return bad("color_min_weight", color_min_weight, "in (0, 1]");
  if (carving_every_n_clouds < 1)
    return bad("carving_every_n_clouds", carving_every_n_clouds, ">= 1");
  if (!finitePositive(carving_resolution_m))
    return bad("carving_resolution_m", carving_resolution_m, "finite and > 0");
  if (carving_ray_stride < 1) return bad("carving_ray_stride", carving_ray_stride, ">= 1");
  if (!(std::isfinite(carving_margin_m) && carving_margin_m >= 0.0))
    return bad("carving_margin_m", carving_margin_m, "finite and >= 0");
  return {};
}

// ---- carving --------------------------------------------------------------------------------

struct ElevationMap::Carver {
  explicit Carver(double resolution) : tree(resolution) {
    // OctoMap's default sensor model (hit 0.7, miss 0.4, clamping 0.12..0.97): a voxel seen
    // occupied needs a few free passes before it flips, so one grazing ray does not carve a top.
  }
  // OctoMap trees are copy-constructible but not assignable; the scratch buffers start empty.
  Carver(const Carver& other) : tree(other.tree) {}
  Carver& operator=(const Carver&) = delete;
  octomap::ColorOcTree tree;
  octomap::Pointcloud scan;  // reused buffers: no allocation per cloud once warm
  std::vector<Rgb8> scan_colors;
  octomap::KeySet free_cells;
  octomap::KeySet occupied_cells;
  std::vector<std::pair<CellIndex, float>> lowered;  // cell, new height
};

ElevationMap::ElevationMap(ElevationMapParams params) : params_(params) {
  const std::string error = params_.validate();
  if (!error.empty()) throw std::invalid_argument(error);
  if (params_.carving_enabled) carver_ = std::make_unique<Carver>(params_.carving_resolution_m);
}

ElevationMap::~ElevationMap() = default;
ElevationMap::ElevationMap(ElevationMap&& other) noexcept = default;
ElevationMap& ElevationMap::operator=(ElevationMap&& other) noexcept = default;

ElevationMap::ElevationMap(const ElevationMap& other)
    : params_(other.params_),
      cells_(other.cells_),
      bounds_min_(other.bounds_min_),
      bounds_max_(other.bounds_max_),
      has_bounds_(other.has_bounds_),
      epoch_s_(other.epoch_s_),
      has_epoch_(other.has_epoch_),
      clouds_integrated_(other.clouds_integrated_) {
  if (other.carver_) carver_ = std::make_unique<Carver>(*other.carver_);
}

ElevationMap& ElevationMap::operator=(const ElevationMap& other) {
  if (this != &other) {
    ElevationMap copy(other);
    *this = std::move(copy);
  }
  return *this;
}

void ElevationMap::carve(const Eigen::Matrix3f& R, const Eigen::Vector3f& t,
                         const ColoredPointCloud& cloud, float t_rel, IntegrationStats& stats) {
  Carver& c = *carver_;
  const float min2 = static_cast<float>(params_.min_range_m * params_.min_range_m);
  const float max2 = static_cast<float>(params_.max_range_m * params_.max_range_m);
  // OctoMap keys are 16 bit: stay well inside its +-2^15 voxels instead of letting it print.
  const float octo_limit = static_cast<float>(0.99 * 32768.0 * params_.carving_resolution_m);
  c.scan.clear();
  c.scan_colors.clear();
  const Eigen::Index n = cloud.size();
  const float* p = cloud.points.data();
  for (Eigen::Index i = 0; i < n; i += params_.carving_ray_stride) {
    const Eigen::Vector3f ps(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
    const float r2 = ps.squaredNorm();
    if (!(r2 >= min2 && r2 <= max2)) continue;  // also drops NaN
    const Eigen::Vector3f pm = R * ps + t;
    if (!(pm.cwiseAbs().maxCoeff() < octo_limit)) continue;
    c.scan.push_back(pm.x(), pm.y(), pm.z());
    c.scan_colors.push_back(cloud.colors[static_cast<std::size_t>(i)]);
  }
  if (c.scan.size() == 0 || !(t.cwiseAbs().maxCoeff() < octo_limit)) return;
  stats.carving_ran = true;

  const octomap::point3d origin(t.x(), t.y(), t.z());
  c.free_cells.clear();
  c.occupied_cells.clear();
  c.tree.computeUpdate(c.scan, origin, c.free_cells, c.occupied_cells, -1.0);
  for (const auto& key : c.free_cells) c.tree.updateNode(key, false, false);
  for (const auto& key : c.occupied_cells) c.tree.updateNode(key, true, false);
  for (std::size_t i = 0; i < c.scan.size(); ++i) {
    const octomap::point3d& q = c.scan.getPoint(static_cast<unsigned>(i));
    const Rgb8 col = c.scan_colors[i];
    c.tree.integrateNodeColor(q.x(), q.y(), q.z(), col.r, col.g, col.b);
  }

  // A voxel that is free (by the accumulated occupancy, not just this ray) and lies wholly below
  // a cell's stored top contradicts the 2.5D "solid column up to the top" reading of that cell.
  const double res = params_.carving_resolution_m;
  const double cell = params_.cell_size_m;
  const double margin = params_.carving_margin_m;
  c.lowered.clear();
  for (const auto& key : c.free_cells) {
    const octomap::ColorOcTreeNode* node = c.tree.search(key);
    if (node == nullptr || c.tree.isNodeOccupied(node)) continue;
    const octomap::point3d center = c.tree.keyToCoord(key);
    const double z_bottom = center.z() - 0.5 * res;
    const double z_top = center.z() + 0.5 * res;
    // Cells whose centre lies in the voxel footprint.
    const int x0 = static_cast<int>(std::ceil((center.x() - 0.5 * res) / cell - 0.5));
    const int x1 = static_cast<int>(std::ceil((center.x() + 0.5 * res) / cell - 0.5)) - 1;
    const int y0 = static_cast<int>(std::ceil((center.y() - 0.5 * res) / cell - 0.5));
    const int y1 = static_cast<int>(std::ceil((center.y() + 0.5 * res) / cell - 0.5)) - 1;
    cells_.forEachInBox({x0, y0}, {x1, y1}, [&](CellIndex ci, const ElevationCell& ec) {
      if (z_top <= ec.height_m - margin) {
        c.lowered.emplace_back(ci, static_cast<float>(z_bottom));
      }
    });
  }
  if (c.lowered.empty()) return;
  // The lowest contradicting free voxel of a column wins, independent of KeySet order.
  std::sort(c.lowered.begin(), c.lowered.end(), [](const auto& a, const auto& b) {
    return a.first < b.first || (a.first == b.first && a.second < b.second);
  });
  const float carved_variance = static_cast<float>(res * res);
  for (std::size_t i = 0; i < c.lowered.size(); ++i) {
    if (i > 0 && c.lowered[i].first == c.lowered[i - 1].first) continue;
    const CellIndex ci = c.lowered[i].first;
    ElevationCell* ec = cells_.find(ci);
    assert(ec != nullptr);
    ec->height_m = c.lowered[i].second;
    ec->variance_m2 = std::max(ec->variance_m2, carved_variance);
    ec->observations = 0;  // the colour of the new top is learnt afresh
    ec->last_update_s = t_rel;
    ++stats.cells_carved;
    stats.changed_min = {std::min(stats.changed_min.x, ci.x), std::min(stats.changed_min.y, ci.y)};
    stats.changed_max = {std::max(stats.changed_max.x, ci.x), std::max(stats.changed_max.y, ci.y)};
  }
}

// ---- integration ----------------------------------------------------------------------------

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

// ---- queries --------------------------------------------------------------------------------

bool ElevationMap::tryToIndex(const Eigen::Vector2d& p_map, CellIndex& index) const {
  const double fx = std::floor(p_map.x() / params_.cell_size_m);
  const double fy = std::floor(p_map.y() / params_.cell_size_m);
  // Written so that NaN fails too.
  if (!(fx > -kIndexLimit && fx < kIndexLimit && fy > -kIndexLimit && fy < kIndexLimit))
    return false;
  index = {static_cast<int>(fx), static_cast<int>(fy)};
  return true;
}

CellIndex ElevationMap::toIndex(const Eigen::Vector2d& p_map) const {
  CellIndex c;
  if (!tryToIndex(p_map, c)) {
    std::ostringstream s;
    s << "ElevationMap::toIndex: point (" << p_map.x() << ", " << p_map.y()
      << ") is not finite or outside the representable range |x|, |y| < "
      << kIndexLimit * params_.cell_size_m << " m";
    throw std::invalid_argument(s.str());
  }
  return c;
}

Eigen::Vector2d ElevationMap::cellCenter(CellIndex c) const {
  return {(c.x + 0.5) * params_.cell_size_m, (c.y + 0.5) * params_.cell_size_m};
}

const ElevationCell* ElevationMap::find(const Eigen::Vector2d& p_map) const {
  CellIndex c;
  return tryToIndex(p_map, c) ? cells_.find(c) : nullptr;
}

bool ElevationMap::bounds(CellIndex& min, CellIndex& max) const {
  if (!has_bounds_ || cells_.empty()) return false;
  min = bounds_min_;
  max = bounds_max_;
  return true;
}

std::size_t ElevationMap::memoryBytes() const { return sizeof(*this) + cells_.memoryBytes(); }

std::size_t ElevationMap::carvingMemoryBytes() const {
  return carver_ ? sizeof(Carver) + carver_->tree.memoryUsage() : 0;
}

void ElevationMap::checkBox(CellIndex min, CellIndex max, const char* what) const {
  const auto ok = [](CellIndex c) { return CellTree::representable(c); };
  if (!ok(min) || !ok(max) || min.x > max.x || min.y > max.y ||
      static_cast<long long>(max.x - min.x + 1) * (max.y - min.y + 1) > (1LL << 26)) {
    throw std::invalid_argument(std::string("ElevationMap::") + what + ": box (" +
                                std::to_string(min.x) + ", " + std::to_string(min.y) + ")..(" +
                                std::to_string(max.x) + ", " + std::to_string(max.y) +
                                ") is empty, not representable or larger than 2^26 cells");
  }
}

GridLayer<float> ElevationMap::elevationLayer(CellIndex min, CellIndex max) const {
  checkBox(min, max, "elevationLayer");
  GridLayer<float> layer(min, max.x - min.x + 1, max.y - min.y + 1,
                         std::numeric_limits<float>::quiet_NaN());
  cells_.forEachInBox(min, max,
                      [&](CellIndex c, const ElevationCell& e) { layer[c] = e.height_m; });
  return layer;
}

GridLayer<float> ElevationMap::varianceLayer(CellIndex min, CellIndex max) const {
  checkBox(min, max, "varianceLayer");
  GridLayer<float> layer(min, max.x - min.x + 1, max.y - min.y + 1,
                         std::numeric_limits<float>::quiet_NaN());
  cells_.forEachInBox(min, max,
                      [&](CellIndex c, const ElevationCell& e) { layer[c] = e.variance_m2; });
  return layer;
}

GridLayer<Rgb8> ElevationMap::colorLayer(CellIndex min, CellIndex max) const {
  checkBox(min, max, "colorLayer");
  GridLayer<Rgb8> layer(min, max.x - min.x + 1, max.y - min.y + 1);
  cells_.forEachInBox(min, max, [&](CellIndex c, const ElevationCell& e) { layer[c] = e.color; });
  return layer;
}

GridLayer<std::uint8_t> ElevationMap::observedLayer(CellIndex min, CellIndex max) const {
  checkBox(min, max, "observedLayer");
  GridLayer<std::uint8_t> layer(min, max.x - min.x + 1, max.y - min.y + 1, 0);
  cells_.forEachInBox(min, max, [&](CellIndex c, const ElevationCell&) { layer[c] = 1; });
  return layer;
}

void ElevationMap::clear() {
  cells_.clear();
  has_bounds_ = false;
  bounds_min_ = {};
  bounds_max_ = {};
  has_epoch_ = false;
  epoch_s_ = 0.0;
  clouds_integrated_ = 0;
  if (carver_) carver_ = std::make_unique<Carver>(params_.carving_resolution_m);
}

// ---- persistence ----------------------------------------------------------------------------

void ElevationMap::save(const std::string& path) const {
  if (!hostIsLittleEndian()) fail("save() supports little-endian hosts only", path);
  std::vector<unsigned char> buf;
  buf.reserve(kHeaderBytes + cells_.size() * kRecordBytes + kCrcBytes);
  for (const char ch : kMagic) buf.push_back(static_cast<unsigned char>(ch));
  put<std::uint32_t>(buf, kFileVersion);
  put<std::uint32_t>(buf, static_cast<std::uint32_t>(kRecordBytes));
  put<std::uint32_t>(buf, has_epoch_ ? 1u : 0u);
  put<double>(buf, params_.cell_size_m);
  put<double>(buf, epoch_s_);
  put<std::uint64_t>(buf, static_cast<std::uint64_t>(cells_.size()));
  cells_.forEach([&](CellIndex c, const ElevationCell& e) {
    put<std::int32_t>(buf, c.x);
    put<std::int32_t>(buf, c.y);
    put<float>(buf, e.height_m);
    put<float>(buf, e.variance_m2);
    put<float>(buf, e.last_update_s);
    buf.push_back(e.color.r);
    buf.push_back(e.color.g);
    buf.push_back(e.color.b);
    buf.push_back(e.observations);
  });
  put<std::uint32_t>(buf, crc32(buf.data(), buf.size()));

  // Atomic replace: a reader sees the old file or the complete new one, never a torn write.
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(std::string("cannot create temporary file: ") + std::strerror(errno), tmp);
  std::size_t written = 0;
  while (written < buf.size()) {
    const ssize_t w = ::write(fd, buf.data() + written, buf.size() - written);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      const std::string why = std::strerror(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      fail("write failed: " + why, tmp);
    }
    written += static_cast<std::size_t>(w);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    fail("fsync/close failed: " + why, tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    fail("rename of the temporary file failed: " + why, path);
  }
}

void ElevationMap::load(const std::string& path) {
  if (!hostIsLittleEndian()) fail("load() supports little-endian hosts only", path);
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot open file", path);
  const std::vector<unsigned char> buf((std::istreambuf_iterator<char>(in)),
                                       std::istreambuf_iterator<char>());
  if (in.bad()) fail("read error", path);
  if (buf.size() < kHeaderBytes + kCrcBytes) {
    if (buf.size() >= sizeof(kMagic) && std::memcmp(buf.data(), kMagic, sizeof(kMagic)) != 0)
      fail("bad magic: not an elevation map file", path);
    fail("truncated: " + std::to_string(buf.size()) + " bytes is shorter than the header", path);
  }
  const unsigned char* p = buf.data();
  if (std::memcmp(p, kMagic, sizeof(kMagic)) != 0)
    fail("bad magic: not an elevation map file", path);
  const auto version = get<std::uint32_t>(p + 8);
  if (version != kFileVersion) {
    fail("unsupported file version " + std::to_string(version) + " (this build reads version " +
             std::to_string(kFileVersion) + ")",
         path);
  }
  const auto record_bytes = get<std::uint32_t>(p + 12);
  const auto flags = get<std::uint32_t>(p + 16);
  const auto cell_size = get<double>(p + 20);
  const auto epoch = get<double>(p + 28);
  const auto count = get<std::uint64_t>(p + 36);
  if (record_bytes != kRecordBytes) {
    fail("corrupt header: record size " + std::to_string(record_bytes) +
             " != " + std::to_string(kRecordBytes),
         path);
  }
  const std::uint64_t max_count = (buf.size() - kHeaderBytes - kCrcBytes) / kRecordBytes;
  if (count > max_count || buf.size() != kHeaderBytes + count * kRecordBytes + kCrcBytes) {
    if (count <= (std::numeric_limits<std::uint64_t>::max() - kHeaderBytes) / kRecordBytes &&
        buf.size() < kHeaderBytes + count * kRecordBytes + kCrcBytes) {
      fail("truncated: header announces " + std::to_string(count) + " cells (" +
               std::to_string(kHeaderBytes + count * kRecordBytes + kCrcBytes) +
               " bytes) but the file has " + std::to_string(buf.size()) + " bytes",
           path);
    }
    fail("corrupt: file size " + std::to_string(buf.size()) + " does not match the " +
             std::to_string(count) + " cells the header announces",
         path);
  }
  const std::size_t body = buf.size() - kCrcBytes;
  const auto stored_crc = get<std::uint32_t>(p + body);
  const std::uint32_t actual_crc = crc32(p, body);
  if (stored_crc != actual_crc) fail("checksum mismatch: the file is corrupt", path);
  if (!(cell_size == params_.cell_size_m)) {
    std::ostringstream s;
    s << "cell size " << cell_size << " m differs from this map's " << params_.cell_size_m << " m";
    fail(s.str(), path);
  }
  if ((flags & ~1u) != 0 || !std::isfinite(epoch)) fail("corrupt header: flags or epoch", path);

  // Build aside, swap in only when everything parsed: the map is untouched on failure.
  CellTree cells;
  CellIndex bmin{std::numeric_limits<int>::max(), std::numeric_limits<int>::max()};
  CellIndex bmax{std::numeric_limits<int>::min(), std::numeric_limits<int>::min()};
  const unsigned char* r = p + kHeaderBytes;
  for (std::uint64_t i = 0; i < count; ++i, r += kRecordBytes) {
    const CellIndex c{get<std::int32_t>(r), get<std::int32_t>(r + 4)};
    ElevationCell e;
    e.height_m = get<float>(r + 8);
    e.variance_m2 = get<float>(r + 12);
    e.last_update_s = get<float>(r + 16);
    e.color = {r[20], r[21], r[22]};
    e.observations = r[23];
    if (!CellTree::representable(c) || !std::isfinite(e.height_m) ||
        !(std::isfinite(e.variance_m2) && e.variance_m2 > 0.0f) ||
        !std::isfinite(e.last_update_s)) {
      fail("bad cell record " + std::to_string(i), path);
    }
    bool inserted = false;
    cells.insert(c, inserted) = e;
    if (!inserted) fail("duplicate cell record " + std::to_string(i), path);
    bmin = {std::min(bmin.x, c.x), std::min(bmin.y, c.y)};
    bmax = {std::max(bmax.x, c.x), std::max(bmax.y, c.y)};
  }
  cells_.swap(cells);
  has_bounds_ = count > 0;
  bounds_min_ = has_bounds_ ? bmin : CellIndex{};
  bounds_max_ = has_bounds_ ? bmax : CellIndex{};
  has_epoch_ = (flags & 1u) != 0;
  epoch_s_ = epoch;
  clouds_integrated_ = 0;
  if (carver_) carver_ = std::make_unique<Carver>(params_.carving_resolution_m);
}

}  // namespace haptic_exploration
