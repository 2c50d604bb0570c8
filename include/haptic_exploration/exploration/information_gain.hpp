#pragma once
// Expected information gain of the geometric traversability model, eq. (7)-(8), for every
// traversable cell (Algorithm 2, lines 7-8).
//
// Line of sight. The sensor sits camera_height_m above the terrain of the source cell nu. A target
// cell xi at distance D (cell centres) is observable when no *known* cell c on the ray from nu to
// xi (at distance d < D) rises above the straight line from the sensor to the terrain height of nu
// at xi, i.e. when
//     (elevation(c) - z_sensor) / d  <=  -camera_height_m / D   for every known c on the ray.
// The target's own height is unknown, so the floor is assumed to continue at the source's height:
// flat ground never hides anything, a box or wall taller than the line does.
// Unknown cells (NaN elevation) along a ray do NOT block (optimistic: most unknown cells are floor
// that has simply not been seen yet); they are counted as targets themselves. Cells outside the
// layer are neither targets nor see-through: rays end at the layer border. Pass a layer that
// extends sensor_range_m beyond the region of interest if the border matters.
//
// Rays. All rays from a source share one precomputed ray tree (a "Bresenham fan"): the union of
// the digital lines from the source cell to every cell on the rim of the sensor disc (plus lines
// to any disc cell the fan misses), merged on common prefixes. The path from the root to a node is
// the digital line of sight to that cell (within about one cell of the exact segment). One pass
// over the tree in pre-order evaluates all rays of a source at once, and a subtree behind a blocker
// that hides everything up to the sensor range is skipped as a whole. Sources without any unknown
// cell in their sensor square are answered in O(1) from an integral image.
//
// Incremental. update() recomputes only the sources within sensor range + 1 cell of the changed
// box (the +1 because eq. (7) depends on the 8-neighbours of a target). refresh() finds the
// changed cells itself by comparing the layers with those of the previous call (bit for bit, the
// window may have moved or grown) and recomputes only the sources whose inputs changed: a source
// reads the elevations within sensor range + 1 cell (Chebyshev) and its own traversable flag.

#include <cstdint>
#include <string>
#include <vector>

#include "haptic_exploration/common/cell_index.hpp"
#include "haptic_exploration/common/field_list.hpp"
#include "haptic_exploration/common/grid_layer.hpp"

namespace haptic_exploration {

struct InformationGainParams {
  /// delta_sensor of eq. (8): targets within this distance of the source [m] (Table 3: 2 m).
  double sensor_range_m = 2.0;
  /// Height of the sensor above the source cell's terrain [m]; not in Table 3: the hexapod's
  /// forward D435 rig (Fig. 5) sits about 0.3 m above the ground.
  double camera_height_m = 0.3;
  /// d_nu, the cell size [m] (Table 3: 0.05 m).
  double resolution_m = 0.05;

  /// Empty when valid, else a message naming the bad field.
  std::string validate() const;
};

/// The config keys of InformationGainParams (common/field_list.hpp).
template <class V>
void visitFields(V& v, InformationGainParams& p) {
  v("sensor_range_m", p.sensor_range_m);
  v("camera_height_m", p.camera_height_m);
  v("resolution_m", p.resolution_m);
}

/// eq. (7): information gained by observing an unknown cell with `unknown_neighbours` (0..8)
/// unknown 8-neighbours.
constexpr float cellInformation(int unknown_neighbours) {
  return static_cast<float>(unknown_neighbours + 1) / 9.f;
}

/// eq. (7) for every cell of `elevation` (NaN = unknown): I_cell for unknown cells, 0 for known.
/// 8-neighbours outside the layer count as unknown (nothing is known there).
GridLayer<float> cellInformationLayer(const GridLayer<float>& elevation);

/// Inclusive box of cells [min.x, max.x] x [min.y, max.y].
struct CellBox {
  CellIndex min{};
  CellIndex max{};
};

/// eq. (8) for every traversable cell of a dense window; keeps its scratch buffers and the last
/// result for incremental updates.
class InformationGainField {
 public:
  /// @throw std::invalid_argument naming the bad field of `params`.
  explicit InformationGainField(InformationGainParams params = {});

  /// eq. (8) for every cell with traversable != 0 and known elevation; 0 elsewhere (a cell whose
  /// own height is unknown gives no sensor height). Returns the field (same geometry as
  /// `elevation`).
  /// @throw std::invalid_argument if `traversable` has another origin or size than `elevation`.
  const GridLayer<float>& compute(const GridLayer<float>& elevation,
                                  const GridLayer<std::uint8_t>& traversable);

  /// Same result as compute() when only cells inside `changed` differ from the layers of the
  /// previous call (elevation or traversable); recomputes only the sources that can see them.
  /// Falls back to compute() when the geometry changed or nothing was computed yet.
  /// @throw std::invalid_argument as compute().
  const GridLayer<float>& update(const GridLayer<float>& elevation,
                                 const GridLayer<std::uint8_t>& traversable, CellBox changed);

  /// Same result as compute(), bit for bit. Compares `elevation` and `traversable` with the
  /// layers of the previous compute()/update()/refresh() (the window may differ: cells new to it
  /// count as changed) and recomputes only the sources with a changed elevation within sensor
  /// range + 1 cell or a changed traversable flag of their own. Falls back to compute() when
  /// nothing was computed yet.
  /// @throw std::invalid_argument as compute().
  const GridLayer<float>& refresh(const GridLayer<float>& elevation,
                                  const GridLayer<std::uint8_t>& traversable);

  /// eq. (8) at the single cell `c`: the value compute() would give there (0 outside the
  /// layers). Copies the layers into the padded buffers (O(cells)) and walks the ray tree of `c`
  /// alone; the field, lastTraversals() and what refresh() compares with stay as they were.
  /// @throw std::invalid_argument as compute().
  float gainAt(const GridLayer<float>& elevation, const GridLayer<std::uint8_t>& traversable,
               CellIndex c);

  /// The last computed field.
  const GridLayer<float>& field() const { return field_; }
  const InformationGainParams& params() const { return params_; }
  /// Number of cells in one sensor disc's ray tree (excluding the source).
  std::size_t rayTreeSize() const { return parent_.size() - 1; }
  /// Sources evaluated by the last compute()/update() with a full ray-tree pass.
  std::size_t lastTraversals() const { return last_traversals_; }

 private:
  void buildRayTree();
  void prepare(const GridLayer<float>& elevation, CellBox box);
  void computeSources(const GridLayer<float>& elevation, const GridLayer<std::uint8_t>& traversable,
                      CellBox box);
  template <bool kSkipEmpty>
  float sourceGain(int padded_x, int padded_y, float ground_m) const;
  /// eq. (8) at cell (x, y) of the layer (local coordinates), from the padded copies.
  float sourceAt(const GridLayer<float>& elevation, const GridLayer<std::uint8_t>& traversable,
                 int x, int y);
  void keepInputs(const GridLayer<float>& elevation, const GridLayer<std::uint8_t>& traversable);

  InformationGainParams params_;
  int radius_cells_ = 0;
  int pad_ = 0;

  // Ray tree in pre-order (node 0 = the source itself).
  std::vector<int> dx_, dy_;
  std::vector<int> parent_;
  std::vector<int> subtree_end_;
  std::vector<float> inv_distance_;   // 1 / D [1/m]
  std::vector<float> visible_slope_;  // -camera_height / D: a target is seen up to this slope
  float min_visible_slope_ = 0.f;     // at D = sensor range: beyond it everything is hidden
  // Bounding box of each node's subtree (relative cells), to skip subtrees without unknown cells
  // through the integral image; only for nodes with large subtrees (else box_min_x_ > box_max_x_).
  std::vector<int> box_min_x_, box_max_x_, box_min_y_, box_max_y_;
  std::vector<std::uint8_t> box_check_;
  std::vector<std::ptrdiff_t> box_offsets_;  // 4 per node: integral corners for the current stride
  std::vector<std::ptrdiff_t> offset_;       // dy * stride + dx for the current padded stride
  std::ptrdiff_t offset_stride_ = -1;
  mutable std::vector<float> max_slope_;

  // Padded copies (pad_ cells around the layer): elevation (+inf outside: blocks), 9 * I_cell.
  int pw_ = 0, ph_ = 0;
  std::vector<float> elevation_pad_;
  std::vector<std::uint8_t> info9_pad_;
  std::vector<std::int32_t> integral_;  // (pw_+1) x (ph_+1) integral image of info9_pad_

  GridLayer<float> field_;
  // The layers field_ was computed from (refresh() compares the next ones with them), and
  // refresh()'s scratch: an integral image of changed elevations over the new window.
  GridLayer<float> last_elevation_;
  GridLayer<std::uint8_t> last_traversable_;
  std::vector<std::int32_t> changed_integral_;
  bool pad_holds_last_ = false;  // the padded copies hold last_elevation_ (gainAt() replaces them)
  bool has_field_ = false;
  std::size_t last_traversals_ = 0;
};

}  // namespace haptic_exploration
