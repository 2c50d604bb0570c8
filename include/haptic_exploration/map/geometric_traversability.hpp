#pragma once
// Geometric traversability p_geom of eq. (5)-(6) (Fig. 3b): a cell is an (apparent) obstacle when
// the step height to any of its 8 neighbours exceeds t_trav = 0.12 m (Table 3).

#include <cstddef>
#include <cstdint>
#include <string>

#include "haptic_exploration/common/cell_index.hpp"
#include "haptic_exploration/common/field_list.hpp"
#include "haptic_exploration/common/grid_layer.hpp"

namespace haptic_exploration {

class ElevationMap;

/// Values of a geometric traversability layer.
constexpr std::int8_t kGeomUnknown = -1;     ///< the cell itself is unobserved
constexpr std::int8_t kGeomObstacle = 0;     ///< p_geom = 0
constexpr std::int8_t kGeomTraversable = 1;  ///< p_geom = 1

/// How an unobserved 8-neighbour enters eq. (5).
enum class UnknownNeighbourPolicy {
  /// Ignored: the max in eq. (5) runs over the observed neighbours only (an observed cell with no
  /// observed neighbour is traversable). The map frontier then stays traversable, so exploration
  /// can walk up to it; the step is checked as soon as the neighbour is seen.
  kIgnore,
  /// Any unobserved neighbour makes the cell an obstacle (conservative, for planners that must
  /// never step next to the unknown).
  kObstacle,
};

struct GeometricTraversabilityParams {
  /// t_trav, the largest step the robot climbs [m] (Table 3: 0.12 m, hexapod kinematics).
  double max_step_height_m = 0.12;
  UnknownNeighbourPolicy unknown_neighbours = UnknownNeighbourPolicy::kIgnore;
  /// Empty if valid, else a message naming the bad field.
  std::string validate() const;
};

/// The config keys of GeometricTraversabilityParams (common/field_list.hpp).
template <class V>
void visitFields(V& v, GeometricTraversabilityParams& p) {
  v("max_step_height_m", p.max_step_height_m);
  v.enumeration("unknown_neighbours", p.unknown_neighbours,
                {{"ignore", UnknownNeighbourPolicy::kIgnore},
                 {"obstacle", UnknownNeighbourPolicy::kObstacle}});
}

/// p_geom over the window of `elevation` (heights [m], NaN = unobserved): eq. (5) with the step
/// height of eq. (6), Delta = |h_a - h_b|, strictly greater than t_trav is an obstacle. Neighbours
/// outside the layer count as unobserved.
/// @throw std::invalid_argument if params are invalid.
GridLayer<std::int8_t> geometricTraversability(const GridLayer<float>& elevation,
                                               const GeometricTraversabilityParams& params = {});

/// p_geom over the inclusive window [min, max] of map; neighbours just outside the window are
/// read from the map, so the result equals that of a larger window.
/// @throw std::invalid_argument if params are invalid or the box is bad (see elevationLayer).
GridLayer<std::int8_t> geometricTraversability(const ElevationMap& map, CellIndex min,
                                               CellIndex max,
                                               const GeometricTraversabilityParams& params = {});

/// Incremental update after ElevationMap::integrate(): recomputes the cells of `layer` inside
/// [changed_min - 1, changed_max + 1] (a changed height alters its own p_geom and its
/// neighbours'), and returns how many cells were recomputed (0 if the box misses the layer).
/// @throw std::invalid_argument if params are invalid.
std::size_t updateGeometricTraversability(const ElevationMap& map, CellIndex changed_min,
                                          CellIndex changed_max, GridLayer<std::int8_t>& layer,
                                          const GeometricTraversabilityParams& params = {});

/// Free regions smaller than this are no ground (groundLayer): 64 cells of 5 cm are 0.16 m^2,
/// the 0.4 m robot's footprint.
constexpr int kMinGroundCells = 64;

/// Ground: 1 for the geometrically free cells of 8-connected free regions of at least
/// `min_cells` cells, the floor the robot walks on; 0 elsewhere, including the flat top of an
/// obstacle (a box, a curtain's hem seen from above), which is free by eq. (5) but no place to
/// stand. Cells outside the window are not free. @throw std::invalid_argument if min_cells < 1.
GridLayer<std::uint8_t> groundLayer(const GridLayer<std::int8_t>& geometric,
                                    int min_cells = kMinGroundCells);

/// 1 for the cells of `geometric` equal to `value` that lie in 8-connected regions of such cells
/// with at least `min_cells` cells, 0 elsewhere. With `edge_counts`, a region that reaches the
/// window's edge counts whatever its size (it goes on beyond what the window holds; for
/// kGeomUnknown: the unexplored space around the map). groundLayer is
/// largeRegions(geometric, kGeomTraversable, min_cells, false).
/// @throw std::invalid_argument if min_cells < 1.
GridLayer<std::uint8_t> largeRegions(const GridLayer<std::int8_t>& geometric, std::int8_t value,
                                     int min_cells, bool edge_counts);

}  // namespace haptic_exploration
