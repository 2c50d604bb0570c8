#include "haptic_exploration/exploration/exploration_strategy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace haptic_exploration {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// A 3 m x 2 m room (60 x 40 cells at 5 cm), all free and traversable, robot at (5, 20).
StrategyInputs room() {
  StrategyInputs in;
  in.traversable = GridLayer<std::uint8_t>({0, 0}, 60, 40, 1);
  in.geometric = GridLayer<std::int8_t>({0, 0}, 60, 40, 1);
  in.penalty = GridLayer<float>({0, 0}, 60, 40, 0.f);
  in.information_gain = GridLayer<float>({0, 0}, 60, 40, 0.f);
  in.predicted_entropy = GridLayer<float>({0, 0}, 60, 40, kNaN);
  in.robot = {5, 20};
  in.now_s = 100.0;
  in.resolution_m = 0.05;
  return in;
}

void fillBox(GridLayer<float>& layer, int x0, int y0, int x1, int y1, float v) {
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) layer[CellIndex{x, y}] = v;
  }
}

// Apparent obstacle patch: p_geom = 0 and not traversable.
void obstacle(StrategyInputs& in, int x0, int y0, int x1, int y1) {
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      in.geometric[CellIndex{x, y}] = 0;
      in.traversable[CellIndex{x, y}] = 0;
    }
  }
}

TEST(ExplorationStrategy, ExploresTheClosestGoalClusterAsEq23) {
  StrategyInputs in = room();
  fillBox(in.information_gain, 20, 18, 24, 22, 1.5f);  // 25 cells, about 0.85 m away
  fillBox(in.information_gain, 50, 18, 54, 22, 3.0f);  // 25 cells, more informative but farther
  ExplorationStrategy strategy;
  const ExplorationDecision d = strategy.decide(in);
  ASSERT_EQ(d.reason, DecisionReason::kExplore) << d.detail;
  EXPECT_EQ(d.goal, (CellIndex{22, 20}));
  ASSERT_FALSE(d.path.empty());
  EXPECT_EQ(d.path.front(), in.robot);
  EXPECT_EQ(d.path.back(), d.goal);
  EXPECT_NEAR(d.cost, 17 * 0.05, 1e-9);
  EXPECT_EQ(d.candidates.size(), 2u);
  EXPECT_STREQ(toString(d.reason), "explore");
}

TEST(ExplorationStrategy, UnreachableInformativeCellsAreNotGoals) {
  StrategyInputs in = room();
  // A full-height wall of rigid, untraversable but known-free-looking cells at x = 15.
  for (int y = 0; y < 40; ++y) in.traversable[CellIndex{15, y}] = 0;
  fillBox(in.information_gain, 20, 18, 24, 22, 1.0f);  // behind the wall
  ExplorationStrategy strategy;
  const ExplorationDecision d = strategy.decide(in);
  EXPECT_EQ(d.reason, DecisionReason::kFinished);  // work left, none reachable, no obstacles
  EXPECT_NE(d.detail.find("unreachable"), std::string::npos);
  fillBox(in.information_gain, 2, 2, 6, 6, 1.0f);  // reachable
  EXPECT_EQ(strategy.decide(in).goal, (CellIndex{4, 4}));
}

TEST(ExplorationStrategy, ProbesTheClosestApparentObstacleWhileNotLearnedAsEq26) {
  StrategyInputs in = room();
  obstacle(in, 20, 15, 25, 25);  // near patch, boundary x = 20 is 15 cells from the robot
  obstacle(in, 45, 15, 50, 25);  // far patch
  ExplorationStrategy strategy;
  const ExplorationDecision d = strategy.decide(in);
  ASSERT_EQ(d.reason, DecisionReason::kProbeInit) << d.detail;
  EXPECT_EQ(d.goal, (CellIndex{20, 20}));
  EXPECT_EQ(d.path.back(), d.goal);
  EXPECT_NEAR(d.cost, 15 * 0.05, 1e-9);
  // Section 4.5: cells within the clearance (0.25 m = 5 cells) of the goal are cleared.
  EXPECT_FALSE(d.cleared.empty());
  for (const CellIndex c : d.cleared) {
    EXPECT_LE((c.x - 20) * (c.x - 20) + (c.y - 20) * (c.y - 20), 25);
    EXPECT_EQ(in.traversable[c], 0);
  }
}

TEST(ExplorationStrategy, ProbesTheHighestEntropyAboveThresholdAsEq25) {
  StrategyInputs in = room();
  in.predictor_learned = true;
  obstacle(in, 20, 15, 25, 25);
  obstacle(in, 45, 15, 50, 25);
  fillBox(in.predicted_entropy, 20, 15, 25, 25, 0.30f);
  fillBox(in.predicted_entropy, 45, 15, 50, 25, 0.50f);
  in.predicted_entropy[CellIndex{47, 20}] = 0.55f;  // the most informative cell, inside a patch
  ExplorationStrategyParams params;
  params.probe_entropy_tolerance_nat = 0.0;  // the paper's argmax
  ExplorationStrategy strategy(params);
  const ExplorationDecision d = strategy.decide(in);
  ASSERT_EQ(d.reason, DecisionReason::kProbeEntropy) << d.detail;
  EXPECT_EQ(d.goal, (CellIndex{47, 20}));  // 2 cells inside: reachable through the clearance
  EXPECT_EQ(d.path.back(), d.goal);
  EXPECT_FLOAT_EQ(static_cast<float>(d.value), 0.55f);
  // Everything at or below I_thr = 0.26 nat: finished.
  fillBox(in.predicted_entropy, 0, 0, 59, 39, 0.26f);
  const ExplorationDecision done = strategy.decide(in);
  EXPECT_EQ(done.reason, DecisionReason::kFinished);
  EXPECT_FALSE(done.hasGoal());
  EXPECT_EQ(done.unresolved_obstacles, 0u);  // Algorithm 2's condition holds everywhere
}

// Within probe_entropy_tolerance_nat of the highest I_predict the cheapest cell is the goal; a
// cell below that band is not, however close; the band hangs from the best goal still allowed.
TEST(ExplorationStrategy, TakesTheCheapestGoalWithinTheEntropyTolerance) {
  StrategyInputs in = room();  // robot at (5, 20)
  in.predictor_learned = true;
  obstacle(in, 10, 18, 12, 22);
  obstacle(in, 30, 18, 32, 22);
  obstacle(in, 50, 18, 52, 22);
  fillBox(in.predicted_entropy, 10, 18, 12, 22, 0.42f);  // nearest, 0.13 below the top
  fillBox(in.predicted_entropy, 30, 18, 32, 22, 0.50f);  // within 0.1 of the top
  fillBox(in.predicted_entropy, 50, 18, 52, 22, 0.55f);  // the argmax, farthest
  ExplorationStrategyParams params;
  params.blacklist_radius_m = 0.0;
  ASSERT_DOUBLE_EQ(params.probe_entropy_tolerance_nat, 0.1);  // the default
  ExplorationStrategy strategy(params);
  const ExplorationDecision d = strategy.decide(in);
  ASSERT_EQ(d.reason, DecisionReason::kProbeEntropy) << d.detail;
  // The patch at 0.50 nat, its face towards the robot, 0.25 m inside the cleared disc.
  EXPECT_EQ(d.goal.x, 30);
  EXPECT_FLOAT_EQ(static_cast<float>(d.value), 0.50f);
  // A wider band takes the nearest patch; the strict argmax the farthest.
  params.probe_entropy_tolerance_nat = 0.2;
  EXPECT_EQ(ExplorationStrategy(params).decide(in).goal.x, 10);
  params.probe_entropy_tolerance_nat = 0.0;
  EXPECT_EQ(ExplorationStrategy(params).decide(in).goal.x, 50);
  // With the 0.55 nat patch tried, the band hangs from 0.50 and takes in the nearest patch.
  params.probe_entropy_tolerance_nat = 0.1;
  ExplorationStrategy tried(params);
  for (int y = 18; y <= 22; ++y) {
    for (int x = 50; x <= 52; ++x) tried.reportProbed({x, y}, in.now_s);
  }
  const ExplorationDecision next = tried.decide(in);
  ASSERT_EQ(next.reason, DecisionReason::kProbeEntropy) << next.detail;
  EXPECT_EQ(next.goal.x, 10);
  // A negative or non-finite tolerance is refused by name.
  params.probe_entropy_tolerance_nat = -0.1;
  EXPECT_NE(params.validate().find("probe_entropy_tolerance_nat"), std::string::npos);
  params.probe_entropy_tolerance_nat = std::nan("");
  EXPECT_NE(params.validate().find("probe_entropy_tolerance_nat"), std::string::npos);
}

// A curtain (x = 30, y 12-27, 1.4 nat) ends at a door post (y 28-30, 0.55 nat); the robot stands
// nearest the end. Its own I_predict ranks the end cell with the middle, and being cheapest it is
// the goal, where the plate would press the post. Ranked by the mean under the plate
// (probe_footprint_radius_m 0.15 m, 3 cells), the end cells fall below the band and the goal is
// the nearest cell whose footprint holds curtain only (y <= 24).
TEST(ExplorationStrategy, RanksAProbeByTheObstaclesUnderThePlate) {
  StrategyInputs in = room();
  in.predictor_learned = true;
  in.robot = {20, 36};
  obstacle(in, 30, 12, 30, 27);
  obstacle(in, 29, 28, 31, 30);
  fillBox(in.predicted_entropy, 30, 12, 30, 27, 1.4f);
  fillBox(in.predicted_entropy, 29, 28, 31, 30, 0.55f);
  ExplorationStrategyParams params;
  ASSERT_DOUBLE_EQ(params.probe_footprint_radius_m, 0.0);  // the default: the cell alone
  const ExplorationDecision own = ExplorationStrategy(params).decide(in);
  ASSERT_EQ(own.reason, DecisionReason::kProbeEntropy) << own.detail;
  EXPECT_EQ(own.goal, (CellIndex{30, 27}));
  params.probe_footprint_radius_m = 0.15;
  const ExplorationDecision plate = ExplorationStrategy(params).decide(in);
  ASSERT_EQ(plate.reason, DecisionReason::kProbeEntropy) << plate.detail;
  EXPECT_EQ(plate.goal, (CellIndex{30, 24}));
  EXPECT_NEAR(plate.value, 1.4, 1e-6);  // seven curtain cells under the plate
  // A haptic cell (NaN: ground truth, no prediction) under the plate does not count.
  in.predicted_entropy[CellIndex{30, 23}] = kNaN;
  EXPECT_NEAR(ExplorationStrategy(params).decide(in).value, 1.4, 1e-6);
  // A band wide enough for every cell: the nearest, a post cell, whose plate covers the nine
  // post cells and the curtain's end cell (30, 27).
  in.robot = {45, 29};
  params.probe_entropy_tolerance_nat = 10.0;
  const ExplorationDecision post = ExplorationStrategy(params).decide(in);
  ASSERT_EQ(post.reason, DecisionReason::kProbeEntropy) << post.detail;
  ASSERT_EQ(post.goal, (CellIndex{31, 29}));
  EXPECT_NEAR(post.value, (1.4 + 9 * 0.55) / 10.0, 1e-6);
  params.probe_footprint_radius_m = -0.1;
  EXPECT_NE(params.validate().find("probe_footprint_radius_m"), std::string::npos);
  params.probe_footprint_radius_m = std::nan("");
  EXPECT_NE(params.validate().find("probe_footprint_radius_m"), std::string::npos);
}

// A curtain learned passable from its colour with unexplored space behind it: no ground cell
// sees past it and its entropy is below I_thr, so Algorithm 2 alone would finish; the closest of
// its cells beside the unknown is an exploration goal instead, until it is visited.
TEST(ExplorationStrategy, WalksIntoAnObstacleLearnedPassableThatHidesUnexploredSpace) {
  StrategyInputs in = room();  // robot at (5, 20)
  in.predictor_learned = true;
  // A curtain across the room at x = 30-31, learned passable (p-hat = 1) and sure.
  for (int y = 0; y < 40; ++y) {
    for (int x = 30; x <= 31; ++x) in.geometric[CellIndex{x, y}] = 0;
  }
  fillBox(in.predicted_entropy, 30, 0, 31, 39, 0.10f);
  for (int x = 30; x <= 31; ++x) {  // a 0.8 m doorway: rigid posts up to the map's edges
    for (int y = 0; y < 12; ++y) in.traversable[CellIndex{x, y}] = 0;
    for (int y = 28; y < 40; ++y) in.traversable[CellIndex{x, y}] = 0;
  }
  // Everything behind it unobserved.
  for (int y = 0; y < 40; ++y) {
    for (int x = 32; x < 60; ++x) {
      in.geometric[CellIndex{x, y}] = -1;
      in.traversable[CellIndex{x, y}] = 0;
    }
  }
  ExplorationStrategyParams params;
  ASSERT_TRUE(params.explore_through_passable_obstacles);  // on by default
  params.passage_min_unknown_m2 = 0.0;                     // any unobserved cell
  params.explore_through_passable_obstacles = false;       // Algorithm 2 alone
  EXPECT_EQ(ExplorationStrategy(params).decide(in).reason, DecisionReason::kFinished);
  params.explore_through_passable_obstacles = true;
  ExplorationStrategy strategy(params);
  const ExplorationDecision d = strategy.decide(in);
  ASSERT_EQ(d.reason, DecisionReason::kExplore) << d.detail;
  EXPECT_EQ(d.goal, (CellIndex{30, 20}));  // its near row, straight ahead of the robot
  EXPECT_EQ(d.path.back(), d.goal);
  EXPECT_NE(d.detail.find("learned passable"), std::string::npos) << d.detail;
  EXPECT_TRUE(d.passage);
  // Visited (walked into, looked around from): done, and the mission ends by Algorithm 2.
  params.blacklist_radius_m = 5.0;  // the whole curtain
  ExplorationStrategy visiting(params);
  const ExplorationDecision first = visiting.decide(in);
  ASSERT_EQ(first.reason, DecisionReason::kExplore);
  visiting.reportVisited(first.goal, in.now_s);
  const ExplorationDecision after = visiting.decide(in);
  EXPECT_EQ(after.reason, DecisionReason::kFinished) << after.detail;
  // Without the option, or with the curtain not passable, or nothing unknown within 0.5 m of it
  // (passage_reach_m): finished.
  params.explore_through_passable_obstacles = false;
  EXPECT_EQ(ExplorationStrategy(params).decide(in).reason, DecisionReason::kFinished);
  params.explore_through_passable_obstacles = true;
  StrategyInputs rigid = in;
  for (int y = 0; y < 40; ++y) {
    for (int x = 30; x <= 31; ++x) rigid.traversable[CellIndex{x, y}] = 0;
  }
  EXPECT_EQ(ExplorationStrategy(params).decide(rigid).reason, DecisionReason::kFinished);
  // A strip of floor seen behind the cloth (under its hem), too small to be ground: the unknown
  // 0.45 m from the curtain's far row still makes it a passage, 0.55 m away no longer.
  const auto seenUpTo = [&](int last_seen_x) {
    StrategyInputs seen = in;
    for (int y = 0; y < 40; ++y) {
      for (int x = 32; x <= last_seen_x; ++x) {
        seen.geometric[CellIndex{x, y}] = 1;
        seen.traversable[CellIndex{x, y}] = 1;
      }
    }
    return ExplorationStrategy(params).decide(seen);
  };
  EXPECT_EQ(seenUpTo(39).reason, DecisionReason::kExplore);   // unknown from x = 40: 9 cells
  EXPECT_EQ(seenUpTo(41).reason, DecisionReason::kFinished);  // unknown from x = 42: 11 cells
  EXPECT_EQ(seenUpTo(59).reason, DecisionReason::kFinished);
}

// passage_min_unknown_m2: the unobserved space must be a region of that area, or reach the map's
// edge; the ground hidden in a patch of grass (a small unobserved hole in seen floor) is none.
TEST(ExplorationStrategy, APassageNeedsALargeOrOpenUnobservedRegion) {
  StrategyInputs in = room();  // robot at (5, 20), 5 cm cells
  in.predictor_learned = true;
  // A patch of grass learned passable, x = 30-39, y = 15-24, with a 6 x 6 unobserved hole in it
  // (0.09 m^2): the ground between its stalks.
  for (int y = 15; y <= 24; ++y) {
    for (int x = 30; x <= 39; ++x) in.geometric[CellIndex{x, y}] = 0;
  }
  fillBox(in.predicted_entropy, 30, 15, 39, 24, 0.10f);
  for (int y = 17; y <= 22; ++y) {
    for (int x = 32; x <= 37; ++x) {
      in.geometric[CellIndex{x, y}] = -1;
      in.traversable[CellIndex{x, y}] = 0;
    }
  }
  ExplorationStrategyParams params;
  params.explore_through_passable_obstacles = true;
  ASSERT_EQ(params.passage_min_unknown_m2, 1.0);  // the default: the hole is too small
  EXPECT_EQ(ExplorationStrategy(params).decide(in).reason, DecisionReason::kFinished);
  params.passage_min_unknown_m2 = 0.0;  // any unobserved cell
  EXPECT_EQ(ExplorationStrategy(params).decide(in).reason, DecisionReason::kExplore);
  params.passage_min_unknown_m2 = 0.09;  // 36 cells: the hole is large enough
  EXPECT_EQ(ExplorationStrategy(params).decide(in).reason, DecisionReason::kExplore);
  params.passage_min_unknown_m2 = 0.1;  // 40 cells
  const ExplorationDecision small = ExplorationStrategy(params).decide(in);
  EXPECT_EQ(small.reason, DecisionReason::kFinished) << small.detail;
  // The hole reaches the map's edge (an unobserved corridor from it to y = 39): open space.
  StrategyInputs open = in;
  for (int y = 23; y < 40; ++y) {
    open.geometric[CellIndex{35, y}] = -1;
    open.traversable[CellIndex{35, y}] = 0;
  }
  params.passage_min_unknown_m2 = 100.0;
  const ExplorationDecision beyond = ExplorationStrategy(params).decide(open);
  ASSERT_EQ(beyond.reason, DecisionReason::kExplore) << beyond.detail;
  EXPECT_TRUE(beyond.passage);
  params.passage_min_unknown_m2 = -1.0;
  EXPECT_NE(params.validate().find("passage_min_unknown_m2"), std::string::npos);
  params.passage_min_unknown_m2 = std::nan("");
  EXPECT_NE(params.validate().find("passage_min_unknown_m2"), std::string::npos);
}

// Probe goals that were tried (blacklisted) are left out of eq. (25): once only such cells are
// above I_thr the mission ends by the I_thr rule (kFinished), not as "blocked"; a blacklisted
// explore goal still means blocked.
TEST(ExplorationStrategy, FinishesByIthrWhenOnlyTriedProbeGoalsRemain) {
  StrategyInputs in = room();
  in.predictor_learned = true;
  obstacle(in, 45, 15, 50, 25);
  fillBox(in.predicted_entropy, 45, 15, 50, 25, 0.10f);
  in.predicted_entropy[CellIndex{47, 20}] = 0.55f;
  ExplorationStrategyParams params;
  params.blacklist_radius_m = 0.0;
  ExplorationStrategy strategy(params);
  const ExplorationDecision probe = strategy.decide(in);
  ASSERT_EQ(probe.reason, DecisionReason::kProbeEntropy);
  strategy.reportFailure(probe.goal, in.now_s);
  const ExplorationDecision done = strategy.decide(in);
  EXPECT_EQ(done.reason, DecisionReason::kFinished) << done.detail;
  EXPECT_EQ(done.blacklisted_goals, 1u);
  EXPECT_NE(done.detail.find("I_thr"), std::string::npos);
  // It ended on the one cell above I_thr that probing did not resolve.
  EXPECT_EQ(done.unresolved_obstacles, 1u);
  EXPECT_NE(done.detail.find("1 apparent obstacle cells above I_thr could not be probed"),
            std::string::npos)
      << done.detail;
  // An explore goal that was visited (reached, looked around from) is done: still finished.
  fillBox(in.information_gain, 20, 18, 24, 22, 1.f);
  const ExplorationDecision visit = strategy.decide(in);
  ASSERT_EQ(visit.reason, DecisionReason::kExplore);
  strategy.reportVisited(visit.goal, in.now_s);
  const ExplorationDecision still_done = strategy.decide(in);
  EXPECT_EQ(still_done.reason, DecisionReason::kFinished) << still_done.detail;
  EXPECT_EQ(still_done.blacklisted_goals, 2u);
  // An explore goal that was given up on is work left undone: blocked, as before.
  fillBox(in.information_gain, 50, 30, 54, 34, 1.f);
  const ExplorationDecision explore = strategy.decide(in);
  ASSERT_EQ(explore.reason, DecisionReason::kExplore);
  strategy.reportFailure(explore.goal, in.now_s);
  const ExplorationDecision blocked = strategy.decide(in);
  EXPECT_EQ(blocked.reason, DecisionReason::kBlocked)
      << blocked.detail << " goal " << blocked.goal.x << "," << blocked.goal.y;
}

// Apparent obstacles above I_thr that no path reaches end the mission too, counted as unresolved;
// before the predictor is learned, so do unreachable obstacles eq. (26) would touch.
TEST(ExplorationStrategy, UnreachableObstaclesAboveIthrAreCountedWhenFinished) {
  StrategyInputs in = room();
  in.predictor_learned = true;
  for (int y = 0; y < 40; ++y) in.traversable[CellIndex{15, y}] = 0;  // rigid wall, not probed
  obstacle(in, 45, 15, 50, 25);                                       // 6 x 11 = 66 cells
  fillBox(in.predicted_entropy, 45, 15, 50, 25, 0.10f);
  fillBox(in.predicted_entropy, 45, 15, 46, 16, 0.90f);  // 4 cells above I_thr, out of reach
  ExplorationStrategy strategy;
  const ExplorationDecision learned = strategy.decide(in);
  EXPECT_EQ(learned.reason, DecisionReason::kFinished) << learned.detail;
  EXPECT_EQ(learned.unresolved_obstacles, 4u);
  in.predictor_learned = false;
  const ExplorationDecision unlearned = strategy.decide(in);
  EXPECT_EQ(unlearned.reason, DecisionReason::kFinished) << unlearned.detail;
  EXPECT_EQ(unlearned.unresolved_obstacles, 66u);
}

// A probe that failed at an obstacle blacklists probe goals around it, not the exploration of
// the free cells next to it (and a failure reported for an untracked goal still covers both).
TEST(ExplorationStrategy, AFailedProbeDoesNotBlacklistExploringBesideIt) {
  StrategyInputs in = room();
  in.predictor_learned = true;
  obstacle(in, 45, 15, 50, 25);
  fillBox(in.predicted_entropy, 45, 15, 50, 25, 0.10f);
  in.predicted_entropy[CellIndex{47, 20}] = 0.55f;
  ExplorationStrategy strategy;  // blacklist radius 0.5 m = 10 cells
  const ExplorationDecision probe = strategy.decide(in);
  ASSERT_EQ(probe.reason, DecisionReason::kProbeEntropy);
  strategy.reportFailure(probe.goal, in.now_s);       // the tracked goal: a probe failure
  fillBox(in.information_gain, 40, 18, 44, 22, 1.f);  // informative cells 3-7 cells away
  const ExplorationDecision explore = strategy.decide(in);
  ASSERT_EQ(explore.reason, DecisionReason::kExplore) << explore.detail;
  EXPECT_LE(std::abs(explore.goal.x - 47), 10);
  strategy.reportFailure({42, 20}, in.now_s);  // untracked goal: blacklists every kind
  EXPECT_NE(strategy.decide(in).reason, DecisionReason::kExplore);
}

TEST(ExplorationStrategy, GoalsUnderTheRobotAreSkipped) {
  StrategyInputs in = room();
  fillBox(in.information_gain, 3, 18, 7, 22, 1.f);  // around the robot at (5, 20)
  fillBox(in.information_gain, 30, 18, 34, 22, 1.f);
  ExplorationStrategy strategy;
  EXPECT_EQ(strategy.decide(in).goal, (CellIndex{32, 20}));
}

TEST(ExplorationStrategy, GeometricGoalsComeBeforeProbes) {
  StrategyInputs in = room();
  obstacle(in, 8, 15, 10, 25);  // very close obstacle
  fillBox(in.information_gain, 40, 18, 44, 22, 0.2f);
  ExplorationStrategy strategy;
  EXPECT_EQ(strategy.decide(in).reason, DecisionReason::kExplore);
}

TEST(ExplorationStrategy, FailedGoalsAreBlacklistedForAWhile) {
  StrategyInputs in = room();
  fillBox(in.information_gain, 20, 18, 24, 22, 1.f);
  fillBox(in.information_gain, 50, 18, 54, 22, 1.f);
  ExplorationStrategyParams params;
  params.blacklist_duration_s = 60.0;
  ExplorationStrategy strategy(params);
  const ExplorationDecision first = strategy.decide(in);
  ASSERT_EQ(first.goal, (CellIndex{22, 20}));
  strategy.reportFailure(first.goal, 100.0);
  const ExplorationDecision second = strategy.decide(in);
  EXPECT_EQ(second.goal, (CellIndex{52, 20}));
  strategy.reportFailure(second.goal, 100.0);
  const ExplorationDecision none = strategy.decide(in);
  EXPECT_EQ(none.reason, DecisionReason::kBlocked);
  EXPECT_NE(none.detail.find("blacklisted"), std::string::npos);
  in.now_s = 160.0;  // blacklist expired
  EXPECT_EQ(strategy.decide(in).goal, (CellIndex{22, 20}));
}

// A probe goal sampled without its entropy falling stays tried for the mission: the blacklist's
// expiry would send the robot to push the same front again, and the mission could never end by
// the I_thr rule while such cells remain.
TEST(ExplorationStrategy, AProbedGoalStaysTriedAfterTheBlacklistExpires) {
  StrategyInputs in = room();
  in.predictor_learned = true;
  obstacle(in, 45, 15, 50, 25);
  fillBox(in.predicted_entropy, 45, 15, 50, 25, 0.10f);
  in.predicted_entropy[CellIndex{47, 20}] = 0.55f;
  in.predicted_entropy[CellIndex{47, 24}] = 0.50f;  // 4 cells away: inside the 10-cell radius
  ExplorationStrategyParams params;
  params.blacklist_duration_s = 60.0;
  ExplorationStrategy strategy(params);
  const ExplorationDecision probe = strategy.decide(in);
  ASSERT_EQ(probe.goal, (CellIndex{47, 20}));
  strategy.reportProbed(probe.goal, in.now_s);
  EXPECT_THROW(strategy.reportProbed(probe.goal, std::nan("")), std::invalid_argument);
  in.now_s = 100.0 + 1e6;  // far beyond blacklist_duration_s
  const ExplorationDecision done = strategy.decide(in);
  EXPECT_EQ(done.reason, DecisionReason::kFinished) << done.detail;
  EXPECT_EQ(done.unresolved_obstacles, 2u);
  EXPECT_EQ(done.blacklisted_goals, 2u);
  // Probe goals only: exploring the free cells beside the probed front goes on.
  fillBox(in.information_gain, 40, 18, 44, 22, 1.f);
  EXPECT_EQ(strategy.decide(in).reason, DecisionReason::kExplore);
  // A restarted mission (or a clock reset) forgets it.
  strategy.clearBlacklist();
  fillBox(in.information_gain, 40, 18, 44, 22, 0.f);
  EXPECT_EQ(strategy.decide(in).goal, (CellIndex{47, 20}));
}

// A probe is tried within probe_blacklist_radius_m of its goal, what its push measured; a goal
// that could not be reached keeps the wider blacklist_radius_m disc clear.
TEST(ExplorationStrategy, AProbeKeepsOnlyItsOwnDiscTried) {
  StrategyInputs in = room();  // 5 cm cells
  in.predictor_learned = true;
  obstacle(in, 45, 10, 50, 30);
  fillBox(in.predicted_entropy, 45, 10, 50, 30, 0.10f);
  in.predicted_entropy[CellIndex{47, 20}] = 0.55f;
  in.predicted_entropy[CellIndex{47, 25}] = 0.50f;  // 0.25 m from the first
  ExplorationStrategyParams params;
  params.blacklist_radius_m = 0.5;
  params.probe_blacklist_radius_m = 0.2;
  ExplorationStrategy strategy(params);
  const ExplorationDecision probe = strategy.decide(in);
  ASSERT_EQ(probe.goal, (CellIndex{47, 20}));
  strategy.reportProbed(probe.goal, in.now_s);
  ASSERT_EQ(strategy.blacklist().size(), 1u);
  EXPECT_EQ(strategy.blacklist()[0].radius_m, 0.2);
  const ExplorationDecision next = strategy.decide(in);
  ASSERT_EQ(next.reason, DecisionReason::kProbeEntropy) << next.detail;
  EXPECT_EQ(next.goal, (CellIndex{47, 25}));
  // The same neighbour behind a failed goal (0.5 m disc) is kept out.
  ExplorationStrategy failing(params);
  ASSERT_EQ(failing.decide(in).goal, (CellIndex{47, 20}));
  failing.reportFailure(CellIndex{47, 20}, in.now_s);
  EXPECT_EQ(failing.blacklist()[0].radius_m, 0.5);
  EXPECT_NE(failing.decide(in).goal, (CellIndex{47, 25}));
  params.probe_blacklist_radius_m = -0.1;
  EXPECT_NE(params.validate().find("probe_blacklist_radius_m"), std::string::npos);
}

TEST(ExplorationStrategy, NoProgressWithinTimeoutBlacklistsTheGoal) {
  StrategyInputs in = room();
  fillBox(in.information_gain, 20, 18, 24, 22, 1.f);
  ExplorationStrategy strategy;  // progress timeout 30 s, min progress 0.1 m
  ASSERT_TRUE(strategy.decide(in).hasGoal());
  EXPECT_FALSE(strategy.reportProgress(1.0, 100.0));
  EXPECT_FALSE(strategy.reportProgress(0.8, 110.0));   // progress
  EXPECT_FALSE(strategy.reportProgress(0.75, 139.0));  // < 0.1 m better: no progress
  EXPECT_TRUE(strategy.reportProgress(0.75, 140.0));   // 30 s since the last progress
  EXPECT_TRUE(strategy.isBlacklisted({22, 20}, 140.0));
  in.now_s = 141.0;
  EXPECT_EQ(strategy.decide(in).reason, DecisionReason::kBlocked);
  EXPECT_FALSE(strategy.reportProgress(0.75, 142.0));  // nothing tracked any more
}

TEST(ExplorationStrategy, ClockGoingBackwardsClearsTheBlacklist) {
  StrategyInputs in = room();
  fillBox(in.information_gain, 20, 18, 24, 22, 1.f);
  ExplorationStrategy strategy;
  strategy.reportFailure({22, 20}, 100.0);
  in.now_s = 101.0;
  EXPECT_EQ(strategy.decide(in).reason, DecisionReason::kBlocked);
  in.now_s = 3.0;  // simulation reset
  EXPECT_EQ(strategy.decide(in).reason, DecisionReason::kExplore);
  EXPECT_TRUE(strategy.blacklist().empty());
}

TEST(ExplorationStrategy, BadSituationsHaveDefinedOutcomes) {
  ExplorationStrategy strategy;
  StrategyInputs empty;
  EXPECT_EQ(strategy.decide(empty).reason, DecisionReason::kBlocked);
  StrategyInputs outside = room();
  outside.robot = {-1, 5};
  const ExplorationDecision d = strategy.decide(outside);
  EXPECT_EQ(d.reason, DecisionReason::kBlocked);
  EXPECT_EQ(d.detail, "robot outside the map");
  StrategyInputs none = room();
  none.traversable = GridLayer<std::uint8_t>({0, 0}, 60, 40, 0);
  EXPECT_EQ(strategy.decide(none).detail, "no traversable cells");
  StrategyInputs nothing = room();  // no information, no obstacles
  EXPECT_EQ(strategy.decide(nothing).reason, DecisionReason::kFinished);
  // Robot standing inside an apparent obstacle (pushing through) can still leave it.
  StrategyInputs inside = room();
  obstacle(inside, 0, 15, 10, 25);
  fillBox(inside.information_gain, 40, 18, 44, 22, 1.f);
  EXPECT_EQ(strategy.decide(inside).reason, DecisionReason::kExplore);
}

TEST(ExplorationStrategy, CallerMistakesThrow) {
  ExplorationStrategy strategy;
  StrategyInputs in = room();
  in.penalty = GridLayer<float>({0, 0}, 10, 10, 0.f);
  EXPECT_THROW(strategy.decide(in), std::invalid_argument);
  in = room();
  in.now_s = std::nan("");
  EXPECT_THROW(strategy.decide(in), std::invalid_argument);
  in = room();
  in.resolution_m = 0.0;
  EXPECT_THROW(strategy.decide(in), std::invalid_argument);
  ExplorationStrategyParams p;
  p.cluster_radius_m = -1.0;
  EXPECT_NE(p.validate().find("cluster_radius_m"), std::string::npos);
  EXPECT_THROW(ExplorationStrategy{p}, std::invalid_argument);
}

TEST(ExplorationStrategy, ComputesInformationGainFromElevationWhenNotGiven) {
  StrategyInputs in = room();
  in.information_gain = GridLayer<float>();
  in.elevation = GridLayer<float>({0, 0}, 60, 40, 0.f);
  fillBox(in.elevation, 30, 0, 59, 39, kNaN);  // unseen half of the room
  for (int y = 0; y < 40; ++y) {
    for (int x = 30; x < 60; ++x) in.traversable[CellIndex{x, y}] = 0;
  }
  ExplorationStrategy strategy;
  const ExplorationDecision d = strategy.decide(in);
  ASSERT_EQ(d.reason, DecisionReason::kExplore) << d.detail;
  EXPECT_LT(d.goal.x, 30);
}

TEST(ExplorationStrategy, RaisingIthrAtRunTimeEndsProbing) {
  StrategyInputs in = room();
  in.predictor_learned = true;
  obstacle(in, 45, 15, 50, 25);
  fillBox(in.predicted_entropy, 45, 15, 50, 25, 0.50f);
  ExplorationStrategy strategy;
  EXPECT_EQ(strategy.decide(in).reason, DecisionReason::kProbeEntropy);
  strategy.setPredictionEntropyThreshold(0.5);  // 0.50 nat is no longer above I_thr
  EXPECT_EQ(strategy.decide(in).reason, DecisionReason::kFinished);
  EXPECT_THROW(strategy.setPredictionEntropyThreshold(std::nan("")), std::invalid_argument);
  EXPECT_EQ(strategy.params().prediction_entropy_threshold_nat, 0.5);
}

}  // namespace
}  // namespace haptic_exploration
