#pragma once
// One-to-many path costs (eq. 20-21) from the robot to every cell of a dense window: the single
// search behind the "closest goal" choices of eq. (23) and (26). Same edges, costs and corner
// rule as planPath (astar.hpp), so costs agree with A* to rounding.

#include <cstdint>
#include <limits>
#include <vector>

#include "haptic_exploration/common/cell_index.hpp"
#include "haptic_exploration/common/grid_layer.hpp"

namespace haptic_exploration {

/// Values of the `passable` layer given to the cost-field search.
enum CellPassability : std::uint8_t {
  kCellBlocked = 0,   ///< never entered
  kCellPassable = 1,  ///< entered and expanded
  /// Entered as a final cell but never expanded through, and not a side cell of diagonal steps:
  /// lets one search price the approach to apparent obstacles (eq. 26) without crossing them.
  kCellTerminal = 2,
};

/// Result of costToAllFrom: path costs and parent steps for one start cell.
class CostField {
 public:
  CostField() = default;

  CellIndex start() const { return start_; }
  /// Path cost [m + penalty units] of every cell of the window; +inf where unreachable.
  const GridLayer<double>& costs() const { return cost_; }
  bool reachable(CellIndex c) const;
  /// Cost to `c`, +inf when unreachable or outside the window.
  double costTo(CellIndex c) const;
  /// Cells from the start to `goal` inclusive; empty when unreachable or outside the window.
  std::vector<CellIndex> pathTo(CellIndex goal) const;
  /// Nodes expanded by the search.
  std::size_t expansions() const { return expansions_; }

 private:
  friend CostField costToAllFrom(CellIndex, const GridLayer<std::uint8_t>&, const GridLayer<float>&,
                                 double, double);
  CellIndex start_{};
  GridLayer<double> cost_;
  GridLayer<std::uint8_t> parent_;  // direction code of the step into the cell, 8 = none
  std::size_t expansions_ = 0;
};

/// Dijkstra from `start` over the window of `passable` (values CellPassability).
/// The start cell is expanded even if it is not passable (the robot stands on it), so a robot
/// inside an apparent obstacle can still leave it. A start outside the window yields a field
/// that is +inf everywhere.
/// @param penalty c_d of eq. (20) for entering each cell; either empty (zero penalty) or the
///        same origin and size as `passable`; values >= 0, +inf acts as blocked.
/// @param resolution_m cell size d_nu [m].
/// @param max_cost_m search stops past this cost; farther cells stay +inf.
/// @throw std::invalid_argument on resolution_m not finite > 0, max_cost_m NaN, a penalty layer
///        of another geometry, or a NaN/negative penalty value.
CostField costToAllFrom(CellIndex start, const GridLayer<std::uint8_t>& passable,
                        const GridLayer<float>& penalty, double resolution_m,
                        double max_cost_m = std::numeric_limits<double>::infinity());

/// Costs only, as float (+inf unreachable); see costToAllFrom.
GridLayer<float> costToAll(CellIndex start, const GridLayer<std::uint8_t>& passable,
                           const GridLayer<float>& penalty, double resolution_m);

}  // namespace haptic_exploration
