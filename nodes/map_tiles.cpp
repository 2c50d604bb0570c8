#include "map_tiles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace haptic_exploration::nodes {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

std::size_t cellsOf(const ElevationTile& t) { return std::size_t{t.size} * t.size; }

void checkTile(const ElevationTile& t) {
  const std::size_t n = cellsOf(t);
  const std::vector<float>* layers[] = {&t.elevation_m,    &t.variance_m2,       &t.p_geom,
                                        &t.traversability, &t.predicted_force_n, &t.entropy_nat,
                                        &t.haptic_force_n, &t.haptic_variance_n2};
  for (const auto* layer : layers) {
    if (!layer->empty() && layer->size() != n) {
      throw std::invalid_argument("ElevationTile at (" + std::to_string(t.x0) + ", " +
                                  std::to_string(t.y0) + "): a layer holds " +
                                  std::to_string(layer->size()) +
                                  " values, size^2 = " + std::to_string(n));
    }
  }
  if (!t.rgb.empty() && t.rgb.size() != 3 * n) {
    throw std::invalid_argument("ElevationTile rgb holds " + std::to_string(t.rgb.size()) +
                                " bytes, 3 * size^2 = " + std::to_string(3 * n));
  }
}

}  // namespace

std::vector<CellIndex> tilesInBox(CellIndex min, CellIndex max, int tile_size) {
  std::vector<CellIndex> origins;
  if (min.x > max.x || min.y > max.y) return origins;
  const CellIndex lo = tileOrigin(min, tile_size);
  const CellIndex hi = tileOrigin(max, tile_size);
  for (int y = lo.y; y <= hi.y; y += tile_size) {
    for (int x = lo.x; x <= hi.x; x += tile_size) origins.push_back({x, y});
  }
  return origins;
}

std::pair<CellIndex, CellIndex> tileAlignedBox(CellIndex min, CellIndex max, int tile_size) {
  const CellIndex lo = tileOrigin(min, tile_size);
  const CellIndex hi = tileOrigin(max, tile_size);
  return {lo, CellIndex{hi.x + tile_size - 1, hi.y + tile_size - 1}};
}

namespace {
bool layerDiffers(const std::vector<float>& a, const std::vector<float>& b, float tolerance) {
  if (a.size() != b.size()) return true;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const bool na = std::isnan(a[i]), nb = std::isnan(b[i]);
    if (na != nb) return true;
    if (!na && !(std::abs(a[i] - b[i]) <= tolerance)) return true;  // +-inf counts as a change
  }
  return false;
}
}  // namespace

bool significantlyDifferent(const ElevationTile& a, const ElevationTile& b,
                            const TileTolerance& tolerance) {
  if (a.x0 != b.x0 || a.y0 != b.y0 || a.size != b.size) return true;
  if (layerDiffers(a.elevation_m, b.elevation_m, tolerance.elevation_m) ||
      layerDiffers(a.p_geom, b.p_geom, 0.0f) ||
      layerDiffers(a.traversability, b.traversability, 0.0f) ||
      layerDiffers(a.predicted_force_n, b.predicted_force_n, tolerance.force_n) ||
      layerDiffers(a.haptic_force_n, b.haptic_force_n, tolerance.force_n) ||
      layerDiffers(a.entropy_nat, b.entropy_nat, tolerance.entropy_nat)) {
    return true;
  }
  if (a.rgb.size() != b.rgb.size()) return true;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) {
    if (std::abs(int(a.rgb[i]) - int(b.rgb[i])) > tolerance.color_levels) return true;
  }
  return false;
}

TileEncoder::TileEncoder(int tile_size) : tile_size_(tile_size) {
  if (tile_size <= 0 || tile_size > 1024) {
    throw std::invalid_argument("TileEncoder: tile_size must be in [1, 1024], got " +
                                std::to_string(tile_size));
  }
}

TileEncoder& TileEncoder::floatLayer(TileFloatLayer layer, const GridLayer<float>* values) {
  floats_.emplace_back(layer, values);
  return *this;
}

TileEncoder& TileEncoder::colorLayer(const GridLayer<Rgb8>* colors) {
  colors_ = colors;
  return *this;
}

TileEncoder& TileEncoder::geomLayer(TileFloatLayer layer, const GridLayer<std::int8_t>* values) {
  geoms_.emplace_back(layer, values);
  return *this;
}

TileEncoder& TileEncoder::cellLayer(TileFloatLayer layer, std::function<float(CellIndex)> value) {
  cells_.emplace_back(layer, std::move(value));
  return *this;
}

ElevationTile TileEncoder::encode(CellIndex origin) const {
  ElevationTile tile;
  tile.x0 = origin.x;
  tile.y0 = origin.y;
  tile.size = static_cast<std::uint16_t>(tile_size_);
  const std::size_t n = std::size_t(tile_size_) * std::size_t(tile_size_);
  for (const auto& [member, values] : floats_) {
    auto& out = tile.*member;
    out.resize(n);
    for (int dy = 0, i = 0; dy < tile_size_; ++dy) {
      for (int dx = 0; dx < tile_size_; ++dx, ++i) {
        out[i] = values->valueOr(CellIndex{origin.x + dx, origin.y + dy}, kNaN);
      }
    }
  }
  for (const auto& [member, value] : cells_) {
    auto& out = tile.*member;
    out.resize(n);
    for (int dy = 0, i = 0; dy < tile_size_; ++dy) {
      for (int dx = 0; dx < tile_size_; ++dx, ++i) {
        out[i] = value(CellIndex{origin.x + dx, origin.y + dy});
      }
    }
  }
  for (const auto& [member, values] : geoms_) {
    auto& out = tile.*member;
    out.resize(n);
    for (int dy = 0, i = 0; dy < tile_size_; ++dy) {
      for (int dx = 0; dx < tile_size_; ++dx, ++i) {
        const std::int8_t g = values->valueOr(CellIndex{origin.x + dx, origin.y + dy}, -1);
        out[i] = g < 0 ? kNaN : static_cast<float>(g);
      }
    }
  }
  if (colors_ != nullptr) {
    tile.rgb.resize(3 * n);
    for (int dy = 0, i = 0; dy < tile_size_; ++dy) {
      for (int dx = 0; dx < tile_size_; ++dx, ++i) {
        const Rgb8 c = colors_->valueOr(CellIndex{origin.x + dx, origin.y + dy}, Rgb8{});
        tile.rgb[3 * i] = c.r;
        tile.rgb[3 * i + 1] = c.g;
        tile.rgb[3 * i + 2] = c.b;
      }
    }
  }
  return tile;
}

TileMirror::Applied TileMirror::apply(const ElevationMapUpdate& update) {
  for (const auto& tile : update.tiles) checkTile(tile);
  const bool gap = has_sequence_ && update.sequence != last_sequence_ + 1;
  last_sequence_ = update.sequence;
  has_sequence_ = true;
  resolution_m_ = update.resolution_m;
  tile_size_ = update.tile_size;
  if (update.full) tiles_.clear();
  for (const auto& tile : update.tiles) tiles_[CellIndex{tile.x0, tile.y0}] = tile;
  if (update.full) return Applied::kFullReset;
  return gap ? Applied::kGapBefore : Applied::kApplied;
}

void TileMirror::clear() {
  tiles_.clear();
  has_sequence_ = false;
}

const ElevationTile* TileMirror::tileAt(CellIndex c) const {
  if (tile_size_ <= 0) return nullptr;
  const auto it = tiles_.find(tileOrigin(c, tile_size_));
  return it == tiles_.end() ? nullptr : &it->second;
}

float TileMirror::value(CellIndex c, TileFloatLayer layer) const {
  const ElevationTile* t = tileAt(c);
  if (t == nullptr) return kNaN;
  const auto& values = t->*layer;
  if (values.empty()) return kNaN;
  return values[std::size_t(c.y - t->y0) * t->size + std::size_t(c.x - t->x0)];
}

bool TileMirror::color(CellIndex c, Rgb8& out) const {
  const ElevationTile* t = tileAt(c);
  if (t == nullptr || t->rgb.empty()) return false;
  const std::size_t i = std::size_t(c.y - t->y0) * t->size + std::size_t(c.x - t->x0);
  out = Rgb8{t->rgb[3 * i], t->rgb[3 * i + 1], t->rgb[3 * i + 2]};
  return true;
}

bool TileMirror::bounds(CellIndex& min, CellIndex& max) const {
  if (tiles_.empty()) return false;
  min = CellIndex{std::numeric_limits<int>::max(), std::numeric_limits<int>::max()};
  max = CellIndex{std::numeric_limits<int>::min(), std::numeric_limits<int>::min()};
  for (const auto& kv : tiles_) {
    const auto& t = kv.second;
    min.x = std::min(min.x, t.x0);
    min.y = std::min(min.y, t.y0);
    max.x = std::max(max.x, t.x0 + t.size - 1);
    max.y = std::max(max.y, t.y0 + t.size - 1);
  }
  return true;
}

GridLayer<float> TileMirror::layer(TileFloatLayer layer, CellIndex min, CellIndex max) const {
  GridLayer<float> out(min, max.x - min.x + 1, max.y - min.y + 1, kNaN);
  for (const auto& kv : tiles_) {
    const auto& t = kv.second;
    const auto& values = t.*layer;
    if (values.empty()) continue;
    for (int dy = 0, i = 0; dy < t.size; ++dy) {
      for (int dx = 0; dx < t.size; ++dx, ++i) {
        const CellIndex c{t.x0 + dx, t.y0 + dy};
        if (out.contains(c)) out[c] = values[std::size_t(i)];
      }
    }
  }
  return out;
}

}  // namespace haptic_exploration::nodes
