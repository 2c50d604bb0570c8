#include "haptic_exploration/exploration/terrain_model.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include "haptic_exploration/exploration/explorer.hpp"
#include "test_support/floor_and_wall_scene.hpp"

namespace haptic_exploration {
namespace {

using test_scene::bumperAt;
using test_scene::floorAndWall;
using test_scene::kFloor;
using test_scene::kPurple;
using test_scene::kWood;

TerrainModelParams noCarving() {
  TerrainModelParams p;
  p.map.carving_enabled = false;
  p.map.min_range_m = 0.0;
  return p;
}

Eigen::Isometry3d sensorAbove() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  return T;  // points are already in the map frame
}

TEST(TerrainModel, WallCellsAreApparentObstaclesAndUntraversableBeforeLearning) {
  TerrainModel model(noCarving());
  model.addCloud(sensorAbove(), floorAndWall(kWood), 0.0);
  model.refresh();
  const TerrainLayers& l = model.layers();
  const CellIndex wall = model.map().toIndex({1.55, 0.0});
  const CellIndex floor = model.map().toIndex({0.5, 0.0});
  EXPECT_EQ(l.geometric[wall], kGeomObstacle);
  EXPECT_EQ(l.geometric[floor], kGeomTraversable);
  EXPECT_EQ(l.traversable[wall], 0);  // eq. (4): predictor not learned -> untraversable
  EXPECT_EQ(l.traversable[floor], 1);
  // Unobserved cells of the window margin are traversable (p_unobserved = 1).
  EXPECT_EQ(l.traversable[(CellIndex{wall.x + 20, wall.y})], 1);
  EXPECT_GT(l.penalty[model.map().toIndex({1.45, 0.0})], 0.f);
  EXPECT_FALSE(model.predictor().learned());
}

// A 0.15 m hole in the floor (deeper than t_trav) next to the 0.5 m wall: the hole and its rim
// are p_geom = 0 but no obstacle body rises above the floor there, so they are depressions:
// untraversable, never predicted; the wall and its foot stay apparent obstacles.
TEST(TerrainModel, AHoleIsADepressionNotAnApparentObstacle) {
  ColoredPointCloud cloud = floorAndWall(kWood);
  for (Eigen::Index i = 0; i < cloud.points.cols(); ++i) {
    const float x = cloud.points(0, i), y = cloud.points(1, i);
    if (x >= 0.8f && x < 0.9f && y >= 0.0f && y < 0.1f) cloud.points(2, i) = -0.15f;
  }
  TerrainModel model(noCarving());
  model.addCloud(sensorAbove(), cloud, 0.0);
  model.refresh();
  const TerrainLayers& l = model.layers();
  const CellIndex hole = model.map().toIndex({0.85, 0.05});
  const CellIndex rim = model.map().toIndex({0.77, 0.05});
  const CellIndex wall = model.map().toIndex({1.55, 0.0});
  const CellIndex wall_foot = model.map().toIndex({1.47, 0.0});
  ASSERT_EQ(l.geometric[hole], kGeomObstacle);
  ASSERT_EQ(l.geometric[rim], kGeomObstacle);
  ASSERT_EQ(l.geometric[wall_foot], kGeomObstacle);
  EXPECT_EQ(l.depression[hole], 1);
  EXPECT_EQ(l.depression[rim], 1);
  EXPECT_EQ(l.depression[wall], 0);
  EXPECT_EQ(l.depression[wall_foot], 0);
  EXPECT_EQ(l.traversable[hole], 0);
  EXPECT_EQ(l.traversable[rim], 0);
  // Teach the predictor (a wood sample at the wall) so that every apparent obstacle gets a
  // prediction: the depressions get none and are not counted as apparent obstacles.
  for (int i = 0; i < 30; ++i) model.addBumperForce(bumperAt(1.52, 0.5), 6.0, 0.01 * i);
  model.refresh();
  ASSERT_TRUE(model.predictor().learned());
  EXPECT_FALSE(model.predictor().prediction(hole).has_value());
  EXPECT_TRUE(std::isnan(l.predicted_entropy[hole]));
  EXPECT_TRUE(std::isfinite(l.predicted_entropy[wall]));
  std::size_t obstacles = 0, depressions = 0;
  for (std::size_t i = 0; i < l.geometric.size(); ++i) {
    if (l.geometric.data()[i] != kGeomObstacle) continue;
    if (l.depression.data()[i] != 0) {
      ++depressions;
    } else if (!std::isfinite(l.haptic_force.data()[i])) {
      ++obstacles;
    }
  }
  EXPECT_GE(depressions, 4u);
  EXPECT_EQ(model.predictionSummary().obstacle_cells, obstacles);
}

TEST(TerrainModel, AFabricSampleBelowFtravMakesSameColouredObstaclesTraversable) {
  TerrainModel model(noCarving());
  model.addCloud(sensorAbove(), floorAndWall(kPurple), 0.0);
  model.refresh();
  // Push into the wall at y = 0.5 with 1 N (below F_trav = 2 N): haptic truth, and a training
  // sample for the apparent obstacle's colour.
  for (int i = 0; i < 30; ++i) model.addBumperForce(bumperAt(1.52, 0.5), 1.0, 0.01 * i);
  model.refresh();
  ASSERT_TRUE(model.predictor().learned());
  const CellIndex touched = model.map().toIndex({1.52, 0.5});
  const CellIndex far = model.map().toIndex({1.55, -0.6});
  EXPECT_NEAR(model.layers().haptic_force[touched], 1.0, 1e-6);
  EXPECT_EQ(model.layers().traversable[touched], 1);
  // An untouched cell of the same wall shares the descriptor: predicted ~1 N, traversable, sure.
  EXPECT_EQ(model.layers().traversable[far], 1);
  EXPECT_NEAR(model.layers().predicted_force[far], 1.0, 0.2);
  EXPECT_LT(model.layers().predicted_entropy[far], 0.26f);
  const PredictionSummary s = model.predictionSummary();
  EXPECT_GT(s.traversable, 0u);
  EXPECT_GT(s.haptic_cells, 0u);
}

TEST(TerrainModel, RigidForcesAreLearnedAtTheLastMeasuredCalibrationForce) {
  TerrainModel model(noCarving());
  model.addCloud(sensorAbove(), floorAndWall(kWood), 0.0);
  model.refresh();
  model.addBumperForce(bumperAt(1.52, 0.0), 5000.0, 0.0);  // deep in Table 4's extrapolated row
  model.refresh();
  const CellIndex far = model.map().toIndex({1.55, -0.6});
  EXPECT_EQ(model.layers().traversable[far], 0);
  // The GP's target was clamped to 6.34 N, so the prediction stays on the scale of Table 5.
  EXPECT_LT(model.layers().predicted_force[far], 6.34f + 1e-3f);
  EXPECT_GT(model.layers().predicted_force[far], 2.0f);
  // The haptic map keeps the real fused force.
  EXPECT_NEAR(model.layers().haptic_force[model.map().toIndex({1.52, 0.0})], 5000.0, 1e-3);
}

// A wood wall (y < 0.3) beside a purple one the robot has learned to be passable (1 N pushes at
// y = 0.61). A plate pressed across both stalls on the wood: the purple cells, surely passable
// by their appearance, are spared the stall. This is the door post beside a curtain.
TEST(TerrainModel, AStallIsNotFusedIntoCellsWhoseAppearanceIsSurelyPassable) {
  ColoredPointCloud cloud = floorAndWall(kWood);
  for (Eigen::Index i = 0; i < cloud.points.cols(); ++i) {
    if (cloud.points(2, i) > 0.25f && cloud.points(1, i) > 0.3f) cloud.colors[i] = kPurple;
  }
  TerrainModel model(noCarving());
  model.addCloud(sensorAbove(), cloud, 0.0);
  model.refresh();
  // Before anything is learned a stall goes to the whole edge (the first touch of a material).
  EXPECT_EQ(model.addBumperForce(bumperAt(1.52, -0.59), 8.0, 0.0), 7u);
  for (int i = 0; i < 30; ++i) model.addBumperForce(bumperAt(1.52, 0.61), 1.0, 0.1 + 0.01 * i);
  model.refresh();
  // A^AB is the colour of the tallest cell of the 3 x 3 neighbourhood, the first in row order on
  // this flat top: the first purple row, y in [0.30, 0.35), looks like the wood below it.
  const CellIndex wood = model.map().toIndex({1.52, 0.325});
  const CellIndex purple = model.map().toIndex({1.52, 0.375});
  const std::optional<ForcePrediction> wood_p = model.predictor().appearancePrediction(wood);
  const std::optional<ForcePrediction> purple_p = model.predictor().appearancePrediction(purple);
  ASSERT_TRUE(wood_p && purple_p);
  ASSERT_TRUE(purple_p->traversable);
  ASSERT_LT(purple_p->entropy_nat, 0.26);  // surely passable
  ASSERT_FALSE(wood_p->traversable && wood_p->entropy_nat < 0.26);
  const HapticMap& haptics = model.haptics();
  ASSERT_EQ(haptics.find(wood), nullptr);
  ASSERT_EQ(haptics.find(purple), nullptr);

  // The edge y in [0.21, 0.51]: three cells that look like wood take the stall, the four purple
  // ones (surely passable) do not.
  EXPECT_EQ(model.addBumperForce(bumperAt(1.52, 0.36), 8.0, 1.0), 3u);
  ASSERT_NE(haptics.find(wood), nullptr);
  EXPECT_EQ(haptics.find(wood)->measurements, 1u);
  EXPECT_EQ(haptics.find(purple), nullptr);
  EXPECT_EQ(haptics.find(model.map().toIndex({1.52, 0.425})), nullptr);
  const CellIndex pushed = model.map().toIndex({1.52, 0.475});  // under the 1 N pushes too
  ASSERT_NE(haptics.find(pushed), nullptr);
  EXPECT_EQ(haptics.find(pushed)->measurements, 30u);
  // A reading at or below F_trav says the whole edge can be passed with it: all seven cells.
  EXPECT_EQ(model.addBumperForce(bumperAt(1.52, 0.36), 1.5, 1.1), 7u);
  EXPECT_EQ(haptics.find(pushed)->measurements, 31u);
  // An edge that looks passable all along yet stalls: every cell learns it.
  EXPECT_EQ(model.addBumperForce(bumperAt(1.52, 0.71), 8.0, 1.2), 7u);
  // Bad readings still throw before anything is fused.
  const std::size_t cells = haptics.size();
  EXPECT_THROW(model.addBumperForce(bumperAt(1.52, 0.36), 8.0, std::nan("")),
               std::invalid_argument);
  EXPECT_THROW(model.addBumperForce(bumperAt(1.52, 0.36), 2e4, 1.3), std::invalid_argument);
  EXPECT_EQ(haptics.size(), cells);
  EXPECT_EQ(haptics.find(wood)->measurements, 2u);

  // spare_known_passable_from_stalls = false: eq. (9) over the whole edge, as the haptic module.
  TerrainModelParams p = noCarving();
  p.spare_known_passable_from_stalls = false;
  TerrainModel plain(p);
  plain.addCloud(sensorAbove(), cloud, 0.0);
  plain.refresh();
  for (int i = 0; i < 30; ++i) plain.addBumperForce(bumperAt(1.52, 0.61), 1.0, 0.01 * i);
  plain.refresh();
  EXPECT_EQ(plain.addBumperForce(bumperAt(1.52, 0.36), 8.0, 1.0), 7u);
  EXPECT_NE(plain.haptics().find(purple), nullptr);
}

TEST(TerrainModel, BaselineNeverLearnsAndKeepsObstaclesUntraversable) {
  TerrainModelParams p = noCarving();
  p.learning_enabled = false;
  TerrainModel model(p);
  model.addCloud(sensorAbove(), floorAndWall(kPurple), 0.0);
  model.addBumperForce(bumperAt(1.52, 0.5), 1.0, 0.0);
  model.refresh();
  EXPECT_FALSE(model.predictor().learned());
  EXPECT_EQ(model.layers().traversable[model.map().toIndex({1.55, -0.6})], 0);
  // Haptic ground truth still wins where it exists (eq. 4, first case).
  EXPECT_EQ(model.layers().traversable[model.map().toIndex({1.52, 0.5})], 1);
}

TEST(TerrainModel, ClearedDiscAroundAPredictionGoalIsTraversable) {
  TerrainModel model(noCarving());
  model.addCloud(sensorAbove(), floorAndWall(kWood), 0.0);
  model.refresh(Eigen::Vector2d(1.55, 0.0), 0.2);
  EXPECT_EQ(model.layers().traversable[model.map().toIndex({1.55, 0.0})], 1);
  EXPECT_EQ(model.layers().traversable[model.map().toIndex({1.55, 0.5})], 0);
}

TEST(TerrainModel, InvalidParametersNameTheField) {
  TerrainModelParams p;
  p.haptic.cell_size_m = 0.1;
  try {
    TerrainModel model(p);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("haptic.cell_size_m"), std::string::npos) << e.what();
  }
  p = TerrainModelParams{};
  p.max_training_force_N = 1.0;
  EXPECT_THROW(TerrainModel{p}, std::invalid_argument);
}

TEST(Explorer, NanPoseAndPauseStopTheRobot) {
  Explorer explorer;
  Eigen::Isometry3d nan_pose = Eigen::Isometry3d::Identity();
  nan_pose.translation().x() = std::nan("");
  const VelocityCommand stop = explorer.update(nan_pose, 0.0);
  EXPECT_EQ(stop.vx_mps, 0.0);
  EXPECT_EQ(stop.yaw_rate_rps, 0.0);
  explorer.pause();
  EXPECT_EQ(explorer.status().state, ExplorerState::kPaused);
  const VelocityCommand paused = explorer.update(Eigen::Isometry3d::Identity(), 1.0);
  EXPECT_EQ(paused.yaw_rate_rps, 0.0);
  explorer.resume();
  EXPECT_EQ(explorer.status().state, ExplorerState::kRunning);
  EXPECT_THROW(explorer.update(Eigen::Isometry3d::Identity(), std::nan("")), std::invalid_argument);
  EXPECT_THROW(explorer.addBumperForce(Eigen::Isometry3d::Identity(), std::nan(""), 0.0),
               std::invalid_argument);
}

TEST(Explorer, StartsByLookingAroundAndFeedsHapticsOnlyWhileProbing) {
  ExplorerParams p;
  p.terrain = noCarving();
  Explorer explorer(p);
  explorer.addCloud(sensorAbove(), floorAndWall(kWood), 0.0);
  const VelocityCommand first = explorer.update(Eigen::Isometry3d::Identity(), 0.0);
  EXPECT_GT(first.yaw_rate_rps, 0.0);  // the camera sees 87 deg: turn to see all around first
  EXPECT_TRUE(explorer.status().looking_around);
  // Free walking with the bumper touching something is no probe: nothing is fused.
  explorer.addBumperForce(bumperAt(1.52, 0.0), 1.0, 0.1);
  EXPECT_EQ(explorer.terrain().haptics().size(), 0u);
}

TEST(Explorer, ClockGoingBackwardsKeepsTheMapAndRestartsTheMission) {
  ExplorerParams p;
  p.terrain = noCarving();
  Explorer explorer(p);
  explorer.addCloud(sensorAbove(), floorAndWall(kWood), 0.0);
  explorer.update(Eigen::Isometry3d::Identity(), 100.0);
  const std::size_t cells = explorer.terrain().map().observedCells();
  explorer.update(Eigen::Isometry3d::Identity(), 5.0);  // sim reset
  EXPECT_EQ(explorer.status().state, ExplorerState::kRunning);
  EXPECT_EQ(explorer.terrain().map().observedCells(), cells);
  explorer.reset();
  EXPECT_EQ(explorer.terrain().map().observedCells(), 0u);
}

TEST(ExplorerParams, InvalidValuesNameTheField) {
  ExplorerParams p;
  p.replan_period_s = 0.0;
  EXPECT_NE(p.validate().find("replan_period_s"), std::string::npos);
  p = ExplorerParams{};
  p.thresholds.f_trav_N = -1.0;
  EXPECT_NE(p.validate().find("thresholds.f_trav_N"), std::string::npos);
  EXPECT_THROW(Explorer{p}, std::invalid_argument);
}

TEST(ExplorerParams, TheThresholdsAndTheInformationGainAreHandedToEveryComponent) {
  ExplorerParams p;
  p.thresholds = {0.2, 3.0, 0.5};
  p.reflexes.traversable_force_N = 9.0;  // a component's copy: overwritten
  p.terrain.information_gain.camera_height_m = 0.25;
  const Explorer explorer(p);
  const ExplorerParams& used = explorer.params();
  EXPECT_EQ(used.terrain.geometry.max_step_height_m, 0.2);
  EXPECT_EQ(used.terrain.haptic.traversable_force_N, 3.0);
  EXPECT_EQ(used.terrain.predictor.traversable_force_N, 3.0);
  EXPECT_EQ(used.reflexes.traversable_force_N, 3.0);
  EXPECT_EQ(used.terrain.predictor.entropy_threshold_nat, 0.5);
  EXPECT_EQ(used.strategy.prediction_entropy_threshold_nat, 0.5);
  EXPECT_EQ(used.strategy.information_gain.camera_height_m, 0.25);
  EXPECT_EQ(explorer.terrain().params().geometry.max_step_height_m, 0.2);
}

/// floorAndWall with the wall `height_m` tall and coloured `low` for y < 0, `high` for y >= 0.
ColoredPointCloud floorAndStep(float height_m, Rgb8 low, Rgb8 high) {
  ColoredPointCloud cloud = floorAndWall(low);
  for (Eigen::Index i = 0; i < cloud.size(); ++i) {
    const float x = cloud.points(0, i);
    if (x >= 1.5f && x < 1.6f) {
      cloud.points(2, i) = height_m;
      cloud.colors[static_cast<std::size_t>(i)] = cloud.points(1, i) < 0.f ? low : high;
    }
  }
  return cloud;
}

// Per process: the same test may run in another checkout at the same time.
std::string tempPath(const std::string& name) {
  return testing::TempDir() + "/" + std::to_string(::getpid()) + "_" + name;
}

void removeState(const std::string& path) {
  std::remove(path.c_str());
  std::remove(TerrainModel::hapticStatePath(path).c_str());
}

TEST(TerrainModel, RaisingFtravFlipsPHapticAndPPredictAndKeepsTheTrainingSet) {
  TerrainModel model(noCarving());
  model.addCloud(sensorAbove(), floorAndWall(kWood), 0.0);
  model.refresh();
  // 3 N pushes into the wall at y = 0: above F_trav = 2 N, so p_haptic = 0 (eq. 2); the one
  // training value is 3 N, the GP's prior mean is the training mean, so same-coloured cells
  // predict exactly 3 N and are untraversable too.
  for (int i = 0; i < 10; ++i) model.addBumperForce(bumperAt(1.52, 0.0), 3.0, 0.01 * i);
  model.refresh();
  const CellIndex touched = model.map().toIndex({1.52, 0.0});
  const CellIndex far = model.map().toIndex({1.55, -0.6});
  ASSERT_NEAR(model.layers().haptic_force[touched], 3.0, 1e-6);
  ASSERT_NEAR(model.layers().predicted_force[far], 3.0, 1e-4);
  EXPECT_EQ(model.layers().traversable[touched], 0);
  EXPECT_EQ(model.layers().traversable[far], 0);
  const std::size_t training = model.predictor().trainingSize();
  const std::size_t haptic = model.haptics().size();
  const std::size_t observed = model.map().observedCells();
  ASSERT_GT(training, 0u);

  model.setThresholds(0.12, 4.0, 0.26);  // F_trav 2 N -> 4 N
  model.refresh();
  EXPECT_EQ(model.layers().traversable[touched], 1);  // 3 N <= 4 N: p_haptic = 1
  EXPECT_EQ(model.layers().traversable[far], 1);      // mu_F = 3 N <= 4 N: p_predict = 1
  EXPECT_NEAR(model.layers().predicted_force[far], 3.0, 1e-4);
  EXPECT_EQ(model.predictor().trainingSize(), training);
  EXPECT_EQ(model.haptics().size(), haptic);
  EXPECT_EQ(model.map().observedCells(), observed);
  EXPECT_EQ(model.params().haptic.traversable_force_N, 4.0);
  EXPECT_EQ(model.params().predictor.traversable_force_N, 4.0);
  EXPECT_EQ(model.predictionSummary().untraversable, 0u);
}

TEST(TerrainModel, RaisingTtravMakesAStepTraversableAndKeepsTheTrainingSet) {
  TerrainModel model(noCarving());
  model.addCloud(sensorAbove(), floorAndStep(0.15f, kWood, kWood), 0.0);
  model.addBumperForce(bumperAt(1.52, 0.0), 5.0, 0.0);
  model.refresh();
  const CellIndex step = model.map().toIndex({1.55, -0.6});
  // 0.15 m > t_trav = 0.12 m: an apparent obstacle (eq. 5), learned rigid (5 N).
  ASSERT_EQ(model.layers().geometric[step], kGeomObstacle);
  EXPECT_EQ(model.layers().traversable[step], 0);
  const std::size_t training = model.predictor().trainingSize();
  ASSERT_GT(training, 0u);
  ASSERT_GT(model.predictor().obstacleCount(), 0u);

  model.setThresholds(0.2, 2.0, 0.26);  // 0.15 m <= 0.2 m: the robot steps over it
  model.refresh();
  EXPECT_EQ(model.layers().geometric[step], kGeomTraversable);
  EXPECT_EQ(model.layers().traversable[step], 1);
  EXPECT_EQ(model.predictor().obstacleCount(), 0u);  // no apparent obstacle left to predict
  EXPECT_EQ(model.predictor().trainingSize(), training);
  // And back: the step is an obstacle again, predicted rigid from the kept sample.
  model.setThresholds(0.12, 2.0, 0.26);
  model.refresh();
  EXPECT_EQ(model.layers().geometric[step], kGeomObstacle);
  EXPECT_EQ(model.layers().traversable[step], 0);
}

TEST(TerrainModel, InvalidThresholdsNameTheFieldAndChangeNothing) {
  TerrainModel model(noCarving());
  auto message = [&](double t, double f, double i) {
    try {
      model.setThresholds(t, f, i);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(-0.1, 2.0, 0.26).find("max_step_height_m"), std::string::npos);
  // F_trav must stay below the training force cap (6.34 N), or every sample looks passable.
  EXPECT_NE(message(0.12, 7.0, 0.26).find("max_training_force_N"), std::string::npos);
  EXPECT_NE(message(0.12, 2.0, std::nan("")).find("entropy_threshold_nat"), std::string::npos);
  EXPECT_EQ(model.params().geometry.max_step_height_m, 0.12);
  EXPECT_EQ(model.params().haptic.traversable_force_N, 2.0);
  EXPECT_EQ(model.params().predictor.traversable_force_N, 2.0);
  EXPECT_EQ(model.params().predictor.entropy_threshold_nat, 0.26);
}

/// A model that has learned: purple fabric pushed with 1 N, wood with 5 N.
TerrainModel learnedModel() {
  TerrainModel model(noCarving());
  model.addCloud(sensorAbove(), floorAndStep(0.5f, kPurple, kWood), 0.0);
  model.refresh();
  for (int i = 0; i < 20; ++i) {
    model.addBumperForce(bumperAt(1.52, -0.5), 1.0 + 0.01 * i, 0.1 * i);
    model.addBumperForce(bumperAt(1.52, 0.5), 5.0 - 0.02 * i, 0.1 * i + 0.05);
  }
  model.refresh();
  return model;
}

TEST(TerrainModel, SavedStateReloadsMapHapticCellsAndTrainingSetExactly) {
  TerrainModel model = learnedModel();
  ASSERT_GE(model.predictor().trainingSize(), 2u);
  const std::string path = tempPath("terrain_state_roundtrip.map");
  model.saveState(path);
  TerrainModel reloaded(noCarving());
  reloaded.loadState(path);
  reloaded.refresh();

  ASSERT_EQ(reloaded.map().observedCells(), model.map().observedCells());
  model.map().forEachCell([&](CellIndex c, const ElevationCell& a) {
    const ElevationCell* b = reloaded.map().find(c);
    ASSERT_NE(b, nullptr);
    EXPECT_EQ(b->height_m, a.height_m);
    EXPECT_EQ(b->variance_m2, a.variance_m2);
    EXPECT_EQ(b->color, a.color);
  });
  ASSERT_EQ(reloaded.haptics().size(), model.haptics().size());
  model.haptics().forEachCell([&](CellIndex c, const HapticCell& a) {
    const HapticCell* b = reloaded.haptics().find(c);
    ASSERT_NE(b, nullptr);
    EXPECT_EQ(b->force_N, a.force_N);
    EXPECT_EQ(b->variance, a.variance);
    EXPECT_EQ(b->measurements, a.measurements);
    EXPECT_EQ(b->last_stamp_s, a.last_stamp_s);
  });
  const auto before = model.predictor().trainingSet();
  const auto after = reloaded.predictor().trainingSet();
  ASSERT_EQ(after.size(), before.size());
  for (std::size_t i = 0; i < before.size(); ++i) {
    EXPECT_EQ(after[i].cell, before[i].cell);
    EXPECT_EQ(after[i].descriptor, before[i].descriptor);
    EXPECT_EQ(after[i].force_N, before[i].force_N);
  }
  // The same GP over the same cells: the same predictions and the same eq. (4) layer.
  const TerrainLayers& a = model.layers();
  const TerrainLayers& b = reloaded.layers();
  ASSERT_EQ(b.traversable.origin(), a.traversable.origin());
  ASSERT_EQ(b.traversable.size(), a.traversable.size());
  EXPECT_EQ(b.traversable.data(), a.traversable.data());
  EXPECT_EQ(b.geometric.data(), a.geometric.data());
  std::size_t predicted = 0;
  for (std::size_t i = 0; i < a.predicted_force.size(); ++i) {
    const float fa = a.predicted_force.data()[i], fb = b.predicted_force.data()[i];
    ASSERT_EQ(std::isnan(fa), std::isnan(fb)) << i;
    if (std::isnan(fa)) continue;
    ++predicted;
    // IncrementalPosterior keeps V in float: the reload adds samples and queries in another
    // order, so its posterior agrees to that path's stated bound, not bit for bit.
    EXPECT_NEAR(fb, fa, 1e-5f);
    EXPECT_NEAR(b.predicted_entropy.data()[i], a.predicted_entropy.data()[i], 1e-6f);
  }
  EXPECT_GT(predicted, 0u);
  const CellIndex fabric = model.map().toIndex({1.55, -0.8});
  const CellIndex wood = model.map().toIndex({1.55, 0.8});
  EXPECT_EQ(b.traversable[fabric], 1);
  EXPECT_EQ(b.traversable[wood], 0);
  removeState(path);
}

TEST(TerrainModel, BadStateFilesNameTheProblemAndKeepTheModel) {
  TerrainModel model = learnedModel();
  const std::string path = tempPath("terrain_state_bad.map");
  model.saveState(path);
  TerrainModel target = learnedModel();
  const std::size_t observed = target.map().observedCells();
  const std::size_t haptic = target.haptics().size();
  const std::size_t training = target.predictor().trainingSize();
  auto loadError = [&](const std::string& p) {
    try {
      target.loadState(p);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::ifstream in(TerrainModel::hapticStatePath(path));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::string> written{path};
  auto variant = [&](const std::string& name, const std::string& haptic_text) {
    const std::string p = tempPath(name);
    written.push_back(p);
    model.map().save(p);
    std::ofstream(TerrainModel::hapticStatePath(p)) << haptic_text;
    return p;
  };
  // Missing map, missing haptic file.
  EXPECT_NE(loadError(tempPath("no_such_state.map")).find("no_such_state.map"), std::string::npos);
  const std::string lonely = tempPath("state_without_haptics.map");
  written.push_back(lonely);
  model.map().save(lonely);
  std::remove(TerrainModel::hapticStatePath(lonely).c_str());
  EXPECT_NE(loadError(lonely).find(".haptic: cannot open"), std::string::npos) << loadError(lonely);
  // Wrong first line, truncated training set, a sample for an untouched cell, bad dimension.
  EXPECT_NE(loadError(variant("state_magic.map", "something else\n" + text)).find("line 1"),
            std::string::npos);
  const std::string truncated = text.substr(0, text.rfind('\n', text.size() - 2) + 1);
  EXPECT_NE(loadError(variant("state_truncated.map", truncated)).find("missing (file truncated?)"),
            std::string::npos)
      << loadError(variant("state_truncated.map", truncated));
  const std::size_t training_line = text.find("training 1 2 ");
  ASSERT_NE(training_line, std::string::npos);
  const std::string stray = text.substr(0, training_line) + "training 1 2 1\n999 999 1.0 0.5 0.5\n";
  EXPECT_NE(loadError(variant("state_stray.map", stray)).find("(999, 999) has no haptic cell"),
            std::string::npos);
  const std::string negative = text.substr(0, training_line) + "training 1 2 -1\n";
  EXPECT_NE(loadError(variant("state_negative.map", negative))
                .find("the training sample count '-1' is not a non-negative integer"),
            std::string::npos)
      << loadError(variant("state_negative.map", negative));
  const std::string header_junk = text.substr(0, training_line) + "training 1 2 0 extra\n";
  EXPECT_NE(loadError(variant("state_header_junk.map", header_junk))
                .find("expected 'training 1 <descriptor_dim> <count>'"),
            std::string::npos);
  const std::string wrong_dim = text.substr(0, training_line) + "training 1 8 0\n";
  EXPECT_NE(loadError(variant("state_dim.map", wrong_dim)).find("descriptors have 8 entries"),
            std::string::npos);
  // The haptic file of this save next to another map (one that never saw the trained cells).
  const std::string foreign = tempPath("state_foreign_map.map");
  written.push_back(foreign);
  TerrainModel(noCarving()).map().save(foreign);
  std::ofstream(TerrainModel::hapticStatePath(foreign)) << text;
  EXPECT_NE(loadError(foreign).find("do not belong together"), std::string::npos)
      << loadError(foreign);
  const std::string garbage = text + "trailing words\n";
  EXPECT_NE(loadError(variant("state_trailing.map", garbage)).find("unexpected content"),
            std::string::npos);
  // Nothing was lost.
  EXPECT_EQ(target.map().observedCells(), observed);
  EXPECT_EQ(target.haptics().size(), haptic);
  EXPECT_EQ(target.predictor().trainingSize(), training);
  EXPECT_NO_THROW(target.loadState(path));
  for (const std::string& p : written) removeState(p);
}

// ---- saveState is atomic as a whole -----------------------------------------------------------

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void writeFile(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

bool exists(const std::string& path) { return std::ifstream(path).good(); }

/// A second state, different from learnedModel()'s in every part: more floor seen 3 m behind
/// and one more touched cell.
TerrainModel otherModel() {
  TerrainModel model = learnedModel();
  Eigen::Isometry3d behind = Eigen::Isometry3d::Identity();
  behind.translation().x() = -3.0;
  model.addCloud(behind, floorAndWall(kWood), 1.0);
  model.addBumperForce(bumperAt(0.3, 0.0), 0.5, 3.0);
  model.refresh();
  return model;
}

void removeStateFiles(const std::string& path) {
  removeState(path);
  for (const char* suffix : {".new", ".partial", ".new.partial", ".haptic.partial"}) {
    std::remove((path + suffix).c_str());
  }
}

TEST(TerrainModel, AKillBetweenTheTwoRenamesLoadsTheCompleteNewState) {
  const TerrainModel old_state = learnedModel();
  const TerrainModel new_state = otherModel();
  const std::string path = tempPath("state_kill_between.map");
  const std::string scratch = tempPath("state_kill_between_new.map");
  old_state.saveState(path);
  new_state.saveState(scratch);
  // What a kill right after the haptic file's rename leaves: the new haptic file, the new map
  // in "<path>.new", the old map still at `path`.
  writeFile(path + ".new", readFile(scratch));
  writeFile(TerrainModel::hapticStatePath(path), readFile(TerrainModel::hapticStatePath(scratch)));
  TerrainModel loaded(noCarving());
  loaded.loadState(path);
  ASSERT_NE(new_state.map().observedCells(), old_state.map().observedCells());
  EXPECT_EQ(loaded.map().observedCells(), new_state.map().observedCells());
  EXPECT_EQ(loaded.haptics().size(), new_state.haptics().size());
  EXPECT_EQ(loaded.predictor().trainingSize(), new_state.predictor().trainingSize());
  // The next save finishes the interrupted one first and leaves no part behind.
  old_state.saveState(path);
  EXPECT_FALSE(exists(path + ".new"));
  TerrainModel again(noCarving());
  again.loadState(path);
  EXPECT_EQ(again.haptics().size(), old_state.haptics().size());
  EXPECT_EQ(again.map().observedCells(), old_state.map().observedCells());
  removeStateFiles(path);
  removeStateFiles(scratch);
}

TEST(TerrainModel, AKillBeforeTheCommitLoadsTheCompleteOldState) {
  const TerrainModel old_state = learnedModel();
  const TerrainModel new_state = otherModel();
  const std::string path = tempPath("state_kill_before.map");
  old_state.saveState(path);
  // A kill after the new map part was written, before the haptic file's rename, with a torn
  // temporary haptic file beside it.
  new_state.map().save(path + ".new");
  writeFile(TerrainModel::hapticStatePath(path) + ".partial", "haptic_exploration_terrain_st");
  TerrainModel loaded(noCarving());
  loaded.loadState(path);
  EXPECT_EQ(loaded.map().observedCells(), old_state.map().observedCells());
  EXPECT_EQ(loaded.haptics().size(), old_state.haptics().size());
  // The next save removes the uncommitted part rather than taking it for the state's map.
  new_state.saveState(path);
  EXPECT_FALSE(exists(path + ".new"));
  TerrainModel again(noCarving());
  again.loadState(path);
  EXPECT_EQ(again.map().observedCells(), new_state.map().observedCells());
  EXPECT_EQ(again.haptics().size(), new_state.haptics().size());
  removeStateFiles(path);
}

TEST(TerrainModel, AMapOfAnotherSaveIsRefusedNamingBothFiles) {
  const TerrainModel old_state = learnedModel();
  const TerrainModel new_state = otherModel();
  const std::string path = tempPath("state_mixed.map");
  old_state.saveState(path);
  TerrainModel target = otherModel();
  const std::size_t haptic = target.haptics().size();
  auto expectRefused = [&] {
    try {
      target.loadState(path);
      FAIL() << "expected std::runtime_error";
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("state_mixed.map.haptic"), std::string::npos) << what;
      EXPECT_NE(what.find("the map " + path + " is "), std::string::npos) << what;
      EXPECT_NE(what.find("do not belong together"), std::string::npos) << what;
    }
    EXPECT_EQ(target.haptics().size(), haptic);
  };
  // The other save's map next to this save's haptic file; no "<path>.new" to fall back on.
  new_state.map().save(path);
  expectRefused();
  // A map of the same cells (the same file size) seen once more: other colours and stamps.
  TerrainModel recoloured = learnedModel();
  recoloured.addCloud(sensorAbove(), floorAndWall(kWood), 1.0);
  ASSERT_EQ(recoloured.map().observedCells(), old_state.map().observedCells());
  recoloured.map().save(path);
  expectRefused();
  // Same for a haptic file whose map line was edited, and one without the map line.
  std::string text = readFile(TerrainModel::hapticStatePath(path));
  const std::size_t second = text.find('\n') + 1;
  writeFile(TerrainModel::hapticStatePath(path),
            text.substr(0, second) + "map 12 0000abcd" + text.substr(text.find('\n', second)));
  EXPECT_THROW(target.loadState(path), std::runtime_error);
  writeFile(TerrainModel::hapticStatePath(path),
            text.substr(0, second) + text.substr(text.find('\n', second) + 1));
  try {
    target.loadState(path);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
  }
  EXPECT_EQ(target.haptics().size(), haptic);
  removeStateFiles(path);
}

TEST(TerrainModel, ADirectoryOrAnEmptyHapticFileIsNamedAsSuch) {
  TerrainModel target(noCarving());
  auto loadError = [&](const std::string& p) {
    try {
      target.loadState(p);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string dir = tempPath("state_dir");
  std::filesystem::create_directories(dir);
  EXPECT_NE(loadError(dir).find(dir + ": is a directory"), std::string::npos) << loadError(dir);
  const std::string path = tempPath("state_empty.map");
  learnedModel().saveState(path);
  writeFile(TerrainModel::hapticStatePath(path), "");
  EXPECT_NE(loadError(path).find(".haptic: is empty"), std::string::npos) << loadError(path);
  std::filesystem::remove(dir);
  removeStateFiles(path);
}

TEST(TerrainModel, StateFilesOfTheFirstFormatStillLoad) {
  const TerrainModel model = learnedModel();
  const std::string path = tempPath("state_version1.map");
  model.saveState(path);
  // Version 1: the same text without the map line, the map read from `path` as it is.
  const std::string text = readFile(TerrainModel::hapticStatePath(path));
  const std::size_t second = text.find('\n') + 1;
  writeFile(TerrainModel::hapticStatePath(path),
            "haptic_exploration_terrain_state 1\n" + text.substr(text.find('\n', second) + 1));
  TerrainModel loaded(noCarving());
  loaded.loadState(path);
  EXPECT_EQ(loaded.map().observedCells(), model.map().observedCells());
  EXPECT_EQ(loaded.haptics().size(), model.haptics().size());
  EXPECT_EQ(loaded.predictor().trainingSize(), model.predictor().trainingSize());
  // Its leftovers (the temporary files of the earlier saveState) go with the next save.
  writeFile(TerrainModel::hapticStatePath(path) + ".tmp", "half");
  writeFile(path + ".partial", "half");
  model.saveState(path);
  EXPECT_FALSE(exists(TerrainModel::hapticStatePath(path) + ".tmp"));
  EXPECT_FALSE(exists(path + ".partial"));
  removeStateFiles(path);
}

// ---- one training path: TerrainModel and the force_learner node learn the same predictor ---

// What the force_learner node does with the tiles it receives, without ROS: the layers the
// elevation mapper cuts its tiles from (heights, colours, p_geom with the mapper's t_trav) over
// the tiles' extent (whole 16-cell tiles, another window than the TerrainModel's), the depression
// layer, every haptic cell's fused force, and one TrainingSet::update.
struct ForceLearnerSeam {
  explicit ForceLearnerSeam(const TerrainModelParams& p)
      : params(p),
        training(TrainingSetParams{p.predictor.descriptor, p.histogram, p.max_training_force_N}),
        predictor(p.predictor) {}

  void step(const ElevationMap& map, const HapticMap& haptics) {
    CellIndex min, max;
    ASSERT_TRUE(map.bounds(min, max));
    auto down = [](int v) { return v >= 0 ? v / 16 * 16 : -((-v + 15) / 16) * 16; };
    min = {down(min.x), down(min.y)};
    max = {down(max.x) + 15, down(max.y) + 15};
    const GridLayer<float> elevation = map.elevationLayer(min, max);
    const GridLayer<Rgb8> color = map.colorLayer(min, max);
    const GridLayer<std::int8_t> geometric =
        geometricTraversability(map, min, max, params.geometry);
    const GridLayer<std::uint8_t> depression =
        depressionLayer(elevation, geometric, params.geometry.max_step_height_m);
    std::vector<HapticSample> cells;
    haptics.forEachCell([&](CellIndex c, const HapticCell& h) {
      cells.push_back(HapticSample{c, h.force_N});
    });
    training.update(TrainingMapView{elevation, color, geometric, depression}, cells, predictor);
  }

  TerrainModelParams params;
  TrainingSet training;
  ForcePredictor predictor;
};

// Every apparent obstacle of the TerrainModel: the same prediction, bit for bit, from the
// node's seam; and the same training set (cells, snapped descriptors, clamped targets, order).
void expectSamePredictions(const TerrainModel& model, const ForcePredictor& node) {
  const TerrainLayers& l = model.layers();
  std::size_t compared = 0, predicted = 0;
  for (std::size_t i = 0; i < l.geometric.size(); ++i) {
    if (l.geometric.data()[i] != kGeomObstacle || l.depression.data()[i] != 0) continue;
    const CellIndex c = l.geometric.cellAt(i);
    const auto a = model.predictor().prediction(c);
    const auto b = node.prediction(c);
    ASSERT_EQ(a.has_value(), b.has_value()) << c.x << ", " << c.y;
    ++compared;
    if (!a) continue;
    EXPECT_EQ(a->mean_N, b->mean_N) << c.x << ", " << c.y;
    EXPECT_EQ(a->variance, b->variance) << c.x << ", " << c.y;
    EXPECT_EQ(a->from_haptics, b->from_haptics) << c.x << ", " << c.y;
    if (!a->from_haptics) ++predicted;
  }
  EXPECT_GT(compared, 50u);
  EXPECT_GT(predicted, 50u);
  EXPECT_EQ(model.predictor().obstacleCount(), node.obstacleCount());
  const auto ta = model.predictor().trainingSet();
  const auto tb = node.trainingSet();
  ASSERT_EQ(ta.size(), tb.size());
  for (std::size_t i = 0; i < ta.size(); ++i) {
    EXPECT_EQ(ta[i].cell, tb[i].cell);
    EXPECT_EQ(ta[i].descriptor, tb[i].descriptor);
    EXPECT_EQ(ta[i].force_N, tb[i].force_N);
  }
}

class OneTrainingPath : public ::testing::TestWithParam<DescriptorKind> {};

// A wood wall with a purple section, a hole in the floor: pushes on the purple (1 N, then a
// re-fused 1.2 N), on the wood (5000 N, clamped to 6.34 N), into the hole (a depression: not
// learned) and on the floor (p_geom = 1: not learned), in two rounds.
TEST_P(OneTrainingPath, TerrainModelAndTheForceLearnerSeamPredictIdentically) {
  TerrainModelParams p = noCarving();
  if (GetParam() == DescriptorKind::kHistogram) p.predictor = ForcePredictorParams::histogram();
  ColoredPointCloud cloud = floorAndWall(kWood);
  for (Eigen::Index i = 0; i < cloud.points.cols(); ++i) {
    const float x = cloud.points(0, i), y = cloud.points(1, i);
    if (x >= 1.5f && x < 1.6f && y > 0.3f) cloud.colors[std::size_t(i)] = kPurple;
    if (x >= 0.8f && x < 0.9f && y >= 0.0f && y < 0.1f) cloud.points(2, i) = -0.15f;
  }
  TerrainModel model(p);
  ForceLearnerSeam node(p);
  model.addCloud(sensorAbove(), cloud, 0.0);
  model.refresh();
  node.step(model.map(), model.haptics());
  EXPECT_FALSE(node.predictor.learned());

  for (int i = 0; i < 10; ++i) model.addBumperForce(bumperAt(1.52, 0.6), 1.0, 0.01 * i);
  model.addBumperForce(bumperAt(1.52, -0.5), 5000.0, 0.2);
  model.addBumperForce(bumperAt(0.82, 0.05), 3.0, 0.3);
  model.addBumperForce(bumperAt(0.4, -0.5), 0.5, 0.4);
  model.refresh();
  node.step(model.map(), model.haptics());
  ASSERT_TRUE(model.predictor().learned());
  expectSamePredictions(model, node.predictor);
  // The clamp reached the training set of both.
  bool clamped = false;
  for (const auto& s : node.predictor.trainingSet()) clamped = clamped || s.force_N == 6.34;
  EXPECT_TRUE(clamped);
  // Haptic cells in the hole (depressions) and on the floor (p_geom = 1) trained neither.
  std::size_t depression_cells = 0, floor_cells = 0;
  std::set<std::pair<int, int>> trained;
  for (const auto& s : node.predictor.trainingSet()) trained.insert({s.cell.x, s.cell.y});
  model.haptics().forEachCell([&](CellIndex c, const HapticCell&) {
    const TerrainLayers& l = model.layers();
    const bool depression = l.depression[c] != 0;
    const bool on_floor = l.geometric[c] == kGeomTraversable;
    depression_cells += depression ? 1 : 0;
    floor_cells += on_floor ? 1 : 0;
    if (depression || on_floor) {
      EXPECT_EQ(trained.count({c.x, c.y}), 0u) << c.x << ", " << c.y;
    }
  });
  EXPECT_GT(depression_cells, 0u);
  EXPECT_GT(floor_cells, 0u);

  for (int i = 0; i < 10; ++i) model.addBumperForce(bumperAt(1.52, 0.6), 1.4, 1.0 + 0.01 * i);
  model.addBumperForce(bumperAt(1.52, 0.1), 2.5, 1.2);
  model.refresh();
  node.step(model.map(), model.haptics());
  expectSamePredictions(model, node.predictor);
}

INSTANTIATE_TEST_SUITE_P(Descriptors, OneTrainingPath,
                         ::testing::Values(DescriptorKind::kAb, DescriptorKind::kHistogram),
                         [](const auto& info) {
                           return info.param == DescriptorKind::kAb ? "ab" : "hist";
                         });

}  // namespace
}  // namespace haptic_exploration

namespace haptic_exploration {
namespace {

// A higher camera sees further over the 0.5 m wall: the unobserved margin behind it promises
// more information (eq. 8's line of sight); a bad height changes nothing.
TEST(TerrainModelCameraHeight, AHigherCameraSeesMoreBehindTheWall) {
  TerrainModel model(noCarving());
  model.addCloud(sensorAbove(), floorAndWall(kWood), 0.0);
  model.refresh();
  const CellIndex before_wall = model.map().toIndex({1.3, 0.0});
  const float low = model.layers().information_gain[before_wall];
  model.setCameraHeight(2.0);
  EXPECT_EQ(model.params().information_gain.camera_height_m, 2.0);
  model.refresh();
  const float high = model.layers().information_gain[before_wall];
  EXPECT_GT(high, low);
  EXPECT_THROW(model.setCameraHeight(std::nan("")), std::invalid_argument);
  EXPECT_THROW(model.setCameraHeight(0.0), std::invalid_argument);
  EXPECT_EQ(model.params().information_gain.camera_height_m, 2.0);
}

// refresh() leaves eq. (8) pending until it is read; one cell read meanwhile agrees with the
// field that layers() then computes, and the field equals a fresh InformationGainField's.
TEST(TerrainModel, TheInformationGainIsComputedOnFirstReadAndAgreesCellByCell) {
  TerrainModel model(noCarving());
  model.addCloud(sensorAbove(), floorAndWall(kWood), 0.0);
  model.refresh();
  EXPECT_TRUE(model.layersWithoutInformationGain().information_gain.empty());  // pending
  const CellIndex before_wall = model.map().toIndex({1.3, 0.0});
  const CellIndex floor = model.map().toIndex({0.5, 0.1});
  const float at_wall = model.informationGainAt(before_wall);
  const float at_floor = model.informationGainAt(floor);
  const TerrainLayers& l = model.layers();
  ASSERT_FALSE(l.information_gain.empty());
  EXPECT_GT(at_wall, 0.f);
  EXPECT_EQ(at_wall, l.information_gain[before_wall]);
  EXPECT_EQ(at_floor, l.information_gain[floor]);
  EXPECT_EQ(model.informationGainAt(floor), l.information_gain[floor]);  // from the field now
  EXPECT_EQ(model.informationGainAt(CellIndex{100000, 0}), 0.f);         // outside the window
  InformationGainField fresh(model.params().information_gain);
  const GridLayer<float>& expected = fresh.compute(l.elevation, l.traversable);
  ASSERT_EQ(expected.size(), l.information_gain.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    ASSERT_EQ(expected.data()[i], l.information_gain.data()[i]) << i;
  }
  // Disabled: nothing pending, the layer stays empty and every cell reads 0.
  model.setInformationGainEnabled(false);
  model.refresh();
  EXPECT_TRUE(model.layers().information_gain.empty());
  EXPECT_EQ(model.informationGainAt(before_wall), 0.f);
}

}  // namespace
}  // namespace haptic_exploration
