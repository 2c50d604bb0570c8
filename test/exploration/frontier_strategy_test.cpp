// explore_lite's frontier strategy on small hand-built grids: which frontier its cost picks,
// the blacklist for goals without progress or that fail, and the stop when none is left.
#include "haptic_exploration/exploration/frontier_strategy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace haptic_exploration {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// A 3 m x 2 m room (60 x 40 cells at 5 cm), observed (elevation 0), traversable, robot at
// (5, 20).
StrategyInputs room() {
  StrategyInputs in;
  in.traversable = GridLayer<std::uint8_t>({0, 0}, 60, 40, 1);
  in.geometric = GridLayer<std::int8_t>({0, 0}, 60, 40, 1);
  in.elevation = GridLayer<float>({0, 0}, 60, 40, 0.f);
  in.robot = {5, 20};
  in.now_s = 100.0;
  in.resolution_m = 0.05;
  return in;
}

// Unobserved rectangle (traversable, as the terrain model reports unknown cells).
void unknown(StrategyInputs& in, int x0, int y0, int x1, int y1) {
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      in.elevation[CellIndex{x, y}] = kNaN;
      in.geometric[CellIndex{x, y}] = -1;
    }
  }
}

// Near: a 3 x 16 unknown patch at x 12..14 whose ring of frontier cells has 34 cells, 7 cells
// (0.35 m) from the robot. Far: an 11 x 30 patch at x 40..50, ring 2 * 30 + 2 * 9 = 78 cells,
// 35 cells (1.75 m) away.
StrategyInputs twoFrontiers() {
  StrategyInputs in = room();
  unknown(in, 12, 12, 14, 27);
  unknown(in, 40, 5, 50, 34);
  return in;
}

TEST(FrontierStrategy, FindsFrontiersAsRingsOfUnknownCellsBesideKnownFreeOnes) {
  const FrontierStrategy strategy;
  const std::vector<Frontier> frontiers = strategy.search(twoFrontiers());
  ASSERT_EQ(frontiers.size(), 2u);
  // Cheapest first: cost = res * (3 * d - n) (explore_lite's frontierCost).
  EXPECT_EQ(frontiers[0].cells.size(), 78u);
  EXPECT_NEAR(frontiers[0].min_distance_m, 1.75, 1e-9);
  EXPECT_NEAR(frontiers[0].cost, 0.05 * (3.0 * 1.75 - 78.0), 1e-9);
  EXPECT_EQ(frontiers[0].closest, (CellIndex{40, 20}));
  EXPECT_EQ(frontiers[0].centroid, (CellIndex{45, 20}));  // mean (45, 19.5), rounded half up
  EXPECT_EQ(frontiers[1].cells.size(), 34u);
  EXPECT_NEAR(frontiers[1].min_distance_m, 0.35, 1e-9);
  EXPECT_NEAR(frontiers[1].cost, 0.05 * (3.0 * 0.35 - 34.0), 1e-9);
  EXPECT_EQ(frontiers[1].centroid, (CellIndex{13, 20}));  // 442 / 34 = 13
}

TEST(FrontierStrategy, TheCostPicksTheLargestOrTheNearestFrontier) {
  // explore_lite's defaults: one cell of frontier outweighs a third of a metre, so the larger.
  FrontierStrategy largest;
  const ExplorationDecision d = largest.decide(twoFrontiers());
  ASSERT_EQ(d.reason, DecisionReason::kExplore) << d.detail;
  EXPECT_EQ(d.goal, (CellIndex{45, 20}));
  ASSERT_FALSE(d.path.empty());
  EXPECT_EQ(d.path.front(), (CellIndex{5, 20}));
  EXPECT_EQ(d.path.back(), d.goal);
  EXPECT_EQ(d.candidates.size(), 2u);
  // Without the gain term the distance decides: the nearer.
  FrontierStrategyParams nearest_params;
  nearest_params.gain_scale = 0.0;
  FrontierStrategy nearest(nearest_params);
  EXPECT_EQ(nearest.decide(twoFrontiers()).goal, (CellIndex{13, 20}));
  // A potential scale of 3 / 0.05 per cell = 60 per metre: the 1.4 m farther frontier costs
  // 84 more for 44 more cells: the nearer again.
  FrontierStrategyParams heavy;
  heavy.potential_scale = 60.0;
  FrontierStrategy distance_first(heavy);
  EXPECT_EQ(distance_first.decide(twoFrontiers()).goal, (CellIndex{13, 20}));
}

TEST(FrontierStrategy, FrontiersShorterThanTheMinimumAreIgnoredAndNoneLeftFinishes) {
  StrategyInputs in = room();
  FrontierStrategy strategy;
  const ExplorationDecision done = strategy.decide(in);  // everything observed
  EXPECT_EQ(done.reason, DecisionReason::kFinished);
  EXPECT_FALSE(done.hasGoal());
  EXPECT_STREQ(toString(done.reason), "finished");
  // A 2 x 2 unknown patch: a ring of 4 cells, 0.2 m < min_frontier_size 0.75 m.
  unknown(in, 30, 20, 31, 21);
  EXPECT_TRUE(strategy.search(in).empty());
  EXPECT_EQ(strategy.decide(in).reason, DecisionReason::kFinished);
  FrontierStrategyParams any;
  any.min_frontier_size_m = 0.2;
  EXPECT_EQ(FrontierStrategy(any).search(in).size(), 1u);
}

TEST(FrontierStrategy, AGoalWithoutProgressIsBlacklistedAndTheNextTaken) {
  StrategyInputs in = twoFrontiers();
  FrontierStrategy strategy;
  ASSERT_EQ(strategy.decide(in).goal, (CellIndex{45, 20}));
  in.now_s = 130.0;  // 30 s without the distance shrinking: not more than the timeout yet
  EXPECT_EQ(strategy.decide(in).goal, (CellIndex{45, 20}));
  in.robot = {10, 20};  // 5 cells closer at 131 s: progress, the timer restarts
  in.now_s = 131.0;
  EXPECT_EQ(strategy.decide(in).goal, (CellIndex{45, 20}));
  in.now_s = 161.5;  // stuck since 131 s
  const ExplorationDecision next = strategy.decide(in);
  ASSERT_EQ(next.reason, DecisionReason::kExplore);
  EXPECT_EQ(next.goal, (CellIndex{13, 20}));
  EXPECT_EQ(next.blacklisted_goals, 1u);
  EXPECT_TRUE(strategy.isBlacklisted({45, 20}));
  EXPECT_TRUE(strategy.isBlacklisted({49, 24}));   // within 5 cells on both axes
  EXPECT_FALSE(strategy.isBlacklisted({50, 20}));  // 5 cells off: outside
  in.now_s = 192.0;
  const ExplorationDecision blocked = strategy.decide(in);
  EXPECT_EQ(blocked.reason, DecisionReason::kBlocked) << blocked.detail;
  EXPECT_EQ(blocked.blacklisted_goals, 2u);
  // The blacklist is for good (explore_lite never forgets it) until the mission restarts.
  in.now_s = 5000.0;
  EXPECT_EQ(strategy.decide(in).reason, DecisionReason::kBlocked);
  strategy.clearBlacklist();
  EXPECT_EQ(strategy.decide(in).reason, DecisionReason::kExplore);
}

TEST(FrontierStrategy, TimeHeldStillIsNoLackOfProgress) {
  StrategyInputs in = twoFrontiers();
  FrontierStrategy strategy;
  strategy.decide(in);
  strategy.holdTimers(20.0);  // paused for 20 s of the 35 below
  in.now_s = 135.0;
  EXPECT_EQ(strategy.decide(in).goal, (CellIndex{45, 20}));
}

TEST(FrontierStrategy, AFailedGoalIsBlacklisted) {
  StrategyInputs in = twoFrontiers();
  FrontierStrategy strategy;
  const ExplorationDecision first = strategy.decide(in);
  strategy.reportFailure(first.goal);
  EXPECT_EQ(strategy.decide(in).goal, (CellIndex{13, 20}));
}

TEST(FrontierStrategy, UnreachableFrontiersAreNoGoalsAndApparentObstaclesAreWalls) {
  StrategyInputs in = twoFrontiers();
  // An apparent obstacle wall across the room at x = 30 (p_geom 0, untraversable): the far
  // frontier is behind it, out of reach of the search over known free cells.
  for (int y = 0; y < 40; ++y) {
    in.geometric[CellIndex{30, y}] = 0;
    in.traversable[CellIndex{30, y}] = 0;
  }
  FrontierStrategy strategy;
  EXPECT_EQ(strategy.search(in).size(), 1u);
  EXPECT_EQ(strategy.decide(in).goal, (CellIndex{13, 20}));
  // The robot walled in at x = 8 too: no frontier is found from where it stands.
  for (int y = 0; y < 40; ++y) in.traversable[CellIndex{8, y}] = 0;
  for (int y = 0; y < 40; ++y) in.elevation[CellIndex{8, y}] = 0.3f;
  const ExplorationDecision none = strategy.decide(in);
  EXPECT_EQ(none.reason, DecisionReason::kFinished) << none.detail;  // none found from here
}

TEST(FrontierStrategy, ARobotOnUnobservedGroundSearchesFromTheClosestKnownFreeCell) {
  StrategyInputs in = twoFrontiers();
  unknown(in, 3, 18, 7, 22);  // the 5 x 5 cells under the robot were never seen
  FrontierStrategyParams p;
  p.min_frontier_size_m = 0.0;
  const std::vector<Frontier> frontiers = FrontierStrategy(p).search(in);
  ASSERT_EQ(frontiers.size(), 3u);  // the two patches and the one under the robot
  bool under_robot = false;
  for (const Frontier& f : frontiers) under_robot |= f.centroid == CellIndex{5, 20};
  EXPECT_TRUE(under_robot);
}

TEST(FrontierStrategy, BadInputsAreNamed) {
  FrontierStrategyParams p;
  p.progress_timeout_s = 0.0;
  EXPECT_NE(p.validate().find("progress_timeout_s"), std::string::npos);
  EXPECT_THROW(FrontierStrategy{p}, std::invalid_argument);
  p = {};
  p.potential_scale = std::nan("");
  EXPECT_NE(p.validate().find("potential_scale"), std::string::npos);
  StrategyInputs in = room();
  in.elevation = {};
  FrontierStrategy strategy;
  try {
    strategy.decide(in);
    FAIL() << "no elevation accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("elevation"), std::string::npos) << e.what();
  }
  in = room();
  in.now_s = std::nan("");
  EXPECT_THROW(strategy.decide(in), std::invalid_argument);
  in = room();
  in.robot = {100, 100};
  EXPECT_EQ(strategy.decide(in).reason, DecisionReason::kBlocked);
  in = room();
  unknown(in, 0, 0, 59, 39);  // nothing observed yet: no stop
  EXPECT_EQ(strategy.decide(in).reason, DecisionReason::kBlocked);
}

}  // namespace
}  // namespace haptic_exploration
