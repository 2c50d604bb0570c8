#pragma once
// Algorithm 1: clustering of the cells with non-zero information gain into geometric exploration
// goals G_geom.

#include <cstddef>
#include <string>
#include <vector>

#include "haptic_exploration/common/cell_index.hpp"
#include "haptic_exploration/common/grid_layer.hpp"

namespace haptic_exploration {

struct GoalClusteringParams {
  /// d_cl: a cell joins the closest cluster whose mean is nearer than this [m] (Table 3: 1 m).
  double cluster_radius_m = 1.0;
  /// n_cl^thr: clusters with |A_i| > n_cl^thr members are kept, as Algorithm 1 line 15 says
  /// (strictly greater: a cluster of exactly n_cl^thr cells is dropped). Table 3: 10.
  int min_cluster_size = 10;
  /// d_nu, cell size [m] (Table 3: 0.05 m).
  double resolution_m = 0.05;

  /// Empty when valid, else a message naming the bad field.
  std::string validate() const;
};

struct GoalCluster {
  CellIndex representative;  ///< member closest to the mean (ties: first in row-major order)
  std::size_t size = 0;      ///< |A_i|
  double mean_x = 0.0;       ///< mean member coordinates [cells, map frame cell units]
  double mean_y = 0.0;
};

/// Algorithm 1 on `cells` (duplicates ignored). The visiting order is the row-major order of
/// CellIndex (operator<), whatever the order of the input, so the result is deterministic.
/// "distanceToClosestCluster" is the Euclidean distance from a cell centre to a cluster's running
/// mean; equal distances go to the older cluster. Returns the kept clusters in creation order.
/// @throw std::invalid_argument naming the bad field of `params`.
std::vector<GoalCluster> clusterGoals(std::vector<CellIndex> cells,
                                      const GoalClusteringParams& params);

/// Algorithm 1 on every cell of `information_gain` with a value > 0 (Alg. 2, line 10).
std::vector<GoalCluster> clusterGoals(const GridLayer<float>& information_gain,
                                      const GoalClusteringParams& params);

}  // namespace haptic_exploration
