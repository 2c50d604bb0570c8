// The layers as the Explorer hands them to the goal strategy: robot clearance with an escape
// radius, goals only on informative free ground near the start, and no probing (unprobed
// obstacles untraversable) without a bumper or in the baseline.
#include "haptic_exploration/exploration/detail/strategy_view.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_support/floor_and_wall_scene.hpp"

namespace haptic_exploration::detail {
namespace {

using test_scene::bumperAt;
using test_scene::floorAndWall;
using test_scene::kPurple;
using test_scene::kWood;

TerrainModelParams quietTerrain() {
  TerrainModelParams p;
  p.map.carving_enabled = false;
  p.map.min_range_m = 0.0;
  return p;
}

/// The floor with a wall at x = 1.5 m; `push_N` > 0: pushed with that force at (1.52, 0).
TerrainModel scene(Rgb8 wall, double push_N, TerrainModelParams p = quietTerrain()) {
  TerrainModel model(p);
  model.addCloud(Eigen::Isometry3d::Identity(), floorAndWall(wall), 0.0);
  model.refresh();
  for (int i = 0; push_N > 0.0 && i < 10; ++i) {
    model.addBumperForce(bumperAt(1.52, 0.0), push_N, 0.01 * i);
  }
  model.refresh();
  return model;
}

// A 0.5 m block, 0.4 m square, on the floor: the 6 x 6 cells inside its rim are free by eq. (5)
// and informative (the camera would see far from up there), but they are no ground, so no goal.
TEST(StrategyView, NoGoalOnTheFlatTopOfAnObstacle) {
  ColoredPointCloud cloud = floorAndWall(kWood);
  for (Eigen::Index i = 0; i < cloud.points.cols(); ++i) {
    const float x = cloud.points(0, i), y = cloud.points(1, i);
    if (x > 0.8f && x < 1.2f && y > -0.2f && y < 0.2f) cloud.points(2, i) = 0.5f;
  }
  TerrainModel model(quietTerrain());
  model.addCloud(Eigen::Isometry3d::Identity(), cloud, 0.0);
  model.refresh();
  const TerrainLayers& l = model.layers();
  const CellIndex top = model.map().toIndex({1.025, 0.025});
  const CellIndex floor = model.map().toIndex({0.325, 0.025});
  ASSERT_EQ(l.geometric[top], kGeomTraversable);
  ASSERT_EQ(l.ground[top], 0);
  ASSERT_EQ(l.ground[floor], 1);
  ASSERT_GT(l.information_gain[top], 0.f);
  ASSERT_GT(l.information_gain[floor], 0.f);
  const StrategyInputs in = strategyInputsFor(model, {0.3, 0.0}, 0.0, StrategyViewOptions{});
  for (double x = 0.875; x < 1.15; x += 0.05) {
    for (double y = -0.125; y < 0.15; y += 0.05) {
      EXPECT_EQ(in.information_gain[model.map().toIndex({x, y})], 0.f) << x << ", " << y;
    }
  }
  EXPECT_EQ(in.information_gain[floor], l.information_gain[floor]);
}

TEST(StrategyView, CellsTooCloseToAnObstacleArePlannableOnlyNearTheRobot) {
  const TerrainModel model = scene(kWood, 0.0);
  const TerrainLayers& l = model.layers();
  const CellIndex near_wall = model.map().toIndex({1.325, 0.025});
  ASSERT_EQ(l.too_close[near_wall], 1);
  ASSERT_EQ(l.traversable[near_wall], 1);
  StrategyViewOptions o;
  o.escape_radius_m = 0.3;
  // Robot 0.4 m away: the cell keeps it clear of the wall.
  const StrategyInputs far = strategyInputsFor(model, {0.925, 0.025}, 5.0, o);
  EXPECT_EQ(far.traversable[near_wall], 0);
  EXPECT_EQ(far.robot, model.map().toIndex({0.925, 0.025}));
  EXPECT_EQ(far.now_s, 5.0);
  EXPECT_EQ(far.resolution_m, 0.05);
  // Robot 0.2 m away (within the escape radius): it may walk there to leave.
  const StrategyInputs close = strategyInputsFor(model, {1.125, 0.025}, 5.0, o);
  EXPECT_EQ(close.traversable[near_wall], 1);
}

TEST(StrategyView, GoalsNeedTheMinimumGainFreeGroundAndTheExploreRadius) {
  const TerrainModel model = scene(kWood, 0.0);
  const TerrainLayers& l = model.layers();
  float max_gain = 0.f;
  for (float g : l.information_gain.data()) max_gain = std::max(max_gain, g);
  ASSERT_GT(max_gain, 2.f);
  StrategyViewOptions o;
  o.min_information_gain = 0.5 * max_gain;
  const StrategyInputs in = strategyInputsFor(model, {0.5, 0.0}, 0.0, o);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < in.information_gain.size(); ++i) {
    const float g = in.information_gain.data()[i];
    if (l.geometric.data()[i] == kGeomObstacle) {
      EXPECT_EQ(g, 0.f) << "a goal inside an apparent obstacle";
    } else if (l.information_gain.data()[i] < o.min_information_gain) {
      EXPECT_EQ(g, 0.f);
    } else {
      EXPECT_EQ(g, l.information_gain.data()[i]);
      ++kept;
    }
  }
  EXPECT_GT(kept, 0u);
  // Only within 0.4 m of the start, once the mission has a start.
  o.min_information_gain = 0.0;
  o.max_explore_distance_m = 0.4;
  const StrategyInputs anywhere = strategyInputsFor(model, {0.5, 0.0}, 0.0, o);
  o.explore_center = Eigen::Vector2d(0.5, 0.0);
  const StrategyInputs near_start = strategyInputsFor(model, {0.5, 0.0}, 0.0, o);
  std::size_t beyond = 0;
  for (std::size_t i = 0; i < near_start.information_gain.size(); ++i) {
    const CellIndex c = near_start.information_gain.cellAt(i);
    if ((model.map().cellCenter(c) - Eigen::Vector2d(0.5, 0.0)).norm() <= 0.4) continue;
    EXPECT_EQ(near_start.information_gain.data()[i], 0.f);
    beyond += anywhere.information_gain.data()[i] > 0.f;
  }
  EXPECT_GT(beyond, 0u);  // without a start those cells were goals
}

TEST(StrategyView, ALiveBumperProbesADeadOneMasksUnprobedObstacles) {
  // Purple pushed with 1 N: the whole purple wall is predicted traversable (eq. 4).
  const TerrainModel model = scene(kPurple, 1.0);
  const TerrainLayers& l = model.layers();
  const CellIndex unprobed = model.map().toIndex({1.525, -0.6});
  const CellIndex touched = model.map().toIndex({1.525, 0.025});
  ASSERT_EQ(l.traversable[unprobed], 1);
  ASSERT_EQ(l.traversable[touched], 1);
  ASSERT_TRUE(std::isnan(l.haptic_force[unprobed]));
  ASSERT_TRUE(std::isfinite(l.haptic_force[touched]));
  StrategyViewOptions o;
  const StrategyInputs alive = strategyInputsFor(model, {0.5, 0.0}, 0.0, o);
  EXPECT_EQ(alive.traversable[unprobed], 1);
  EXPECT_EQ(alive.predictor_learned, model.predictor().learned());
  EXPECT_EQ(alive.predicted_entropy.data().size(), l.predicted_entropy.data().size());

  o.bumper_alive = false;
  const StrategyInputs dead = strategyInputsFor(model, {0.5, 0.0}, 0.0, o);
  EXPECT_EQ(dead.traversable[unprobed], 0);
  // Kept at the robot radius (0.2 m) like any obstacle: 0.15 m in front of it is blocked too.
  EXPECT_EQ(dead.traversable[model.map().toIndex({1.375, -0.6})], 0);
  EXPECT_TRUE(dead.predictor_learned);  // with an all-NaN entropy: no probe goal
  for (float e : dead.predicted_entropy.data()) EXPECT_TRUE(std::isnan(e));
  // Except around the robot, which can always leave where it stands.
  const StrategyInputs inside = strategyInputsFor(model, {1.525, -0.6}, 0.0, o);
  EXPECT_EQ(inside.traversable[unprobed], 1);
}

TEST(StrategyView, TheBaselineNeverProbes) {
  TerrainModelParams p = quietTerrain();
  p.learning_enabled = false;
  const TerrainModel model = scene(kWood, 0.0, p);
  const StrategyInputs in = strategyInputsFor(model, {0.5, 0.0}, 0.0, StrategyViewOptions{});
  EXPECT_TRUE(in.predictor_learned);
  ASSERT_EQ(in.predicted_entropy.size(), in.traversable.size());
  for (float e : in.predicted_entropy.data()) EXPECT_TRUE(std::isnan(e));
}

}  // namespace
}  // namespace haptic_exploration::detail

namespace haptic_exploration::detail {
namespace {

// A robot that reaches the floor around it is not boxed in; one in a pocket of 3 x 3 cells is.
TEST(StrategyView, BoxedInCountsTheFloorTheRobotReaches) {
  StrategyInputs in;
  in.resolution_m = 0.05;
  in.traversable = GridLayer<std::uint8_t>({0, 0}, 40, 40, 1);
  in.robot = {20, 20};
  EXPECT_FALSE(boxedIn(in, 1600));  // 1600 cells reachable: the limit is reached
  EXPECT_TRUE(boxedIn(in, 1601));
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 40; ++x) {
      if (std::abs(x - 20) == 2 || std::abs(y - 20) == 2) in.traversable[CellIndex{x, y}] = 0;
    }
  }
  EXPECT_TRUE(boxedIn(in, 10));  // 9 cells inside the ring
  EXPECT_FALSE(boxedIn(in, 9));
  in.traversable[CellIndex{20, 20}] = 0;  // standing on an untraversable cell
  EXPECT_TRUE(boxedIn(in, 1));
}

}  // namespace
}  // namespace haptic_exploration::detail
