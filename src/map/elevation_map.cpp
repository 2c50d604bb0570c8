// ElevationMap: parameters, construction and the read side (indexing, queries, dense layers).
// The write side lives beside it: height fusion (elevation_map_fusion.cpp), free-space carving
// (elevation_map_carving.cpp) and the file format (elevation_map_io.cpp).
#include "haptic_exploration/map/elevation_map.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "elevation_map_carver.hpp"

namespace haptic_exploration {

namespace {

bool finitePositive(double v) { return std::isfinite(v) && v > 0.0; }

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
  if (!(std::isfinite(max_extent_m) && max_extent_m >= 2.0 * max_range_m + 2.0 * cell_size_m))
    return bad("max_extent_m", max_extent_m,
               "finite and >= 2 max_range_m + 2 cell_size_m (one cloud's reach)");
  if (!(std::isfinite(noise_sigma_base_m) && noise_sigma_base_m >= 0.0))
    return bad("noise_sigma_base_m", noise_sigma_base_m, "finite and >= 0");
  if (!(std::isfinite(noise_sigma_range2_per_m) && noise_sigma_range2_per_m >= 0.0))
    return bad("noise_sigma_range2_per_m", noise_sigma_range2_per_m, "finite and >= 0");
  if (noise_sigma_base_m + noise_sigma_range2_per_m * min_range_m * min_range_m <= 0.0)
    return bad("noise_sigma_base_m", noise_sigma_base_m,
               "> 0 (or min_range_m > 0 with noise_sigma_range2_per_m > 0): zero noise");
  if (!(std::isfinite(depth_edge_sigmas) && depth_edge_sigmas >= 0.0))
    return bad("depth_edge_sigmas", depth_edge_sigmas, "finite and >= 0");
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

}  // namespace haptic_exploration
