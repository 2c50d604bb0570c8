#pragma once
// What the Explorer hands the goal strategy (Alg. 2): the terrain model's layers as the robot
// may use them. A part of the Explorer facade, not a stable API.

#include <Eigen/Core>
#include <optional>

#include "haptic_exploration/exploration/exploration_strategy.hpp"
#include "haptic_exploration/exploration/terrain_model.hpp"

namespace haptic_exploration::detail {

struct StrategyViewOptions {
  /// Cells this close to the robot stay plannable even when too close to an obstacle [m].
  double escape_radius_m = 0.3;
  /// Exploration goals need at least this I_model (eq. 8); 0 = any I_model > 0.
  double min_information_gain = 0.0;
  /// Exploration goals only within this distance of `explore_center` [m]; 0 = anywhere.
  double max_explore_distance_m = 0.0;
  /// Where the mission started; no limit while unset.
  std::optional<Eigen::Vector2d> explore_center;
  /// false: no probing, and apparent obstacles without haptic truth are untraversable.
  bool bumper_alive = true;
  /// false: information_gain is left empty and the terrain's pending field is not computed
  /// (a path to a kept goal needs none of it).
  bool information_gain = true;
};

/// The strategy's inputs at robot_xy and now_s:
/// - traversable: p_hat of eq. (4), minus the cells within the robot radius of an untraversable
///   cell (too_close) farther than escape_radius_m from the robot, so the 0.4 m robot keeps
///   clear of obstacles but can always leave the spot it stands on;
/// - geometric: p_geom, with depressions passed as unknown (nothing there to push or probe);
/// - information_gain: I_model, zero below min_information_gain, on apparent obstacles (goals
///   are ground to look around from, not a curtain pushed through) and beyond
///   max_explore_distance_m of the start;
/// - predicted_entropy and predictor_learned from the predictor while learning with a live
///   bumper; in the baseline or with a dead bumper an all-NaN entropy layer marked learned
///   (no probe goal), and with a dead bumper the unprobed apparent obstacles are untraversable
///   (see maskUnprobedObstacles).
StrategyInputs strategyInputsFor(const TerrainModel& terrain, const Eigen::Vector2d& robot_xy,
                                 double now_s, const StrategyViewOptions& options);

/// Without a bumper, eq. (4) falls back to the baseline's rule for apparent obstacles without
/// haptic truth: untraversable in `in.traversable`, and kept at the robot radius like any
/// obstacle (the distance layers were computed with them passable), except within
/// escape_radius_m of the robot.
void maskUnprobedObstacles(const TerrainModel& terrain, const Eigen::Vector2d& robot_xy,
                           double escape_radius_m, StrategyInputs& in);

/// Whether the robot is boxed in: fewer than `limit` cells of `in.traversable` are reachable
/// from `in.robot` (8-connected; the fill stops at `limit`, so it costs at most that many cells).
bool boxedIn(const StrategyInputs& in, std::size_t limit);

}  // namespace haptic_exploration::detail
