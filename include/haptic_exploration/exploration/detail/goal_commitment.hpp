#pragma once
// The Explorer's goal commitment: a chosen goal is kept (its path re-planned on the refreshed
// map) while it stays worth going to and for at most ExplorerParams::max_goal_commitment_s,
// and the mission ends once only blacklisted goals have been left for
// finish_when_only_blacklisted_s (as explore_lite stops with only blacklisted frontiers left).
// A part of the Explorer facade, not a stable API.

#include "haptic_exploration/common/cell_index.hpp"
#include "haptic_exploration/exploration/exploration_strategy.hpp"
#include "haptic_exploration/exploration/terrain_model.hpp"
#include "haptic_exploration/planning/astar.hpp"

namespace haptic_exploration::detail {

class GoalCommitment {
 public:
  /// [s]; finish_when_only_blacklisted_s = 0: never end the mission for that.
  /// @throw std::invalid_argument if max_commitment_s is not > 0 or the other is negative.
  explicit GoalCommitment(double max_commitment_s = 60.0,
                          double finish_when_only_blacklisted_s = 60.0);

  /// A goal was chosen at now_s.
  void commit(double now_s) { committed_s_ = now_s; }
  /// Whether the goal of the last commit() may still be kept at now_s.
  bool withinCommitment(double now_s) const { return now_s - committed_s_ < max_commitment_s_; }

  /// Called with every decision: true once every goal left has been blacklisted (kBlocked with
  /// blacklisted goals) for finish_when_only_blacklisted_s in a row; any other decision starts
  /// the count over.
  bool everyGoalTried(const ExplorationDecision& decision, double now_s);

  /// Time held still on command (paused, camera silent) counts neither against the commitment
  /// nor towards everyGoalTried().
  void hold(double held_s);
  /// Forgets the everyGoalTried() count (mission restart).
  void restart() { only_blacklisted_since_s_ = -1.0; }

 private:
  double max_commitment_s_;
  double finish_when_only_blacklisted_s_;
  double committed_s_ = 0.0;
  double only_blacklisted_since_s_ = -1.0;  // < 0: not in that state
};

/// Whether the goal of `decision` is still worth going to on the refreshed `layers`:
/// an exploration goal while it is traversable and its I_model (eq. 8) exceeds
/// max(0, min_information_gain); a probe-init goal (eq. 26) while the predictor is not learned
/// and an apparent obstacle without haptic truth lies within `probe_vicinity_cells` of it; a
/// probe-entropy goal (eq. 25) while an apparent obstacle within `probe_vicinity_cells` of it
/// has I_predict above entropy_threshold_nat. The vicinity is the disc Sec. 4.5 clears for the
/// approach: the robot probes that patch, so a goal cell whose own reading flickers (an edge
/// cell turning traversable, a colour update moving its descriptor) does not end the probe
/// while the patch still holds what was worth probing. Probe goals need a live bumper; a
/// decision without a goal is never worth keeping.
bool goalStillWorthIt(const ExplorationDecision& decision, const TerrainLayers& layers,
                      bool predictor_learned, bool bumper_alive, double min_information_gain,
                      double entropy_threshold_nat, double probe_vicinity_cells);
/// The same with the goal's I_model given (TerrainModel::informationGainAt): `layers` need not
/// hold the information gain.
bool goalStillWorthIt(const ExplorationDecision& decision, const TerrainLayers& layers,
                      float goal_information_gain, bool predictor_learned, bool bumper_alive,
                      double min_information_gain, double entropy_threshold_nat,
                      double probe_vicinity_cells);

/// A fresh path from `robot` to the kept `goal` on the strategy's layers (eq. 20-21): through
/// traversable cells and the robot's own cell; for a probe goal also through the cells within
/// clearance_m of it (Sec. 4.5), and out of an apparent obstacle the robot stands in (cells of
/// it within clearance_m of the robot).
PlanResult planToGoal(const StrategyInputs& in, CellIndex robot, CellIndex goal, bool probe,
                      double clearance_m);

}  // namespace haptic_exploration::detail
