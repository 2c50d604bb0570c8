#include "haptic_exploration/exploration/detail/goal_commitment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace haptic_exploration::detail {

GoalCommitment::GoalCommitment(double max_commitment_s, double finish_when_only_blacklisted_s)
    : max_commitment_s_(max_commitment_s),
      finish_when_only_blacklisted_s_(finish_when_only_blacklisted_s) {
  if (!std::isfinite(max_commitment_s) || !(max_commitment_s > 0.0)) {
    throw std::invalid_argument("GoalCommitment: max_commitment_s must be finite and > 0, got " +
                                std::to_string(max_commitment_s));
  }
  if (!std::isfinite(finish_when_only_blacklisted_s) || finish_when_only_blacklisted_s < 0.0) {
    throw std::invalid_argument(
        "GoalCommitment: finish_when_only_blacklisted_s must be finite and >= 0, got " +
        std::to_string(finish_when_only_blacklisted_s));
  }
}

bool GoalCommitment::everyGoalTried(const ExplorationDecision& decision, double now_s) {
  if (decision.reason == DecisionReason::kBlocked && decision.blacklisted_goals > 0 &&
      finish_when_only_blacklisted_s_ > 0.0) {
    if (only_blacklisted_since_s_ < 0.0) only_blacklisted_since_s_ = now_s;
    return now_s - only_blacklisted_since_s_ >= finish_when_only_blacklisted_s_;
  }
  only_blacklisted_since_s_ = -1.0;
  return false;
}

void GoalCommitment::hold(double held_s) {
  committed_s_ += held_s;
  if (only_blacklisted_since_s_ >= 0.0) only_blacklisted_since_s_ += held_s;
}

bool goalStillWorthIt(const ExplorationDecision& decision, const TerrainLayers& layers,
                      bool predictor_learned, bool bumper_alive, double min_information_gain,
                      double entropy_threshold_nat, double probe_vicinity_cells) {
  return goalStillWorthIt(decision, layers, layers.information_gain.valueOr(decision.goal, 0.f),
                          predictor_learned, bumper_alive, min_information_gain,
                          entropy_threshold_nat, probe_vicinity_cells);
}

namespace {

/// Whether an apparent obstacle cell within `radius_cells` of `goal` satisfies `wanted`.
template <class Wanted>
bool anyObstacleNear(const TerrainLayers& layers, CellIndex goal, double radius_cells,
                     Wanted wanted) {
  const double r = std::max(0.0, radius_cells);
  const int rc = static_cast<int>(std::floor(r));
  for (int dy = -rc; dy <= rc; ++dy) {
    for (int dx = -rc; dx <= rc; ++dx) {
      if (dx * dx + dy * dy > r * r) continue;
      const CellIndex c{goal.x + dx, goal.y + dy};
      if (layers.geometric.valueOr(c, kGeomUnknown) == kGeomObstacle && wanted(c)) return true;
    }
  }
  return false;
}

}  // namespace

bool goalStillWorthIt(const ExplorationDecision& decision, const TerrainLayers& layers,
                      float goal_information_gain, bool predictor_learned, bool bumper_alive,
                      double min_information_gain, double entropy_threshold_nat,
                      double probe_vicinity_cells) {
  if (!decision.hasGoal()) return false;
  if (!bumper_alive && decision.reason != DecisionReason::kExplore) return false;
  const CellIndex g = decision.goal;
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  switch (decision.reason) {
    case DecisionReason::kExplore:
      return goal_information_gain > std::max(0.0, min_information_gain) &&
             layers.traversable.valueOr(g, 0) == 1;
    case DecisionReason::kProbeInit:
      return !predictor_learned &&
             anyObstacleNear(layers, g, probe_vicinity_cells, [&](CellIndex c) {
               return !std::isfinite(layers.haptic_force.valueOr(c, kNaN));
             });
    case DecisionReason::kProbeEntropy:
      return anyObstacleNear(layers, g, probe_vicinity_cells, [&](CellIndex c) {
        return layers.predicted_entropy.valueOr(c, kNaN) > entropy_threshold_nat;
      });
    default:
      return false;
  }
}

PlanResult planToGoal(const StrategyInputs& in, CellIndex robot, CellIndex goal, bool probe,
                      double clearance_m) {
  const double clearance = clearance_m / in.resolution_m;
  const GridLayer<std::int8_t>& geometric = in.geometric;
  return planPath(
      robot, goal, in.resolution_m,
      [&](CellIndex c) {
        if (!in.traversable.contains(c)) return false;
        if (in.traversable[c] == 1 || c == robot) return true;
        const double dx = c.x - goal.x, dy = c.y - goal.y;
        if (probe && dx * dx + dy * dy <= clearance * clearance) return true;  // Sec. 4.5
        // Leaving an apparent obstacle the robot stands in (pushing through it).
        const double rx = c.x - robot.x, ry = c.y - robot.y;
        return geometric.valueOr(c, kGeomUnknown) == kGeomObstacle &&
               rx * rx + ry * ry <= clearance * clearance;
      },
      [&](CellIndex c) {
        return in.penalty.empty() ? 0.0 : static_cast<double>(in.penalty.valueOr(c, 0.f));
      },
      windowOf(in.traversable));
}

}  // namespace haptic_exploration::detail
