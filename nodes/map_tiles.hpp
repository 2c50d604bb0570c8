#pragma once
// The map across process boundaries: dense core layers cut into ElevationTile messages (only the
// tiles that changed are sent), and the receiving side's TileMirror that reassembles them.
// Any subset of layers may travel: the mapper sends geometry and colour, the haptic fuser the
// fused forces, the force learner its predictions; a receiver keeps one mirror per sender.

#include <haptic_exploration/ElevationMapUpdate.h>
#include <haptic_exploration/ElevationTile.h>

#include <cstdint>
#include <functional>
#include <map>
#include <utility>
#include <vector>

#include "haptic_exploration/common/cell_index.hpp"
#include "haptic_exploration/common/grid_layer.hpp"
#include "haptic_exploration/common/rgb8.hpp"

namespace haptic_exploration::nodes {

/// A float layer of a tile, e.g. &ElevationTile::elevation_m.
using TileFloatLayer = std::vector<float> ElevationTile::*;

/// Floor division for tile origins (cell -3 with tile size 8 lies in the tile at -8).
constexpr int floorDiv(int a, int b) { return a / b - ((a % b != 0) && ((a < 0) != (b < 0))); }

/// Origin (x0, y0) of the tile of size `tile_size` holding cell c.
inline CellIndex tileOrigin(CellIndex c, int tile_size) {
  return {floorDiv(c.x, tile_size) * tile_size, floorDiv(c.y, tile_size) * tile_size};
}

/// Origins of every tile that intersects the inclusive box [min, max], row-major.
std::vector<CellIndex> tilesInBox(CellIndex min, CellIndex max, int tile_size);

/// Inclusive box [min, max] covering whole tiles around [min, max].
std::pair<CellIndex, CellIndex> tileAlignedBox(CellIndex min, CellIndex max, int tile_size);

/// How much a tile must change before it is worth sending again. Below these the receiver's copy
/// is as good as the new one (the stereo noise alone moves a fused height by millimetres).
struct TileTolerance {
  float elevation_m = 0.01;
  float force_n = 0.05;  ///< predicted and haptic force
  float entropy_nat = 0.02;
  int color_levels = 8;  ///< per channel, of 255
};

/// True when b differs from a by more than the tolerance in some cell of some layer: a value
/// appearing or vanishing (NaN <-> number), p_geom or traversability changing at all, or a
/// layer present in one tile only. variance_m2 and haptic_variance_n2 follow their values and
/// are not compared.
bool significantlyDifferent(const ElevationTile& a, const ElevationTile& b,
                            const TileTolerance& tolerance = {});

/// Builds tiles from dense layers over a common window. Layers left unset stay empty arrays.
class TileEncoder {
 public:
  explicit TileEncoder(int tile_size);
  TileEncoder& floatLayer(TileFloatLayer layer, const GridLayer<float>* values);
  TileEncoder& colorLayer(const GridLayer<Rgb8>* colors);
  /// p_geom as the core's int8 layer: -1 -> NaN, 0 -> 0, 1 -> 1.
  TileEncoder& geomLayer(TileFloatLayer layer, const GridLayer<std::int8_t>* values);
  /// A layer of a sparse source (e.g. the haptic map), read cell by cell: `value(c)` is NaN
  /// where the source has nothing.
  TileEncoder& cellLayer(TileFloatLayer layer, std::function<float(CellIndex)> value);

  /// The tile at origin; cells outside a layer's window are NaN (colour: 0).
  ElevationTile encode(CellIndex origin) const;

 private:
  int tile_size_;
  std::vector<std::pair<TileFloatLayer, const GridLayer<float>*>> floats_;
  std::vector<std::pair<TileFloatLayer, const GridLayer<std::int8_t>*>> geoms_;
  std::vector<std::pair<TileFloatLayer, std::function<float(CellIndex)>>> cells_;
  const GridLayer<Rgb8>* colors_ = nullptr;
};

/// The receiver's copy of a sender's map, tile by tile.
class TileMirror {
 public:
  enum class Applied { kApplied, kGapBefore, kFullReset };

  /// Replaces (tile by tile) what the update carries; a full update first drops every tile.
  /// Returns kGapBefore when `sequence` skipped numbers since the last update (the tiles are
  /// still applied; the mirror is stale until the next full update), kFullReset for a full one.
  /// @throw std::invalid_argument if a tile's arrays do not hold size*size values.
  Applied apply(const ElevationMapUpdate& update);

  void clear();
  bool empty() const { return tiles_.empty(); }
  std::size_t tileCount() const { return tiles_.size(); }
  double resolution() const { return resolution_m_; }

  /// The tile holding cell c, or nullptr.
  const ElevationTile* tileAt(CellIndex c) const;
  /// A float layer's value at c: NaN when there is no tile or the tile lacks the layer.
  float value(CellIndex c, TileFloatLayer layer) const;
  /// The colour at c, or nullptr.
  bool color(CellIndex c, Rgb8& out) const;
  /// Inclusive bounding box of all tiles; false if empty.
  bool bounds(CellIndex& min, CellIndex& max) const;
  /// Dense copy of one layer over [min, max] (NaN where missing).
  GridLayer<float> layer(TileFloatLayer layer, CellIndex min, CellIndex max) const;

  /// f(const ElevationTile&) for every tile, in row-major order of their origins.
  template <class F>
  void forEachTile(F&& f) const {
    for (const auto& kv : tiles_) f(kv.second);
  }

 private:
  struct Less {
    bool operator()(CellIndex a, CellIndex b) const { return a < b; }
  };
  std::map<CellIndex, ElevationTile, Less> tiles_;
  int tile_size_ = 0;
  double resolution_m_ = 0.0;
  std::uint32_t last_sequence_ = 0;
  bool has_sequence_ = false;
};

}  // namespace haptic_exploration::nodes
