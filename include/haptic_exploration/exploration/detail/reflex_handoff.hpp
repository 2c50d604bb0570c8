#pragma once
// Between the Explorer's path and its reflexes (Sec. 5.1): which apparent obstacle lies ahead on
// the path (the push reflex's trigger) and which bumper readings are haptic ground truth. A part
// of the Explorer facade, not a stable API.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "haptic_exploration/common/grid_layer.hpp"
#include "haptic_exploration/exploration/reflexes.hpp"
#include "haptic_exploration/map/elevation_map.hpp"
#include "haptic_exploration/map/geometric_traversability.hpp"

namespace haptic_exploration::detail {

/// Distance from robot_xy to the first apparent obstacle cell (p_geom = 0 in `geometric`,
/// whatever its predicted traversability) among the points of `path` from the one nearest to
/// the robot up to lookahead_m along the path [m]; +inf when there is none. `map` gives the
/// cells of the path points.
double apparentObstacleAhead(const std::vector<Eigen::Vector2d>& path,
                             const Eigen::Vector2d& robot_xy, double lookahead_m,
                             const GridLayer<std::int8_t>& geometric, const ElevationMap& map);

/// Pushing into an apparent obstacle or sampling one after the force exceeded F_trav.
inline bool isProbing(ReflexMode mode) {
  return mode == ReflexMode::kPushThrough || mode == ReflexMode::kSampling;
}

/// A bumper reading can be haptic ground truth for the cells under the bumper edge only while
/// probing, and only in contact (at or above contact_force_N; below it the plate is free); while
/// the contact settles, ContactSettling keeps only the readings above F_trav.
inline bool isHapticGroundTruth(ReflexMode mode, double force_N, double contact_force_N) {
  return isProbing(mode) && force_N >= contact_force_N;
}

/// Whether a passage goal is done: the robot reached it, or a reflex took over within reach_m of
/// it (the push-through reflex carries the robot past the goal). A reflex that takes over farther
/// away met another apparent obstacle on the way there (a curtain the path crosses), and the
/// passage is still ahead.
inline bool passageVisited(const Eigen::Vector2d& robot_xy, const Eigen::Vector2d& goal_xy,
                           double reach_m, bool reflex_took_over, bool goal_reached) {
  return goal_reached || (reflex_took_over && (goal_xy - robot_xy).norm() <= reach_m);
}

}  // namespace haptic_exploration::detail
