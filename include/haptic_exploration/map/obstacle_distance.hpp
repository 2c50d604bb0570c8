#pragma once
// Distance to the closest untraversable cell, the "too close to obstacles" inflation of Fig. 3b
// and the obstacle penalty c_d of the path cost eq. (20).

#include <cstdint>
#include <string>

#include "haptic_exploration/common/field_list.hpp"
#include "haptic_exploration/common/grid_layer.hpp"

namespace haptic_exploration {

struct ObstacleDistanceParams {
  /// Cells whose centre is within this distance of an obstacle cell's centre are "too close"
  /// (Fig. 3b, yellow) [m]. The hexapod fits a 0.4 m square (Sec. 5.1): radius 0.2 m.
  double robot_radius_m = 0.2;
  /// c_d at distance 0 (the cost of eq. (20) is in metres of path, so 1.0 makes a 5 cm step right
  /// next to an obstacle cost as much as a ~1 m detour).
  double penalty_weight = 1.0;
  /// c_d reaches 0 at this distance [m] and stays 0 beyond: open space costs plain length.
  double penalty_range_m = 0.6;
  /// Whether unobserved cells (value -1) count as obstacles for the distance (default: no, the
  /// frontier must stay approachable for exploration).
  bool unknown_is_obstacle = false;
  /// Empty if valid, else a message naming the bad field.
  std::string validate() const;
};

/// The config keys of ObstacleDistanceParams (common/field_list.hpp).
template <class V>
void visitFields(V& v, ObstacleDistanceParams& p) {
  v("robot_radius_m", p.robot_radius_m);
  v("penalty_weight", p.penalty_weight);
  v("penalty_range_m", p.penalty_range_m);
  v("unknown_is_obstacle", p.unknown_is_obstacle);
}

/// Layers over the same window as the input traversability layer.
struct ObstacleDistanceLayers {
  /// Euclidean distance [m] between cell centres to the closest obstacle cell in the window
  /// (0 on obstacles; +infinity when the window holds no obstacle).
  GridLayer<float> distance_m;
  /// 1 where a non-obstacle cell lies within robot_radius_m of an obstacle (Fig. 3b yellow).
  GridLayer<std::uint8_t> too_close;
  /// c_d of eq. (20), >= 0, non-increasing with distance.
  GridLayer<float> penalty;
};

/// c_d(d) = w * (1 - d / D)^2 for d < D, else 0 (w = penalty_weight, D = penalty_range_m).
/// Why this shape: eq. (20) needs c_d >= 0 and decreasing with the obstacle distance; the
/// quadratic falls to exactly 0 with zero slope at D, so paths through open space are costed by
/// length alone and the cost field has no kink where A* would bend paths artificially, while near
/// obstacles it rises steeply enough to keep paths centred in passages.
/// @pre params valid, distance_m >= 0 (NaN gives 0).
float obstaclePenalty(double distance_m, const ObstacleDistanceParams& params);

/// Distance transform of a geometric traversability layer (values kGeomObstacle = 0 obstacle,
/// 1 traversable, -1 unknown), exact Euclidean (OpenCV DIST_L2 with DIST_MASK_PRECISE), in
/// metres for cells of cell_size_m. Obstacles outside the window are not seen: pass a window
/// at least penalty_range_m larger than the region of interest.
/// @throw std::invalid_argument if params are invalid or cell_size_m is not finite and > 0.
ObstacleDistanceLayers computeObstacleDistance(const GridLayer<std::int8_t>& traversability,
                                               double cell_size_m,
                                               const ObstacleDistanceParams& params = {});

}  // namespace haptic_exploration
