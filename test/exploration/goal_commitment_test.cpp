// The Explorer's goal commitment: how long a goal is kept, when it is still worth going to,
// re-planning to it with the Sec. 4.5 clearance, and the end of a mission with only
// blacklisted goals left.
#include "haptic_exploration/exploration/detail/goal_commitment.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace haptic_exploration::detail {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

ExplorationDecision blockedWithBlacklisted(std::size_t blacklisted) {
  ExplorationDecision d;
  d.reason = DecisionReason::kBlocked;
  d.blacklisted_goals = blacklisted;
  return d;
}

TEST(GoalCommitment, AGoalIsKeptForLessThanTheCommitmentTimeHeldTimeNotCounted) {
  GoalCommitment c(60.0, 0.0);
  c.commit(10.0);
  EXPECT_TRUE(c.withinCommitment(69.9));
  EXPECT_FALSE(c.withinCommitment(70.0));
  c.hold(5.0);  // paused for 5 s
  EXPECT_TRUE(c.withinCommitment(74.9));
  EXPECT_FALSE(c.withinCommitment(75.0));
}

TEST(GoalCommitment, OnlyBlacklistedGoalsForTheConfiguredTimeEndTheMission) {
  GoalCommitment c(60.0, 30.0);
  EXPECT_FALSE(c.everyGoalTried(blockedWithBlacklisted(2), 100.0));
  EXPECT_FALSE(c.everyGoalTried(blockedWithBlacklisted(1), 129.9));
  EXPECT_TRUE(c.everyGoalTried(blockedWithBlacklisted(1), 130.0));
  // A decision with a goal (or blocked without blacklisted goals) starts the count over.
  ExplorationDecision explore;
  explore.reason = DecisionReason::kExplore;
  EXPECT_FALSE(c.everyGoalTried(explore, 131.0));
  EXPECT_FALSE(c.everyGoalTried(blockedWithBlacklisted(1), 140.0));
  EXPECT_FALSE(c.everyGoalTried(blockedWithBlacklisted(0), 175.0));
  EXPECT_FALSE(c.everyGoalTried(blockedWithBlacklisted(1), 180.0));
  // Held time does not count; restart() forgets the count.
  c.hold(10.0);
  EXPECT_FALSE(c.everyGoalTried(blockedWithBlacklisted(1), 219.9));
  EXPECT_TRUE(c.everyGoalTried(blockedWithBlacklisted(1), 220.0));
  c.restart();
  EXPECT_FALSE(c.everyGoalTried(blockedWithBlacklisted(1), 221.0));
}

TEST(GoalCommitment, ZeroFinishTimeNeverEndsTheMissionAndBadTimesThrow) {
  GoalCommitment c(60.0, 0.0);
  EXPECT_FALSE(c.everyGoalTried(blockedWithBlacklisted(3), 0.0));
  EXPECT_FALSE(c.everyGoalTried(blockedWithBlacklisted(3), 1e6));
  EXPECT_THROW(GoalCommitment(0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(GoalCommitment(1.0, -1.0), std::invalid_argument);
  EXPECT_THROW(GoalCommitment(std::nan(""), 1.0), std::invalid_argument);
}

/// w x h layers of traversable cells from (0, 0), nothing probed or predicted.
TerrainLayers layersOf(int w, int h) {
  TerrainLayers l;
  l.traversable = GridLayer<std::uint8_t>({0, 0}, w, h, 1);
  l.geometric = GridLayer<std::int8_t>({0, 0}, w, h, kGeomTraversable);
  l.information_gain = GridLayer<float>({0, 0}, w, h, 0.f);
  l.haptic_force = GridLayer<float>({0, 0}, w, h, kNaN);
  l.predicted_entropy = GridLayer<float>({0, 0}, w, h, kNaN);
  return l;
}

/// 3 x 1 layers over cells (0, 0), (1, 0), (2, 0).
TerrainLayers rowLayers() { return layersOf(3, 1); }

ExplorationDecision goalAt(DecisionReason reason, CellIndex goal) {
  ExplorationDecision d;
  d.reason = reason;
  d.goal = goal;
  return d;
}

TEST(GoalStillWorthIt, AnExplorationGoalWhileInformativeAndTraversable) {
  TerrainLayers l = rowLayers();
  const ExplorationDecision d = goalAt(DecisionReason::kExplore, {1, 0});
  l.information_gain[{1, 0}] = 12.f;
  EXPECT_TRUE(goalStillWorthIt(d, l, false, true, 10.0, 0.26, 0.0));
  EXPECT_TRUE(goalStillWorthIt(d, l, false, false, 10.0, 0.26, 0.0));  // no bumper needed
  EXPECT_FALSE(goalStillWorthIt(d, l, false, true, 12.0, 0.26, 0.0));  // not above the minimum
  l.information_gain[{1, 0}] = 0.5f;
  EXPECT_TRUE(goalStillWorthIt(d, l, false, true, 0.0, 0.26, 0.0));   // Alg. 2: I_model > 0
  EXPECT_TRUE(goalStillWorthIt(d, l, false, true, -1.0, 0.26, 0.0));  // (never below 0)
  l.traversable[{1, 0}] = 0;
  EXPECT_FALSE(goalStillWorthIt(d, l, false, true, 0.0, 0.26, 0.0));
  // Outside the layers: nothing known there any more.
  EXPECT_FALSE(
      goalStillWorthIt(goalAt(DecisionReason::kExplore, {5, 0}), l, false, true, 0.0, 0.26, 0.0));
}

TEST(GoalStillWorthIt, AProbeInitGoalWhileUnprobedAndThePredictorUnlearned) {
  TerrainLayers l = rowLayers();
  l.geometric[{2, 0}] = kGeomObstacle;
  const ExplorationDecision d = goalAt(DecisionReason::kProbeInit, {2, 0});
  EXPECT_TRUE(goalStillWorthIt(d, l, false, true, 10.0, 0.26, 0.0));
  EXPECT_FALSE(goalStillWorthIt(d, l, true, true, 10.0, 0.26, 0.0));    // learned: eq. 26 is over
  EXPECT_FALSE(goalStillWorthIt(d, l, false, false, 10.0, 0.26, 0.0));  // probing needs the bumper
  l.haptic_force[{2, 0}] = 1.5f;                                        // probed
  EXPECT_FALSE(goalStillWorthIt(d, l, false, true, 10.0, 0.26, 0.0));
}

TEST(GoalStillWorthIt, AProbeEntropyGoalWhileAboveIthrAndNoGoalNever) {
  TerrainLayers l = rowLayers();
  const ExplorationDecision d = goalAt(DecisionReason::kProbeEntropy, {0, 0});
  l.geometric[{0, 0}] = kGeomObstacle;
  l.predicted_entropy[{0, 0}] = 0.3f;
  EXPECT_TRUE(goalStillWorthIt(d, l, true, true, 10.0, 0.26, 0.0));
  EXPECT_FALSE(goalStillWorthIt(d, l, true, true, 10.0, 0.35, 0.0));
  EXPECT_FALSE(goalStillWorthIt(d, l, true, false, 10.0, 0.26, 0.0));
  EXPECT_FALSE(
      goalStillWorthIt(goalAt(DecisionReason::kFinished, {0, 0}), l, true, true, 0.0, 0.0, 0.0));
  EXPECT_FALSE(
      goalStillWorthIt(goalAt(DecisionReason::kBlocked, {0, 0}), l, true, true, 0.0, 0.0, 0.0));
}

/// 10 x 1 corridor at 5 cm: free cells 0..6, an apparent obstacle 7..9.
StrategyInputs corridor() {
  StrategyInputs in;
  in.resolution_m = 0.05;
  in.traversable = GridLayer<std::uint8_t>({0, 0}, 10, 1, 1);
  in.geometric = GridLayer<std::int8_t>({0, 0}, 10, 1, kGeomTraversable);
  for (int x = 7; x < 10; ++x) {
    in.traversable[{x, 0}] = 0;
    in.geometric[{x, 0}] = kGeomObstacle;
  }
  return in;
}

TEST(PlanToGoal, AProbeGoalIsReachedThroughItsClearanceAndAnExplorationGoalIsNot) {
  const StrategyInputs in = corridor();
  // The probe goal (9, 0) with 0.15 m = 3 cells of clearance: cells 7, 8, 9 are passable.
  const PlanResult probe = planToGoal(in, {0, 0}, {9, 0}, true, 0.15);
  ASSERT_EQ(probe.status, PlanStatus::kOk);
  EXPECT_EQ(probe.cells.size(), 10u);
  EXPECT_NEAR(probe.cost, 9 * 0.05, 1e-9);
  // 0.05 m = 1 cell clears only cells 8 and 9: cell 7 blocks the way.
  EXPECT_NE(planToGoal(in, {0, 0}, {9, 0}, true, 0.05).status, PlanStatus::kOk);
  // The same cell as an exploration goal is not passable.
  EXPECT_NE(planToGoal(in, {0, 0}, {9, 0}, false, 0.15).status, PlanStatus::kOk);
}

TEST(PlanToGoal, ARobotInsideAnApparentObstacleMayLeaveThroughIt) {
  const StrategyInputs in = corridor();
  // Standing at (9, 0), pushing through: the obstacle cells within 0.15 m of it let it out.
  const PlanResult out = planToGoal(in, {9, 0}, {2, 0}, false, 0.15);
  ASSERT_EQ(out.status, PlanStatus::kOk);
  EXPECT_EQ(out.cells.front(), (CellIndex{9, 0}));
  EXPECT_EQ(out.cells.back(), (CellIndex{2, 0}));
  EXPECT_NE(planToGoal(in, {9, 0}, {2, 0}, false, 0.05).status, PlanStatus::kOk);
}

/// 7 x 7 layers of traversable cells around (3, 3).
TerrainLayers squareLayers() { return layersOf(7, 7); }

TEST(GoalStillWorthIt, AProbeGoalWhoseCellFlickersIsKeptWhileItsVicinityIsAboveIthr) {
  TerrainLayers l = squareLayers();
  const ExplorationDecision d = goalAt(DecisionReason::kProbeEntropy, {3, 3});
  // The goal cell turned traversable (an edge cell of the fence in one noisy frame); an
  // apparent obstacle two cells away is still above I_thr.
  l.geometric[{3, 5}] = kGeomObstacle;
  l.predicted_entropy[{3, 5}] = 0.9f;
  EXPECT_FALSE(goalStillWorthIt(d, l, true, true, 10.0, 0.26, 0.0));  // the goal cell alone
  EXPECT_FALSE(goalStillWorthIt(d, l, true, true, 10.0, 0.26, 1.9));  // 2 cells: outside
  EXPECT_TRUE(goalStillWorthIt(d, l, true, true, 10.0, 0.26, 2.0));   // on the disc's rim
  // (2, 5) lies sqrt(5) = 2.24 cells away: inside a 2.3-cell disc, not inside a 2.2-cell one.
  l.geometric[{3, 5}] = kGeomTraversable;
  l.geometric[{2, 5}] = kGeomObstacle;
  l.predicted_entropy[{2, 5}] = 0.9f;
  EXPECT_FALSE(goalStillWorthIt(d, l, true, true, 10.0, 0.26, 2.2));
  EXPECT_TRUE(goalStillWorthIt(d, l, true, true, 10.0, 0.26, 2.3));
  // Below I_thr, or no longer an apparent obstacle: the patch is done.
  l.predicted_entropy[{2, 5}] = 0.2f;
  EXPECT_FALSE(goalStillWorthIt(d, l, true, true, 10.0, 0.26, 3.0));
  l.predicted_entropy[{2, 5}] = 0.9f;
  l.geometric[{2, 5}] = kGeomTraversable;
  EXPECT_FALSE(goalStillWorthIt(d, l, true, true, 10.0, 0.26, 3.0));
  // Cells beyond the layers count as unknown, never as obstacles.
  EXPECT_FALSE(goalStillWorthIt(goalAt(DecisionReason::kProbeEntropy, {0, 0}), l, true, true, 10.0,
                                0.26, 3.0));
}

TEST(GoalStillWorthIt, AProbeInitGoalIsKeptWhileAnUnprobedObstacleIsInItsVicinity) {
  TerrainLayers l = squareLayers();
  const ExplorationDecision d = goalAt(DecisionReason::kProbeInit, {3, 3});
  l.geometric[{4, 3}] = kGeomObstacle;
  EXPECT_FALSE(goalStillWorthIt(d, l, false, true, 10.0, 0.26, 0.0));
  EXPECT_TRUE(goalStillWorthIt(d, l, false, true, 10.0, 0.26, 1.0));
  l.haptic_force[{4, 3}] = 0.8f;  // probed
  EXPECT_FALSE(goalStillWorthIt(d, l, false, true, 10.0, 0.26, 1.0));
}

}  // namespace
}  // namespace haptic_exploration::detail
