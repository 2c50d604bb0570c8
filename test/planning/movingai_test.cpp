// planPath against the optimal lengths of MovingAI grid benchmark scenarios
// (test/data/movingai/, see its README): game (dao arena, arena2), city (Berlin_1_256,
// Berlin_0_512), maze (corridors 32 and 1 cell wide), room and random maps,
// 1 m cells, zero penalty, both overloads. A subset of each file (every k-th scenario, at most 20
// a map) keeps the test short; bench/movingai_bench runs them all.

#include "test_support/movingai.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "haptic_exploration/planning/astar.hpp"

namespace haptic_exploration {
namespace {

class MovingAiScenarios : public ::testing::TestWithParam<const char*> {};

TEST_P(MovingAiScenarios, BothOverloadsFindTheOptimalOctileLength) {
  const std::string dir = std::string(HAPTIC_EXPLORATION_SOURCE_DIR) + "/test/data/movingai/";
  const movingai::Map map = movingai::loadMap(dir + GetParam());
  const std::vector<movingai::Scenario> all =
      movingai::loadScenarios(dir + GetParam() + std::string(".scen"));
  ASSERT_FALSE(all.empty());
  const auto passable = [&](CellIndex c) { return map.passable(c); };
  const auto zero = [](CellIndex) { return 0.0; };
  const SearchWindow window{{0, 0}, map.width, map.height};
  const std::size_t stride = std::max<std::size_t>(1, all.size() / 20);
  int checked = 0;
  for (std::size_t i = 0; i < all.size(); i += stride) {
    const movingai::Scenario& s = all[i];
    const PlanResult windowed = planPath(s.start, s.goal, 1.0, passable, zero, window);
    const PlanResult unbounded = planPath(s.start, s.goal, 1.0, passable, zero);
    ASSERT_EQ(windowed.status, PlanStatus::kOk) << GetParam() << " scenario " << i;
    ASSERT_EQ(unbounded.status, PlanStatus::kOk) << GetParam() << " scenario " << i;
    EXPECT_NEAR(windowed.cost, s.optimal_length, s.tolerance) << GetParam() << " scenario " << i;
    EXPECT_NEAR(unbounded.cost, s.optimal_length, s.tolerance) << GetParam() << " scenario " << i;
    EXPECT_EQ(windowed.cells.front(), s.start);
    EXPECT_EQ(windowed.cells.back(), s.goal);
    ++checked;
  }
  EXPECT_GE(checked, std::min<int>(4, static_cast<int>(all.size())));
}

INSTANTIATE_TEST_SUITE_P(GameCityMazeRoomRandom, MovingAiScenarios,
                         ::testing::Values("arena.map", "arena2.map", "Berlin_1_256.map",
                                           "Berlin_0_512.map", "maze512-32-9.map",
                                           "maze512-1-0.map", "8room_000.map",
                                           "random512-10-0.map"));

}  // namespace
}  // namespace haptic_exploration
