#include "haptic_exploration/planning/dijkstra.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "haptic_exploration/planning/astar.hpp"

namespace haptic_exploration {
namespace {

// Costs to every cell of random seeded grids equal A*'s (itself checked against brute force).
// `dear_fraction` of the cells cost 50-100 to enter: far beyond the queue's window of buckets
// (capped at half a cell step for exactness), so those keys wait in its overflow heap.
void expectAgreementWithAStar(double dear_fraction) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    const CellIndex origin{-7, 3};
    GridLayer<std::uint8_t> free(origin, 20, 16, kCellPassable);
    GridLayer<float> penalty(origin, 20, 16, 0.f);
    for (auto& v : free.data()) v = u(rng) < 0.25 ? kCellBlocked : kCellPassable;
    for (auto& v : penalty.data()) {
      v = static_cast<float>(u(rng) < dear_fraction ? 50.0 + 50.0 * u(rng) : u(rng) * 0.2);
    }
    const CellIndex start = free.cellAt(rng() % free.size());
    free[start] = kCellPassable;
    const CostField field = costToAllFrom(start, free, penalty, 0.05);
    const auto passable = [&](CellIndex c) { return free.valueOr(c, 0) == kCellPassable; };
    const auto pen = [&](CellIndex c) { return static_cast<double>(penalty[c]); };
    const SearchWindow window{origin, 20, 16};
    for (std::size_t i = 0; i < free.size(); ++i) {
      const CellIndex goal = free.cellAt(i);
      const PlanResult r = planPath(start, goal, 0.05, passable, pen, window);
      if (r.status == PlanStatus::kOk) {
        EXPECT_NEAR(field.costTo(goal), r.cost, 1e-9);
        const std::vector<CellIndex> path = field.pathTo(goal);
        ASSERT_FALSE(path.empty());
        EXPECT_EQ(path.front(), start);
        EXPECT_EQ(path.back(), goal);
      } else {
        EXPECT_FALSE(field.reachable(goal));
        EXPECT_TRUE(field.pathTo(goal).empty());
      }
    }
  }
}

TEST(CostToAll, AgreesWithAStarToEveryCellOfRandomSeededGrids) { expectAgreementWithAStar(0.0); }

TEST(CostToAll, AgreesWithAStarWhenDearCellsOverflowTheQueue) { expectAgreementWithAStar(0.3); }

// Costs beyond any bucket index (1e19 at 1 m cells): the cheaper of two dear routes still wins.
//   y=4 BBBBBBB   route B: 10 steps, its first cell costs 1e19
//   y=3 B#####B
//   y=2 S#####G
//   y=1 AAAAAAA   route A: 8 steps, its first cell costs 3e19
//   y=0 #######
TEST(CostToAll, CostsBeyondAnyBucketIndexStayExact) {
  const char* rows[5] = {"#######", "AAAAAAA", "S#####G", "B#####B", "BBBBBBB"};
  GridLayer<std::uint8_t> free({0, 0}, 7, 5, kCellBlocked);
  GridLayer<float> penalty({0, 0}, 7, 5, 0.f);
  for (int y = 0; y < 5; ++y) {
    for (int x = 0; x < 7; ++x) {
      if (rows[y][x] != '#') free[CellIndex{x, y}] = kCellPassable;
    }
  }
  penalty[CellIndex{0, 1}] = 3e19f;
  penalty[CellIndex{0, 3}] = 1e19f;
  for (const double res : {1.0, 1e-6}) {
    const CostField field = costToAllFrom({0, 2}, free, penalty, res);
    EXPECT_NEAR(field.costTo({6, 2}), 1e19f + 10.0 * res, 1e-12 * 1e19) << res;
    EXPECT_EQ(field.pathTo({6, 2}).size(), 11u) << res;
  }
}

TEST(CostToAll, TerminalCellsAreEnteredButNotCrossed) {
  // Row: S . T .   -- T terminal: reachable at cost 2, the cell behind it is not.
  GridLayer<std::uint8_t> free({0, 0}, 4, 1, kCellPassable);
  free[CellIndex{2, 0}] = kCellTerminal;
  const CostField field = costToAllFrom({0, 0}, free, GridLayer<float>(), 1.0);
  EXPECT_DOUBLE_EQ(field.costTo({2, 0}), 2.0);
  EXPECT_FALSE(field.reachable({3, 0}));
  EXPECT_EQ(field.pathTo({2, 0}).size(), 3u);
}

TEST(CostToAll, BlockedStartIsStillExpandedAndOutsideStartGivesNothing) {
  GridLayer<std::uint8_t> free({0, 0}, 3, 1, kCellPassable);
  free[CellIndex{0, 0}] = kCellBlocked;  // robot standing inside an apparent obstacle
  const GridLayer<float> cost = costToAll({0, 0}, free, GridLayer<float>(), 0.5);
  EXPECT_FLOAT_EQ((cost[CellIndex{2, 0}]), 1.0f);
  const GridLayer<float> none = costToAll({5, 5}, free, GridLayer<float>(), 0.5);
  for (float v : none.data()) EXPECT_TRUE(std::isinf(v));
}

TEST(CostToAll, MaxCostLimitsTheSearch) {
  GridLayer<std::uint8_t> free({0, 0}, 10, 1, kCellPassable);
  const CostField field = costToAllFrom({0, 0}, free, GridLayer<float>(), 1.0, 3.5);
  EXPECT_TRUE(field.reachable({3, 0}));
  EXPECT_FALSE(field.reachable({4, 0}));
}

TEST(CostToAll, BadArgumentsThrow) {
  GridLayer<std::uint8_t> free({0, 0}, 3, 3, kCellPassable);
  EXPECT_THROW(costToAll({0, 0}, free, GridLayer<float>({0, 0}, 2, 3), 1.0), std::invalid_argument);
  EXPECT_THROW(costToAll({0, 0}, free, GridLayer<float>({0, 0}, 3, 3, -1.f), 1.0),
               std::invalid_argument);
  EXPECT_THROW(costToAll({0, 0}, free, GridLayer<float>(), -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace haptic_exploration
