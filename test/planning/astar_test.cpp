#include "haptic_exploration/planning/astar.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "haptic_exploration/common/grid_layer.hpp"
#include "haptic_exploration/planning/dijkstra.hpp"

namespace haptic_exploration {
namespace {

constexpr double kSqrt2 = 1.4142135623730951;

// Brute force reference: Bellman-Ford style relaxation until nothing changes, on the same
// eq. (20) edges and corner rule, written independently of the planner.
std::vector<double> bruteForceCosts(const GridLayer<std::uint8_t>& free,
                                    const GridLayer<float>& penalty, CellIndex start, double res) {
  const int w = free.width(), h = free.height();
  std::vector<double> cost(free.size(), std::numeric_limits<double>::infinity());
  cost[free.offset(start)] = 0.0;
  const auto isFree = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < w && y < h && free[CellIndex{x, y}] != 0;
  };
  bool changed = true;
  while (changed) {
    changed = false;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const double c = cost[free.offset({x, y})];
        if (!std::isfinite(c)) continue;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            if (dx == 0 && dy == 0) continue;
            if (!isFree(x + dx, y + dy)) continue;
            if (dx != 0 && dy != 0 && !(isFree(x + dx, y) && isFree(x, y + dy))) continue;
            const double len = (dx != 0 && dy != 0) ? kSqrt2 * res : res;
            const double nc = c + len + penalty[CellIndex{x + dx, y + dy}];
            double& target = cost[free.offset({x + dx, y + dy})];
            if (nc < target - 1e-12) {
              target = nc;
              changed = true;
            }
          }
        }
      }
    }
  }
  return cost;
}

struct RandomGrid {
  GridLayer<std::uint8_t> free;
  GridLayer<float> penalty;
};

RandomGrid makeRandomGrid(std::mt19937& rng, int w, int h, double obstacle_fraction,
                          double least_penalty = 0.0) {
  RandomGrid g{GridLayer<std::uint8_t>({0, 0}, w, h, 1), GridLayer<float>({0, 0}, w, h, 0.f)};
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (auto& v : g.free.data()) v = u(rng) < obstacle_fraction ? 0 : 1;
  for (auto& v : g.penalty.data()) v = static_cast<float>(least_penalty + u(rng) * 0.3);
  return g;
}

double pathCost(const std::vector<CellIndex>& cells, const GridLayer<float>& penalty, double res) {
  double cost = 0.0;
  for (std::size_t i = 1; i < cells.size(); ++i) {
    const int dx = std::abs(cells[i].x - cells[i - 1].x);
    const int dy = std::abs(cells[i].y - cells[i - 1].y);
    EXPECT_LE(std::max(dx, dy), 1);
    EXPECT_GE(dx + dy, 1);
    cost += (dx + dy == 2 ? kSqrt2 : 1.0) * res + penalty[cells[i]];
  }
  return cost;
}

// Plans start -> goal on g's window and compares with the brute-force reference: the same
// status, the same cost, and a path that costs what it says. Returns whether a path existed.
bool expectBruteForceOptimum(const RandomGrid& g, CellIndex start, CellIndex goal, double res,
                             int trial) {
  const auto passable = [&](CellIndex c) { return g.free.valueOr(c, 0) != 0; };
  const auto penalty = [&](CellIndex c) { return static_cast<double>(g.penalty[c]); };
  const double expected = bruteForceCosts(g.free, g.penalty, start, res)[g.free.offset(goal)];
  const PlanResult r = planPath(start, goal, res, passable, penalty, windowOf(g.free));
  if (!std::isfinite(expected)) {
    EXPECT_EQ(r.status, PlanStatus::kNoPath) << "trial " << trial;
    return false;
  }
  EXPECT_EQ(r.status, PlanStatus::kOk) << "trial " << trial;
  if (r.status != PlanStatus::kOk) return false;
  EXPECT_NEAR(r.cost, expected, 1e-9) << "trial " << trial;
  EXPECT_NEAR(pathCost(r.cells, g.penalty, res), r.cost, 1e-9) << "trial " << trial;
  return true;
}

TEST(PlanPath, CostEqualsBruteForceDijkstraOnRandomSeededGrids) {
  std::mt19937 rng(42);
  int compared = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int w = 5 + static_cast<int>(rng() % 20), h = 5 + static_cast<int>(rng() % 20);
    const RandomGrid g = makeRandomGrid(rng, w, h, 0.3);
    const CellIndex start{static_cast<int>(rng() % w), static_cast<int>(rng() % h)};
    const CellIndex goal{static_cast<int>(rng() % w), static_cast<int>(rng() % h)};
    const auto passable = [&](CellIndex c) { return g.free.valueOr(c, 0) != 0; };
    const auto penalty = [&](CellIndex c) { return static_cast<double>(g.penalty[c]); };
    const PlanResult r = planPath(start, goal, 0.05, passable, penalty);
    if (!passable(start)) {
      EXPECT_EQ(r.status, PlanStatus::kStartBlocked);
      continue;
    }
    if (!passable(goal)) {
      EXPECT_EQ(r.status, PlanStatus::kGoalBlocked);
      continue;
    }
    const std::vector<double> ref = bruteForceCosts(g.free, g.penalty, start, 0.05);
    const double expected = ref[g.free.offset(goal)];
    if (!std::isfinite(expected)) {
      EXPECT_EQ(r.status, PlanStatus::kNoPath);
      continue;
    }
    ASSERT_EQ(r.status, PlanStatus::kOk) << "trial " << trial;
    EXPECT_NEAR(r.cost, expected, 1e-9) << "trial " << trial;
    ASSERT_FALSE(r.cells.empty());
    EXPECT_EQ(r.cells.front(), start);
    EXPECT_EQ(r.cells.back(), goal);
    EXPECT_NEAR(pathCost(r.cells, g.penalty, 0.05), r.cost, 1e-9);
    for (const CellIndex c : r.cells) EXPECT_TRUE(passable(c));
    ++compared;
  }
  EXPECT_GT(compared, 20);
}

// One dear cell (penalty 1e4, off every path) widens the queue's buckets to their cap, one
// straight step (1 m here), so keys up to a step apart share a bucket, which pops in push order,
// not key order: the goal is then often reached first along a dearer route, and the cost is
// exact only because cells that improve after their expansion are expanded again and the goal's
// bucket is emptied before the search stops.
TEST(PlanPath, StaysOptimalWhenCoarseBucketsPopOutOfKeyOrder) {
  std::mt19937 rng(11);
  int compared = 0;
  for (int trial = 0; trial < 80; ++trial) {
    const int w = 10 + static_cast<int>(rng() % 20), h = 10 + static_cast<int>(rng() % 20);
    RandomGrid g = makeRandomGrid(rng, w, h, 0.2);
    for (float& v : g.penalty.data()) v /= 6.f;  // [0, 0.05]: many keys within a step's width
    const CellIndex start{1, 1};
    const CellIndex goal{w - 1, h - 1};
    const CellIndex dear{0, h - 1};
    g.free[start] = 1;
    g.free[goal] = 1;
    g.free[dear] = 1;
    g.penalty[dear] = 1e4f;
    if (expectBruteForceOptimum(g, start, goal, 1.0, trial)) ++compared;
  }
  EXPECT_GT(compared, 25);
}

// The same on windows of more than 2^16 cells, where a bucket pops in push order (small windows
// pop last in, first out): coarse buckets (the dear cell again) pop out of key order, so a cell
// is often expanded from an older queue entry than its cost's, improved after its expansion,
// and expanded again. The reference is the one-to-many Dijkstra (dijkstra.hpp), whose buckets
// are no wider than the least edge: the brute force above is too slow at this size.
TEST(PlanPath, StaysOptimalOnLargeWindowsWhoseBucketsPopInPushOrder) {
  std::mt19937 rng(23);
  int compared = 0;
  for (int trial = 0; trial < 3; ++trial) {
    constexpr int kSide = 320;  // 102,400 cells
    RandomGrid g = makeRandomGrid(rng, kSide, kSide, 0.2);
    for (float& v : g.penalty.data()) v /= 6.f;  // [0, 0.05]
    const CellIndex start{static_cast<int>(rng() % kSide), static_cast<int>(rng() % kSide)};
    const CellIndex dear{0, kSide - 1};
    g.free[start] = 1;
    g.free[dear] = 1;
    g.penalty[dear] = 1e4f;
    const CostField reference = costToAllFrom(start, g.free, g.penalty, 1.0);
    const auto passable = [&](CellIndex c) { return g.free.valueOr(c, 0) != 0; };
    const auto penalty = [&](CellIndex c) { return static_cast<double>(g.penalty[c]); };
    GridAStar astar;
    for (int query = 0; query < 6; ++query) {
      const CellIndex goal{static_cast<int>(rng() % kSide), static_cast<int>(rng() % kSide)};
      if (!passable(goal) || !reference.reachable(goal)) continue;
      const PlanResult r = astar.plan(start, goal, 1.0, passable, penalty, windowOf(g.free));
      ASSERT_EQ(r.status, PlanStatus::kOk) << "trial " << trial << " query " << query;
      EXPECT_NEAR(r.cost, reference.costTo(goal), 1e-9) << "trial " << trial << " query " << query;
      EXPECT_NEAR(pathCost(r.cells, g.penalty, 1.0), r.cost, 1e-9);
      ++compared;
    }
  }
  EXPECT_GT(compared, 8);
}

// A third of the cells cost 50-100 to enter, far beyond the queue's window of buckets (capped
// at one straight step): those keys wait in the overflow heap and must still pop in order.
TEST(PlanPath, StaysOptimalWithPenaltiesFarBeyondTheQueueWindow) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int compared = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int w = 8 + static_cast<int>(rng() % 20), h = 8 + static_cast<int>(rng() % 20);
    RandomGrid g = makeRandomGrid(rng, w, h, 0.15);
    for (float& v : g.penalty.data()) {
      if (u(rng) < 0.3) v = static_cast<float>(50.0 + 50.0 * u(rng));
    }
    const CellIndex start{0, 0};
    const CellIndex goal{w - 1, h - 1};
    g.free[start] = 1;
    g.free[goal] = 1;
    if (expectBruteForceOptimum(g, start, goal, 0.05, trial)) ++compared;
  }
  EXPECT_GT(compared, 25);
}

// Every cell carries a penalty of at least 0.1, so the heuristic adds 0.1 per remaining step:
// paths must stay optimal (an over-estimate would show up as a cost above the reference).
TEST(PlanPath, StaysOptimalWhenEveryCellHasAPenalty) {
  std::mt19937 rng(7);
  int compared = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int w = 8 + static_cast<int>(rng() % 20), h = 8 + static_cast<int>(rng() % 20);
    RandomGrid g = makeRandomGrid(rng, w, h, 0.2, 0.1);
    const CellIndex start{0, 0};
    const CellIndex goal{w - 1, h - 1};
    g.free[start] = 1;
    g.free[goal] = 1;
    if (expectBruteForceOptimum(g, start, goal, 0.05, trial)) ++compared;
  }
  EXPECT_GT(compared, 25);
}

TEST(PlanPath, BoundedWindowMatchesBruteForceAndReusesTheWorkspace) {
  std::mt19937 rng(42);
  GridAStar astar;
  for (int trial = 0; trial < 30; ++trial) {
    const RandomGrid g = makeRandomGrid(rng, 18, 14, 0.25);
    const CellIndex start{static_cast<int>(rng() % 18), static_cast<int>(rng() % 14)};
    const CellIndex goal{static_cast<int>(rng() % 18), static_cast<int>(rng() % 14)};
    const auto passable = [&](CellIndex c) { return g.free.valueOr(c, 1) != 0; };  // open outside
    const auto penalty = [&](CellIndex c) { return static_cast<double>(g.penalty.valueOr(c, 0)); };
    const PlanResult r = astar.plan(start, goal, 0.1, passable, penalty, windowOf(g.free));
    if (!passable(start) || !passable(goal)) continue;
    const double expected = bruteForceCosts(g.free, g.penalty, start, 0.1)[g.free.offset(goal)];
    if (!std::isfinite(expected)) {
      EXPECT_EQ(r.status, PlanStatus::kNoPath);
    } else {
      ASSERT_EQ(r.status, PlanStatus::kOk);
      EXPECT_NEAR(r.cost, expected, 1e-9);
      for (const CellIndex c : r.cells) EXPECT_TRUE(g.free.contains(c));
    }
  }
}

TEST(PlanPath, NeverCutsCorners) {
  // . #      Start (0,0), goal (1,1): the diagonal is forbidden because (1,0) is blocked,
  // S .      so the path must go via (0,1): cost 2 cells.
  const auto passable = [](CellIndex c) {
    return c.x >= 0 && c.y >= 0 && c.x <= 1 && c.y <= 1 && !(c.x == 1 && c.y == 0);
  };
  const auto zero = [](CellIndex) { return 0.0; };
  const PlanResult r = planPath({0, 0}, {1, 1}, 1.0, passable, zero);
  ASSERT_EQ(r.status, PlanStatus::kOk);
  EXPECT_DOUBLE_EQ(r.cost, 2.0);
  ASSERT_EQ(r.cells.size(), 3u);
  EXPECT_EQ(r.cells[1], (CellIndex{0, 1}));

  // Both side cells blocked: no path at all (diagonal squeeze is not allowed).
  const auto squeeze = [](CellIndex c) { return (c.x == 0 && c.y == 0) || (c.x == 1 && c.y == 1); };
  EXPECT_EQ(planPath({0, 0}, {1, 1}, 1.0, squeeze, zero).status, PlanStatus::kNoPath);
}

TEST(PlanPath, NeverCutsCornersInAnyOfTheFourDiagonals) {
  // A 2 x 2 block, start and goal on opposite corners, one diagonal step each way. With both
  // side cells open the step costs sqrt(2); with either side cell blocked it is illegal and the
  // path goes round through the other one (cost 2), in each of the four diagonal directions.
  const auto zero = [](CellIndex) { return 0.0; };
  for (const CellIndex step :
       {CellIndex{1, 1}, CellIndex{-1, 1}, CellIndex{1, -1}, CellIndex{-1, -1}}) {
    const CellIndex start{0, 0};
    const CellIndex goal{step.x, step.y};
    const CellIndex side_x{step.x, 0};
    const CellIndex side_y{0, step.y};
    const auto inBlock = [&](CellIndex c) {
      return (c.x == 0 || c.x == step.x) && (c.y == 0 || c.y == step.y);
    };
    const PlanResult free_step = planPath(start, goal, 1.0, inBlock, zero);
    ASSERT_EQ(free_step.status, PlanStatus::kOk);
    EXPECT_DOUBLE_EQ(free_step.cost, std::sqrt(2.0)) << step.x << ", " << step.y;
    for (const CellIndex blocked : {side_x, side_y}) {
      const CellIndex other = blocked == side_x ? side_y : side_x;
      const auto passable = [&](CellIndex c) { return inBlock(c) && !(c == blocked); };
      const PlanResult r = planPath(start, goal, 1.0, passable, zero);
      ASSERT_EQ(r.status, PlanStatus::kOk);
      EXPECT_DOUBLE_EQ(r.cost, 2.0) << step.x << ", " << step.y;
      ASSERT_EQ(r.cells.size(), 3u);
      EXPECT_EQ(r.cells[1], other);
      // A side cell blocked by an infinite penalty instead of the passable functor.
      const auto infinite = [&](CellIndex c) {
        return c == blocked ? std::numeric_limits<double>::infinity() : 0.0;
      };
      const PlanResult by_penalty =
          planPath(start, goal, 1.0, inBlock, infinite, SearchWindow{{-1, -1}, 3, 3});
      ASSERT_EQ(by_penalty.status, PlanStatus::kOk);
      EXPECT_DOUBLE_EQ(by_penalty.cost, 2.0) << step.x << ", " << step.y;
    }
  }
}

TEST(PlanPath, FreeSpaceCostIsOctileDistanceAsEq20) {
  const auto open = [](CellIndex) { return true; };
  const auto zero = [](CellIndex) { return 0.0; };
  const PlanResult r = planPath({-3, 7}, {7, 2}, 0.05, open, zero);
  ASSERT_EQ(r.status, PlanStatus::kOk);
  EXPECT_NEAR(r.cost, 0.05 * (5.0 + 5.0 * kSqrt2), 1e-12);
  EXPECT_EQ(r.cells.size(), 11u);
}

TEST(PlanPath, PenaltyIsPaidOnEnteringEachCell) {
  const auto open = [](CellIndex c) { return c.y == 0 && c.x >= 0 && c.x <= 3; };
  const auto penalty = [](CellIndex c) { return 0.5 * c.x; };
  const PlanResult r = planPath({0, 0}, {3, 0}, 1.0, open, penalty);
  ASSERT_EQ(r.status, PlanStatus::kOk);
  EXPECT_DOUBLE_EQ(r.cost, 3.0 + 0.5 + 1.0 + 1.5);
}

TEST(PlanPath, BlockedEndpointsAreReported) {
  const auto open = [](CellIndex c) { return !(c.x == 5 && c.y == 5); };
  const auto zero = [](CellIndex) { return 0.0; };
  EXPECT_EQ(planPath({5, 5}, {0, 0}, 1.0, open, zero).status, PlanStatus::kStartBlocked);
  EXPECT_EQ(planPath({0, 0}, {5, 5}, 1.0, open, zero).status, PlanStatus::kGoalBlocked);
  const PlanResult same = planPath({1, 1}, {1, 1}, 1.0, open, zero);
  EXPECT_EQ(same.status, PlanStatus::kOk);
  EXPECT_EQ(same.cells.size(), 1u);
  EXPECT_EQ(same.cost, 0.0);
}

TEST(PlanPath, EndpointsOutsideTheWindowAreBlocked) {
  const auto open = [](CellIndex) { return true; };
  const auto zero = [](CellIndex) { return 0.0; };
  const SearchWindow window{{0, 0}, 10, 10};
  EXPECT_EQ(planPath({-1, 0}, {3, 3}, 1.0, open, zero, window).status, PlanStatus::kStartBlocked);
  EXPECT_EQ(planPath({3, 3}, {10, 3}, 1.0, open, zero, window).status, PlanStatus::kGoalBlocked);
}

TEST(PlanPath, EnclosedGoalOnUnboundedGridEndsWithNoPath) {
  // Goal walled in by a ring; the start side is unbounded and open: must terminate.
  const auto passable = [](CellIndex c) {
    const int r = std::max(std::abs(c.x - 100), std::abs(c.y));
    return r != 3;
  };
  const auto zero = [](CellIndex) { return 0.0; };
  AStarLimits limits;
  limits.max_window_cells = 512 * 512;
  GridAStar astar;
  const PlanResult r = astar.plan({0, 0}, {100, 0}, 0.05, passable, zero, limits);
  EXPECT_EQ(r.status, PlanStatus::kNoPath);
}

TEST(PlanPath, DetourOutsideTheFirstWindowIsStillOptimal) {
  // A wall x == 5 for |y| < 200 forces a detour far outside the initial window.
  const auto passable = [](CellIndex c) { return !(c.x == 5 && std::abs(c.y) < 200); };
  const auto zero = [](CellIndex) { return 0.0; };
  const PlanResult r = planPath({0, 0}, {10, 0}, 1.0, passable, zero);
  ASSERT_EQ(r.status, PlanStatus::kOk);
  // The optimum rounds the wall's end through (4,200) -> (5,200) -> (6,200): the diagonal steps
  // (4,199) -> (5,200) and (5,200) -> (6,199) would cut the corner of (5,199).
  // octile((0,0),(4,200)) = 196 + 4 sqrt2 on each side, plus the two straight steps.
  EXPECT_NEAR(r.cost, 2.0 * (196.0 + 4.0 * kSqrt2) + 2.0, 1e-9);
}

// The functors are asked lazily, a tile of cells at a time: a short query on a large window asks
// about the cells near its path, not about the whole window, and so does a second query on the
// same workspace (the generation stamps, not a clearing pass, forget the first one).
TEST(PlanPath, AShortQueryOnALargeWindowAsksOnlyAboutCellsNearIt) {
  long calls = 0;
  const auto open = [&](CellIndex) {
    ++calls;
    return true;
  };
  const auto zero = [](CellIndex) { return 0.0; };
  const SearchWindow window{{0, 0}, 2000, 2000};
  GridAStar astar;
  for (const CellIndex start : {CellIndex{1000, 1000}, CellIndex{10, 1990}}) {
    calls = 0;
    const CellIndex goal{start.x + 6, start.y - 3};
    const PlanResult r = astar.plan(start, goal, 1.0, open, zero, window);
    ASSERT_EQ(r.status, PlanStatus::kOk);
    EXPECT_NEAR(r.cost, 3.0 + 3.0 * kSqrt2, 1e-12);
    EXPECT_LT(calls, 2000) << "of " << window.cellCount() << " cells in the window";
  }
}

// The unbounded overload grows its window around a wall; each window is searched lazily, so the
// cells asked about stay near the cells the searches reach, far below the windows' area.
TEST(PlanPath, WindowGrowthAsksOnlyAboutCellsTheSearchesReach) {
  long calls = 0;
  const auto passable = [&](CellIndex c) {
    ++calls;
    return !(c.x == 5 && std::abs(c.y) < 200) && std::abs(c.y) <= 210 && std::abs(c.x) <= 20;
  };
  const auto zero = [](CellIndex) { return 0.0; };
  const PlanResult r = planPath({0, 0}, {10, 0}, 1.0, passable, zero);
  ASSERT_EQ(r.status, PlanStatus::kOk);
  EXPECT_NEAR(r.cost, 2.0 * (196.0 + 4.0 * kSqrt2) + 2.0, 1e-9);
  // The corridor holds 41 x 421 cells; the last window is about 490 x 490.
  EXPECT_LT(calls, 4 * 41 * 421);
}

TEST(PlanPath, InfinitePenaltyActsAsBlockedAndNegativePenaltyThrows) {
  const auto corridor = [](CellIndex c) { return c.y >= 0 && c.y <= 1 && c.x >= 0 && c.x <= 4; };
  const auto wall = [](CellIndex c) {
    return c.x == 2 && c.y == 0 ? std::numeric_limits<double>::infinity() : 0.0;
  };
  const PlanResult r = planPath({0, 0}, {4, 0}, 1.0, corridor, wall);
  ASSERT_EQ(r.status, PlanStatus::kOk);
  for (const CellIndex c : r.cells) EXPECT_FALSE(c.x == 2 && c.y == 0);
  const auto negative = [](CellIndex) { return -1.0; };
  EXPECT_THROW(planPath({0, 0}, {4, 0}, 1.0, corridor, negative), std::invalid_argument);
  const auto nan = [](CellIndex) { return std::nan(""); };
  EXPECT_THROW(planPath({0, 0}, {4, 0}, 1.0, corridor, nan), std::invalid_argument);
  const auto zero = [](CellIndex) { return 0.0; };
  EXPECT_THROW(planPath({0, 0}, {4, 0}, 0.0, corridor, zero), std::invalid_argument);
  EXPECT_THROW(planPath({0, 0}, {4, 0}, std::nan(""), corridor, zero), std::invalid_argument);
}

// The robot may stand on a cell it would not enter (penalty +inf, e.g. an apparent obstacle it
// pushed into): the search still leaves it, and the path still starts there.
TEST(PlanPath, AStartWithAnInfinitePenaltyCanBeLeft) {
  const auto room = [](CellIndex c) { return c.x >= 0 && c.x <= 4 && c.y >= 0 && c.y <= 4; };
  const auto start_inf = [](CellIndex c) {
    return c.x == 0 && c.y == 0 ? std::numeric_limits<double>::infinity() : 0.5;
  };
  const PlanResult r = planPath({0, 0}, {3, 3}, 1.0, room, start_inf);
  ASSERT_EQ(r.status, PlanStatus::kOk);
  EXPECT_NEAR(r.cost, 3.0 * (kSqrt2 + 0.5), 1e-12);
  ASSERT_EQ(r.cells.size(), 4u);
  EXPECT_EQ(r.cells.front(), (CellIndex{0, 0}));
  EXPECT_EQ(r.cells.back(), (CellIndex{3, 3}));
}

// Costs so large that adding a step no longer changes them in double (1e16 + 1 == 1e16): the
// path is still the corridor, start to goal (a walk back by costs alone would go in circles).
TEST(PlanPath, CostsBeyondDoublePrecisionOfAStepStillGiveThePath) {
  for (const double dear : {1e15, 1e16, 1e20}) {
    const PlanResult r = planPath(
        {0, 0}, {4, 0}, 1.0, [](CellIndex) { return true; },
        [&](CellIndex c) { return c.x == 1 ? dear : 0.0; }, SearchWindow{{0, 0}, 5, 1});
    ASSERT_EQ(r.status, PlanStatus::kOk) << dear;
    EXPECT_NEAR(r.cost, dear + 4.0, 1e-15 * dear) << dear;
    ASSERT_EQ(r.cells.size(), 5u) << dear;
    for (int i = 0; i < 5; ++i) EXPECT_EQ(r.cells[static_cast<std::size_t>(i)], (CellIndex{i, 0}));
  }
}

TEST(PlanPath, WorksAtArbitraryCellCoordinates) {
  const auto open = [](CellIndex) { return true; };
  const auto zero = [](CellIndex) { return 0.0; };
  const PlanResult r =
      planPath({1000000000, -1000000000}, {1000000010, -999999990}, 0.05, open, zero);
  ASSERT_EQ(r.status, PlanStatus::kOk);
  EXPECT_NEAR(r.cost, 10 * kSqrt2 * 0.05, 1e-12);
  // Too far apart for the growth cap: a defined kNoPath, not a hang or a huge allocation.
  EXPECT_EQ(planPath({0, 0}, {100000, 0}, 0.05, open, zero).status, PlanStatus::kNoPath);
}

TEST(PlanPath, WorksNearTheEndsOfTheIntRange) {
  const auto open = [](CellIndex) { return true; };
  const auto zero = [](CellIndex) { return 0.0; };
  constexpr int kMin = std::numeric_limits<int>::min();
  constexpr int kMax = std::numeric_limits<int>::max();
  for (const int x : {1100000000, -1100000000, 2000000000, kMin + 100, kMax - 4}) {
    const PlanResult r = planPath({x, 0}, {x + 3, 0}, 1.0, open, zero);
    ASSERT_EQ(r.status, PlanStatus::kOk) << x;
    EXPECT_DOUBLE_EQ(r.cost, 3.0) << x;
  }
  EXPECT_THROW(planPath({kMin, 0}, {kMin + 3, 0}, 1.0, open, zero), std::invalid_argument);
  EXPECT_THROW(planPath({0, kMax}, {0, kMax - 1}, 1.0, open, zero), std::invalid_argument);
  // A window whose padding ring would leave the int range is refused, naming why.
  GridAStar astar;
  EXPECT_THROW(
      astar.plan({kMax - 2, 0}, {kMax - 1, 0}, 1.0, open, zero, SearchWindow{{kMax - 2, 0}, 3, 1}),
      std::invalid_argument);
  const PlanResult inside =
      astar.plan({kMax - 3, 0}, {kMax - 1, 0}, 1.0, open, zero, SearchWindow{{kMax - 3, 0}, 3, 1});
  EXPECT_EQ(inside.status, PlanStatus::kOk);
}

TEST(PlanPath, PenaltiesNearTheLargestDoubleStillPlan) {
  const auto open = [](CellIndex c) { return c.y == 0 && c.x >= 0 && c.x <= 2; };
  for (const double dear : {1e307, 1e308, std::numeric_limits<double>::max()}) {
    const PlanResult r = planPath(
        {0, 0}, {1, 0}, 1.0, open, [&](CellIndex) { return dear; }, SearchWindow{{0, 0}, 3, 1});
    ASSERT_EQ(r.status, PlanStatus::kOk) << dear;
    EXPECT_DOUBLE_EQ(r.cost, 1.0 + dear) << dear;
  }
}

TEST(PlanPath, StatusNamesAreStable) {
  EXPECT_STREQ(toString(PlanStatus::kOk), "ok");
  EXPECT_STREQ(toString(PlanStatus::kNoPath), "no_path");
}

}  // namespace
}  // namespace haptic_exploration
