#pragma once
// The goal choice of explore_lite (m-explore, Horner 2016), the frontier exploration a ROS user
// would run instead of Algorithm 2, on the same dense layers:
//   - a breadth-first search from the robot over the known free cells (observed and plannable,
//     4-connected) finds the frontier cells: unobserved cells with a known free 4-neighbour;
//   - frontier cells are grouped 8-connected into frontiers; those shorter than
//     min_frontier_size_m (cells x resolution) are dropped;
//   - each frontier costs potential_scale * d - gain_scale * n, with d the straight-line
//     distance [m] from the robot to its closest cell and n its number of cells; explore_lite
//     multiplies both terms by the resolution (its distance is already in metres), which does
//     not change the ranking, and the reported cost is its value;
//   - the goal is the cheapest frontier whose centroid is not blacklisted; a goal that keeps its
//     centroid without the distance d shrinking for progress_timeout_s, or that cannot be reached,
//     is blacklisted for good (centroids within blacklist_tolerance_m on both axes);
//   - no frontier left: finished; only blacklisted frontiers left: blocked (the Explorer ends
//     the mission after ExplorerParams::finish_when_only_blacklisted_s).
// Apparent obstacles are walls: nothing is probed, and the layers come without learning.
// The goal cell is the centroid when the robot can reach it through traversable cells (unknown
// cells are traversable, as move_base plans into unknown space), else the frontier's reachable
// cell closest to the centroid; a frontier without a reachable cell is no goal.

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "haptic_exploration/common/cell_index.hpp"
#include "haptic_exploration/common/field_list.hpp"
#include "haptic_exploration/exploration/exploration_strategy.hpp"

namespace haptic_exploration {

struct FrontierStrategyParams {
  /// Weight of the distance to the frontier (explore_lite's launch default: 3).
  double potential_scale = 3.0;
  /// Weight of the frontier size (explore_lite: 1).
  double gain_scale = 1.0;
  /// Frontiers shorter than this are ignored [m] (explore_lite's launch default: 0.75).
  double min_frontier_size_m = 0.75;
  /// A goal whose distance does not shrink for this long is blacklisted [s] (explore_lite: 30).
  double progress_timeout_s = 30.0;
  /// Frontiers whose centroid lies within this of a blacklisted goal on both axes are skipped
  /// [m] (explore_lite: 5 cells of its 5 cm costmap).
  double blacklist_tolerance_m = 0.25;
  /// Frontiers kept in ExplorationDecision::candidates (cheapest first).
  int max_reported_candidates = 100;

  /// Empty when valid, else a message naming the bad field.
  std::string validate() const;
};

/// The config keys of FrontierStrategyParams (common/field_list.hpp).
template <class V>
void visitFields(V& v, FrontierStrategyParams& p) {
  v("potential_scale", p.potential_scale);
  v("gain_scale", p.gain_scale);
  v("min_frontier_size_m", p.min_frontier_size_m);
  v("progress_timeout_s", p.progress_timeout_s);
  v("blacklist_tolerance_m", p.blacklist_tolerance_m);
  v("max_reported_candidates", p.max_reported_candidates);
}

/// One frontier of a search (explore_lite's Frontier).
struct Frontier {
  std::vector<CellIndex> cells;
  CellIndex centroid{};  ///< cell of the mean of the cells' centres
  CellIndex closest{};   ///< the cell closest to the robot
  double min_distance_m = std::numeric_limits<double>::infinity();  ///< robot to `closest`
  double cost = 0.0;  ///< resolution * (potential_scale * min_distance_m - gain_scale * size)
};

class FrontierStrategy {
 public:
  /// @throw std::invalid_argument naming the bad field of `params`.
  explicit FrontierStrategy(FrontierStrategyParams params = {});

  /// The frontiers reachable from the robot over known free cells, cheapest first (ties in
  /// row-major order of their first cell). Unobserved cells are those where `elevation` is NaN;
  /// known free cells are observed cells with traversable = 1. The search starts at the robot's
  /// cell, or, if that is not known free, at the closest known free cell (breadth-first).
  /// @throw std::invalid_argument on an empty elevation layer or layers of another geometry.
  std::vector<Frontier> search(const StrategyInputs& inputs) const;

  /// explore_lite's makePlan: the cheapest frontier that is not blacklisted, as a kExplore
  /// decision with a path through traversable cells. The same goal as the last decision keeps
  /// its progress timer, which restarts whenever its distance shrinks; after progress_timeout_s
  /// without progress the goal is blacklisted and the next one taken. No frontier: kFinished;
  /// only blacklisted or unreachable ones: kBlocked (blacklisted_goals counts them); an empty
  /// map, a map without a known free cell or a robot outside it: kBlocked. A clock going backwards
  /// restarts the progress timer.
  /// @throw std::invalid_argument as search(), or on a non-finite now_s or bad resolution_m.
  ExplorationDecision decide(const StrategyInputs& inputs);

  /// The goal could not be reached (explore_lite blacklists aborted goals): the tracked
  /// frontier's centroid is blacklisted, or `goal` itself when no frontier is tracked.
  void reportFailure(CellIndex goal);
  /// Time the robot was held still on command does not count as lack of progress.
  void holdTimers(double held_s);
  /// Forgets the blacklist and the goal (mission restart).
  void clearBlacklist();
  bool isBlacklisted(CellIndex centroid) const;
  const std::vector<CellIndex>& blacklist() const { return blacklist_; }
  const FrontierStrategyParams& params() const { return params_; }

 private:
  FrontierStrategyParams params_;
  std::vector<CellIndex> blacklist_;
  double resolution_m_ = 0.05;
  bool has_goal_ = false;
  CellIndex goal_centroid_{};
  double best_distance_m_ = std::numeric_limits<double>::infinity();
  double last_progress_s_ = 0.0;
  bool has_clock_ = false;
  double last_now_s_ = 0.0;
};

}  // namespace haptic_exploration
