// The Explorer facade at run time: thresholds changed live (dynamic_reconfigure), sensors that
// stop, goals that become unreachable, and a saved state a restarted stack resumes from.
#include "haptic_exploration/exploration/explorer.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <stdexcept>
#include <string>

#include "test_support/floor_and_wall_scene.hpp"

namespace haptic_exploration {
namespace {

using test_scene::bumperAt;
using test_scene::floorAndWall;
using test_scene::kFloor;
using test_scene::kPurple;
using test_scene::kWood;

ExplorerParams quietParams() {
  ExplorerParams p;
  p.terrain.map.carving_enabled = false;
  p.terrain.map.min_range_m = 0.0;
  p.look_around_rate_radps = 0.0;  // decide at once
  return p;
}

Eigen::Isometry3d at(double x, double y) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, 0.0);
  return T;
}

bool moves(const VelocityCommand& c) {
  return c.vx_mps != 0.0 || c.vy_mps != 0.0 || c.yaw_rate_rps != 0.0;
}

std::string statePath(const std::string& name) {
  return testing::TempDir() + "/" + std::to_string(::getpid()) + "_" + name + ".map";
}

void removeState(const std::string& path) {
  std::remove(path.c_str());
  std::remove(TerrainModel::hapticStatePath(path).c_str());
}

/// The saved state (map, haptic cells, training set) of a terrain model that has seen the
/// floor and the `wall` and read `force_N` ten times at (1.52, 0).
std::string touchedState(Rgb8 wall, double force_N, const ExplorerParams& p,
                         const std::string& name) {
  TerrainModel model(p.terrain);
  model.addCloud(Eigen::Isometry3d::Identity(), floorAndWall(wall), 0.0);
  model.refresh();
  for (int i = 0; i < 10; ++i) model.addBumperForce(bumperAt(1.52, 0.0), force_N, 0.01 * i);
  model.refresh();  // trains on the touched cells
  const std::string path = statePath(name);
  model.saveState(path);
  return path;
}

/// An explorer resumed from a state in which the wall at (1.52, 0) was pushed with `force_N`,
/// after its first step at (0.5, 0).
Explorer touchedExplorer(Rgb8 wall, double force_N, ExplorerParams p = quietParams()) {
  const std::string path = touchedState(wall, force_N, p, "touched");
  Explorer explorer(p);
  explorer.loadState(path);
  removeState(path);
  explorer.update(at(0.5, 0.0), 1.0);
  return explorer;
}

TEST(Explorer, SetThresholdsAppliesLiveKeepingMapHapticsAndTrainingSet) {
  Explorer explorer = touchedExplorer(kWood, 3.0);
  const TerrainModel& t = explorer.terrain();
  const CellIndex touched = t.map().toIndex({1.52, 0.0});
  const CellIndex far = t.map().toIndex({1.55, -0.6});
  // 3 N > F_trav = 2 N: the touched cell (p_haptic) and its colour (p_predict, mu_F = 3 N: the
  // prior mean is the one training value) are untraversable.
  ASSERT_EQ(t.layers().traversable[touched], 0);
  ASSERT_EQ(t.layers().traversable[far], 0);
  const std::size_t training = t.predictor().trainingSize();
  const std::size_t haptic = t.haptics().size();
  const std::size_t observed = t.map().observedCells();
  ASSERT_GT(training, 0u);

  MissionThresholds th = explorer.thresholds();
  EXPECT_EQ(th.f_trav_N, 2.0);
  th.f_trav_N = 4.0;
  th.i_thr_nat = 0.4;
  explorer.setThresholds(th);
  // Applied at once, nothing forgotten.
  EXPECT_EQ(t.layers().traversable[touched], 1);
  EXPECT_EQ(t.layers().traversable[far], 1);
  EXPECT_EQ(t.predictor().trainingSize(), training);
  EXPECT_EQ(t.haptics().size(), haptic);
  EXPECT_EQ(t.map().observedCells(), observed);
  // Every copy of each threshold moved together.
  const ExplorerParams& p = explorer.params();
  EXPECT_EQ(p.reflexes.traversable_force_N, 4.0);
  EXPECT_EQ(p.terrain.haptic.traversable_force_N, 4.0);
  EXPECT_EQ(p.terrain.predictor.traversable_force_N, 4.0);
  EXPECT_EQ(p.strategy.prediction_entropy_threshold_nat, 0.4);
  EXPECT_EQ(p.terrain.predictor.entropy_threshold_nat, 0.4);
  EXPECT_EQ(explorer.thresholds().i_thr_nat, 0.4);
  EXPECT_EQ(p.thresholds.f_trav_N, 4.0);
  // The next step decides again on the new layers.
  const std::size_t decisions = explorer.status().decisions;
  explorer.update(at(0.5, 0.0), 1.1);
  EXPECT_GT(explorer.status().decisions, decisions);
}

TEST(Explorer, InvalidThresholdsNameTheFieldAndKeepTheOldOnes) {
  Explorer explorer = touchedExplorer(kWood, 3.0);
  MissionThresholds bad = explorer.thresholds();
  bad.f_trav_N = 0.0;
  try {
    explorer.setThresholds(bad);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("f_trav_N"), std::string::npos) << e.what();
  }
  bad = explorer.thresholds();
  bad.t_trav_m = std::nan("");
  EXPECT_THROW(explorer.setThresholds(bad), std::invalid_argument);
  EXPECT_EQ(explorer.thresholds().f_trav_N, 2.0);
  EXPECT_EQ(explorer.thresholds().t_trav_m, 0.12);
  EXPECT_EQ(explorer.params().reflexes.traversable_force_N, 2.0);
  EXPECT_EQ(explorer.terrain().params().geometry.max_step_height_m, 0.12);
}

TEST(Explorer, DeadCameraStandsStillUntilCloudsComeBack) {
  ExplorerParams p = quietParams();
  p.look_around_rate_radps = 0.5;
  Explorer explorer(p);
  explorer.addCloud(Eigen::Isometry3d::Identity(), floorAndWall(kWood), 0.0);
  ASSERT_TRUE(moves(explorer.update(at(0.5, 0.0), 0.0)));  // looking around
  explorer.setSensorHealth({false, true});
  EXPECT_FALSE(explorer.status().camera_alive);
  for (double t = 0.1; t < 3.0; t += 0.1) {
    EXPECT_FALSE(moves(explorer.update(at(0.5, 0.0), t))) << t;
  }
  EXPECT_EQ(explorer.status().state, ExplorerState::kRunning);
  explorer.setSensorHealth({true, true});
  EXPECT_TRUE(explorer.status().camera_alive);
  EXPECT_TRUE(moves(explorer.update(at(0.5, 0.0), 3.0)));
}

// Path length sums the planar steps between running updates: 0.5 -> (3.5, 4) is a 3-4-5 step
// (5 m), then 1 m back along x; a paused update and a step up in z add nothing.
TEST(Explorer, PathLengthSumsThePlanarStepsWhileRunning) {
  Explorer explorer(quietParams());
  explorer.addCloud(Eigen::Isometry3d::Identity(), floorAndWall(kWood), 0.0);
  explorer.update(at(0.5, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(explorer.status().path_length_m, 0.0);
  explorer.update(at(3.5, 4.0), 0.1);
  EXPECT_DOUBLE_EQ(explorer.status().path_length_m, 5.0);
  Eigen::Isometry3d raised = at(2.5, 4.0);
  raised.translation().z() = 0.3;
  explorer.update(raised, 0.2);
  EXPECT_DOUBLE_EQ(explorer.status().path_length_m, 6.0);
  explorer.pause();
  explorer.update(at(2.5, 4.0), 0.3);
  EXPECT_DOUBLE_EQ(explorer.status().path_length_m, 6.0);
  explorer.reset();
  EXPECT_DOUBLE_EQ(explorer.status().path_length_m, 0.0);
}

// A camera outage longer than the progress timeout: the robot stood still on command, so its
// goal is not blacklisted for it when the camera is back; standing still afterwards still is.
TEST(Explorer, ACameraOutageDoesNotCountAgainstTheGoal) {
  ExplorerParams p = quietParams();
  p.strategy.progress_timeout_s = 3.0;
  Explorer explorer(p);
  explorer.addCloud(Eigen::Isometry3d::Identity(), floorAndWall(kWood), 0.0);
  explorer.update(at(0.5, 0.0), 0.0);
  ASSERT_TRUE(explorer.status().has_goal) << explorer.status().detail;
  const CellIndex goal = explorer.lastDecision().goal;
  explorer.update(at(0.5, 0.0), 0.5);  // the first distance to the goal: the progress timer runs
  explorer.update(at(0.5, 0.0), 1.0);
  explorer.setSensorHealth({false, true});
  for (double t = 1.5; t < 20.0; t += 0.5) explorer.update(at(0.5, 0.0), t);
  explorer.setSensorHealth({true, true});
  for (double t = 20.0; t <= 21.0; t += 0.5) {
    explorer.update(at(0.5, 0.0), t);
    ASSERT_TRUE(explorer.status().has_goal) << t;
    EXPECT_EQ(explorer.lastDecision().goal, goal) << "goal dropped at t = " << t;
  }
  bool dropped = false;
  for (double t = 21.5; t < 30.0 && !dropped; t += 0.5) {
    explorer.update(at(0.5, 0.0), t);
    dropped = !explorer.status().has_goal || !(explorer.lastDecision().goal == goal);
  }
  EXPECT_TRUE(dropped) << "no progress after the outage must still blacklist the goal";
}

// A pause in the middle of the look-around: after resume() the robot turns for the rest of it.
TEST(Explorer, APausedLookAroundTurnsForTheRestOfItAfterResume) {
  ExplorerParams p = quietParams();
  p.look_around_rate_radps = 0.5;  // one turn: 4 pi s = 12.6 s
  Explorer explorer(p);
  explorer.addCloud(Eigen::Isometry3d::Identity(), floorAndWall(kWood), 0.0);
  ASSERT_TRUE(explorer.update(at(0.5, 0.0), 0.0).yaw_rate_rps > 0.0);
  ASSERT_TRUE(explorer.update(at(0.5, 0.0), 5.0).yaw_rate_rps > 0.0);
  explorer.pause();
  for (double t = 6.0; t < 100.0; t += 1.0) EXPECT_FALSE(moves(explorer.update(at(0.5, 0.0), t)));
  explorer.resume();
  // 5 s turned before the pause, ~7.6 s left.
  EXPECT_TRUE(explorer.status().state == ExplorerState::kRunning);
  EXPECT_EQ(explorer.update(at(0.5, 0.0), 100.0).yaw_rate_rps, 0.5);
  EXPECT_TRUE(explorer.status().looking_around);
  EXPECT_EQ(explorer.update(at(0.5, 0.0), 106.0).yaw_rate_rps, 0.5);
  explorer.update(at(0.5, 0.0), 109.0);
  EXPECT_FALSE(explorer.status().looking_around);
}

TEST(Explorer, DeadBumperPausesProbingButTheMissionGoesOn) {
  ExplorerParams p = quietParams();
  p.min_information_gain = 1e12;  // nothing left to explore: only probing remains (Alg. 2)
  Explorer explorer(p);
  explorer.addCloud(Eigen::Isometry3d::Identity(), floorAndWall(kWood), 0.0);
  explorer.update(at(0.5, 0.0), 0.0);
  ASSERT_EQ(explorer.status().reason, DecisionReason::kProbeInit) << explorer.status().detail;
  explorer.setSensorHealth({true, false});
  EXPECT_FALSE(explorer.status().bumper_alive);
  explorer.update(at(0.5, 0.0), 0.1);
  // Probing needs the bumper: the mission waits (blocked, turning), it does not finish.
  EXPECT_EQ(explorer.status().reason, DecisionReason::kBlocked) << explorer.status().detail;
  EXPECT_EQ(explorer.status().state, ExplorerState::kRunning);
  EXPECT_NE(explorer.status().detail.find("bumper"), std::string::npos);
  EXPECT_EQ(explorer.status().reflex, ReflexMode::kFollowPath);
  // A stray reading while the bumper counts as dead is ignored: no sampling, no haptic cell.
  explorer.addBumperForce(bumperAt(1.52, 0.0), 5.0, 0.2);
  EXPECT_EQ(explorer.terrain().haptics().size(), 0u);
  explorer.setSensorHealth({true, true});
  explorer.update(at(0.5, 0.0), 0.3);
  EXPECT_EQ(explorer.status().reason, DecisionReason::kProbeInit) << explorer.status().detail;
}

TEST(Explorer, DeadBumperPlansNoPathThroughUnprobedApparentObstacles) {
  // Purple pushed with 1 N: the whole purple wall is predicted traversable.
  Explorer explorer = touchedExplorer(kPurple, 1.0);
  const TerrainModel& t = explorer.terrain();
  ASSERT_EQ(t.layers().traversable[t.map().toIndex({1.55, -0.6})], 1);
  explorer.setSensorHealth({true, false});
  explorer.update(at(0.5, 0.0), 2.0);
  ASSERT_EQ(explorer.status().reason, DecisionReason::kExplore) << explorer.status().detail;
  ASSERT_TRUE(explorer.status().has_goal);
  for (const CellIndex c : explorer.lastDecision().path) {
    const bool unprobed = t.layers().geometric.valueOr(c, kGeomUnknown) == kGeomObstacle &&
                          std::isnan(t.layers().haptic_force.valueOr(c, std::nanf("")));
    EXPECT_FALSE(unprobed) << "path crosses (" << c.x << ", " << c.y << ")";
  }
}

TEST(Explorer, GoalsWithoutProgressAreBlacklistedTheNextTakenAndTheMissionEnds) {
  ExplorerParams p = quietParams();
  p.strategy.progress_timeout_s = 3.0;
  p.finish_when_only_blacklisted_s = 5.0;
  Explorer explorer(p);
  explorer.addCloud(Eigen::Isometry3d::Identity(), floorAndWall(kWood), 0.0);
  // The robot never moves (stuck legs): every goal it picks makes no progress.
  std::set<std::pair<int, int>> goals;
  double t = 0.0;
  for (; t < 600.0 && explorer.status().state == ExplorerState::kRunning; t += 0.5) {
    explorer.update(at(0.5, 0.0), t);
    if (explorer.status().has_goal) {
      const CellIndex g = explorer.lastDecision().goal;
      goals.insert({g.x, g.y});
    }
  }
  EXPECT_GE(goals.size(), 2u) << "the next goal was never taken";
  EXPECT_EQ(explorer.status().state, ExplorerState::kFinished) << explorer.status().detail;
  EXPECT_NE(explorer.status().detail.find("every goal left was tried"), std::string::npos)
      << explorer.status().detail;
  EXPECT_LT(t, 600.0);
}

// A probe goal that the reflex sampled and backed off from, with its vicinity still above I_thr
// (the bumper's readings landed on a front the GP already knew), is not chosen again: the
// robot would push the same front and learn nothing, and the mission could never end.
TEST(Explorer, AProbeSampledWithoutItsEntropyFallingIsNotChosenAgain) {
  ExplorerParams p = quietParams();
  p.min_information_gain = 1e12;  // nothing to explore: only probing is left (Alg. 2)
  Explorer explorer(p);
  // The wall is wood for y < 0.3 and purple above.
  ColoredPointCloud cloud = floorAndWall(kWood);
  for (Eigen::Index i = 0; i < cloud.size(); ++i) {
    if (cloud.points(2, i) > 0.25f && cloud.points(1, i) >= 0.3f) {
      cloud.colors[static_cast<std::size_t>(i)] = kPurple;
    }
  }
  explorer.addCloud(Eigen::Isometry3d::Identity(), cloud, 0.0);
  // The first probe learns the wood (eq. 26): the purple stays above I_thr.
  double t = 0.0;
  explorer.update(at(1.3, -0.5), t);
  ASSERT_EQ(explorer.status().reason, DecisionReason::kProbeInit) << explorer.status().detail;
  const auto step = [&](Eigen::Isometry3d base, Eigen::Vector2d bumper_xy, double force_N) {
    t += 0.1;
    explorer.addBumperForce(bumperAt(bumper_xy.x(), bumper_xy.y()), force_N, t);
    explorer.update(base, t);
  };
  for (int i = 0; i < 150 && explorer.status().reason == DecisionReason::kProbeInit; ++i) {
    step(at(1.3, -0.5), {1.52, -0.5}, 6.0);
  }
  ASSERT_TRUE(explorer.terrain().predictor().learned());
  ASSERT_EQ(explorer.status().reason, DecisionReason::kProbeEntropy) << explorer.status().detail;
  const CellIndex probed = explorer.lastDecision().goal;
  const Eigen::Vector2d goal_xy = explorer.terrain().map().cellCenter(probed);
  ASSERT_GT(goal_xy.y(), 0.3) << "the probe goal is on the purple part";
  // The status names the goal and its I_predict (what a log of the mission reads).
  char where[96];
  std::snprintf(where, sizeof(where), ": (%.2f, %.2f) m, I_predict %.2f nat", goal_xy.x(),
                goal_xy.y(), explorer.lastDecision().value);
  EXPECT_NE(explorer.status().detail.find(where), std::string::npos) << explorer.status().detail;
  EXPECT_GT(explorer.lastDecision().value, p.thresholds.i_thr_nat);
  // The robot stands in front of the purple goal and pushes; the readings land on the wood.
  const Eigen::Isometry3d front = at(goal_xy.x() - 0.2, goal_xy.y());
  std::size_t samplings = explorer.status().samplings;
  bool sampled = false;
  for (int i = 0; i < 200 && explorer.status().state == ExplorerState::kRunning; ++i) {
    step(front, {1.52, -0.5}, 6.0);
    sampled = sampled || explorer.status().samplings > samplings;
    if (sampled && explorer.status().reflex == ReflexMode::kFollowPath) break;
  }
  ASSERT_TRUE(sampled);
  ASSERT_EQ(explorer.status().reflex, ReflexMode::kFollowPath);
  const float h = explorer.terrain().layers().predicted_entropy.valueOr(probed, 0.f);
  ASSERT_GT(h, p.strategy.prediction_entropy_threshold_nat) << "the probed cell stays unsure";
  // Chosen afresh after the back-off: not the probed front (a goal 0.5 m away at least) or,
  // once only such fronts are left, the mission ends by the I_thr rule with them unresolved.
  samplings = explorer.status().samplings;
  for (int i = 0; i < 20; ++i) {
    step(front, {1.52, -0.5}, 0.0);
    if (explorer.status().has_goal) {
      const CellIndex g = explorer.lastDecision().goal;
      const double d = (explorer.terrain().map().cellCenter(g) - goal_xy).norm();
      EXPECT_GT(d, p.strategy.blacklist_radius_m) << "the probed front was chosen again";
    }
  }
  if (explorer.status().state == ExplorerState::kFinished) {
    EXPECT_EQ(explorer.status().reason, DecisionReason::kFinished);
    EXPECT_GT(explorer.lastDecision().unresolved_obstacles, 0u);
  }
}

// The scene seen from a camera at (0, 0, 0.6) m, in its frame; with `gap_half_width_m` > 0 the
// wall is gone for |y| below it (floor there), as a curtain nudged aside by the plate.
ColoredPointCloud fromCameraAbove(Rgb8 wall, double gap_half_width_m) {
  ColoredPointCloud cloud = floorAndWall(wall);
  for (Eigen::Index i = 0; i < cloud.size(); ++i) {
    if (cloud.points(2, i) > 0.25f && std::abs(cloud.points(1, i)) < gap_half_width_m) {
      cloud.points(2, i) = 0.0f;
      cloud.colors[static_cast<std::size_t>(i)] = kFloor;
    }
    cloud.points(2, i) -= 0.6f;
  }
  return cloud;
}

// Only probing is left (Alg. 2), and the map carves away what the camera sees through.
ExplorerParams probingWithCarving() {
  ExplorerParams p = quietParams();
  p.min_information_gain = 1e12;
  p.terrain.map.carving_enabled = true;
  p.terrain.map.carving_every_n_clouds = 1;
  p.terrain.map.carving_ray_stride = 1;
  return p;
}

Eigen::Isometry3d cameraAbove() {
  Eigen::Isometry3d camera = Eigen::Isometry3d::Identity();
  camera.translation() = Eigen::Vector3d(0.0, 0.0, 0.6);
  return camera;
}

// The explorer sees the purple wall and, from (1, 0), chooses its first probe goal on it.
void seeTheWallAndDecide(Explorer& explorer) {
  explorer.addCloud(cameraAbove(), fromCameraAbove(kPurple, 0.0), 0.0);
  explorer.update(at(1.0, 0.0), 0.0);
}

// The wall's middle (|y| < 0.12 m) is carved away, as a curtain the plate nudged aside.
void carveTheWallsMiddle(Explorer& explorer) {
  for (int i = 1; i <= 3; ++i) {
    explorer.addCloud(cameraAbove(), fromCameraAbove(kPurple, 0.12), 0.1 * i);
  }
}

// A probe goal whose cells the latest map no longer shows as an apparent obstacle (the plate
// nudged a curtain aside, the camera cannot see closer than its minimum range) is still the
// obstacle the robot came to touch: within the reflex's 0.25 m of it the push starts, so the
// readings of the contact are taken, instead of the robot reaching the goal with none.
TEST(Explorer, APushStartsAtAProbeGoalTheMapNoLongerShows) {
  Explorer explorer(probingWithCarving());
  seeTheWallAndDecide(explorer);
  ASSERT_EQ(explorer.status().reason, DecisionReason::kProbeInit) << explorer.status().detail;
  const CellIndex goal = explorer.lastDecision().goal;
  const Eigen::Vector2d goal_xy = explorer.terrain().map().cellCenter(goal);
  ASSERT_LT(std::abs(goal_xy.y()), 0.05);
  // The rest of the cleared disc around the goal still holds apparent obstacles, so the goal is
  // kept at the next decision.
  carveTheWallsMiddle(explorer);
  explorer.update(at(1.0, 0.0), 1.5);
  ASSERT_EQ(explorer.lastDecision().goal, goal) << explorer.status().detail;
  ASSERT_NE(explorer.terrain().layers().geometric.valueOr(goal, kGeomUnknown), kGeomObstacle)
      << "the goal cell is floor in the latest map";
  explorer.update(at(goal_xy.x() - 0.4, goal_xy.y()), 1.6);
  EXPECT_EQ(explorer.status().reflex, ReflexMode::kFollowPath);  // 0.4 m away: not yet
  explorer.update(at(goal_xy.x() - 0.2, goal_xy.y()), 1.7);
  EXPECT_EQ(explorer.status().reflex, ReflexMode::kPushThrough);
  // A contact now is haptic ground truth for the cells under the plate.
  const std::size_t readings = explorer.status().haptic_readings;
  explorer.addBumperForce(bumperAt(goal_xy.x(), goal_xy.y()), 0.5, 1.75);
  EXPECT_GT(explorer.status().haptic_readings, readings);
}

// With contact_settle_distance_m, a push's readings at or below F_trav are ground truth only once
// the bumper is that far into the contact; a reading above F_trav is at once.
TEST(Explorer, ASettleDistanceKeepsTheEntryOfAContactBelowFtravOut) {
  ExplorerParams params = probingWithCarving();
  params.contact_settle_distance_m = 0.2;
  Explorer explorer(params);
  seeTheWallAndDecide(explorer);
  ASSERT_EQ(explorer.status().reason, DecisionReason::kProbeInit) << explorer.status().detail;
  const Eigen::Vector2d goal_xy = explorer.terrain().map().cellCenter(explorer.lastDecision().goal);
  explorer.update(at(goal_xy.x() - 0.2, goal_xy.y()), 1.0);
  ASSERT_EQ(explorer.status().reflex, ReflexMode::kPushThrough);
  const auto fused = [&](double depth_m, double force_N) {
    const std::size_t before = explorer.status().haptic_readings;
    explorer.addBumperForce(bumperAt(goal_xy.x() + depth_m, goal_xy.y()), force_N, 1.1);
    return explorer.status().haptic_readings > before;
  };
  EXPECT_FALSE(fused(0.0, 1.0));  // the contact begins
  EXPECT_FALSE(fused(0.1, 1.9));
  EXPECT_TRUE(fused(0.12, 2.3));  // above F_trav: untraversable, whatever comes after
  EXPECT_FALSE(fused(0.15, 1.9));
  EXPECT_TRUE(fused(0.25, 1.9));  // 0.25 m in: settled
  EXPECT_TRUE(fused(0.3, 0.5));
}

// An operator goal is no probe: passing the last probe goal on the way there starts no push.
TEST(Explorer, AnOperatorGoalStartsNoPushAtTheLastProbeGoal) {
  Explorer explorer(probingWithCarving());
  seeTheWallAndDecide(explorer);
  ASSERT_EQ(explorer.status().reason, DecisionReason::kProbeInit) << explorer.status().detail;
  const Eigen::Vector2d goal_xy = explorer.terrain().map().cellCenter(explorer.lastDecision().goal);
  carveTheWallsMiddle(explorer);
  explorer.goTo(Eigen::Vector2d(0.5, 0.5));
  explorer.update(at(1.0, 0.0), 1.5);  // plans the way to the operator goal, 0.5 m from the wall
  ASSERT_TRUE(explorer.status().operator_goal) << explorer.status().detail;
  explorer.update(at(goal_xy.x() - 0.2, goal_xy.y()), 1.6);
  EXPECT_EQ(explorer.status().reflex, ReflexMode::kFollowPath);
}

TEST(Explorer, AReloadedExplorerPredictsTheSameAndResumes) {
  Explorer explorer = touchedExplorer(kPurple, 1.0);
  const std::string path =
      testing::TempDir() + "/" + std::to_string(::getpid()) + "_explorer_state.map";
  explorer.saveState(path);
  Explorer restarted(quietParams());
  restarted.loadState(path);
  const TerrainLayers& a = explorer.terrain().layers();
  const TerrainLayers& b = restarted.terrain().layers();
  ASSERT_EQ(b.predicted_force.origin(), a.predicted_force.origin());
  ASSERT_EQ(b.predicted_force.size(), a.predicted_force.size());
  std::size_t predicted = 0;
  for (std::size_t i = 0; i < a.predicted_force.size(); ++i) {
    const float fa = a.predicted_force.data()[i], fb = b.predicted_force.data()[i];
    ASSERT_EQ(std::isnan(fa), std::isnan(fb));
    if (std::isnan(fa)) continue;
    ++predicted;
    EXPECT_EQ(fb, fa);
  }
  EXPECT_GT(predicted, 0u);
  EXPECT_EQ(b.traversable.data(), a.traversable.data());
  EXPECT_EQ(restarted.status().training_samples, explorer.terrain().predictor().trainingSize());
  EXPECT_EQ(restarted.status().haptic_cells, explorer.terrain().haptics().size());
  EXPECT_GT(restarted.status().observed_area_m2, 0.0);
  // It resumes: the next step plans on the loaded map.
  restarted.update(at(0.5, 0.0), 10.0);
  EXPECT_EQ(restarted.status().reason, DecisionReason::kExplore) << restarted.status().detail;
  // A bad file is an error naming it; the loaded state stays.
  try {
    restarted.loadState(testing::TempDir() + "/missing_state.map");
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing_state.map"), std::string::npos) << e.what();
  }
  EXPECT_EQ(restarted.terrain().map().observedCells(), explorer.terrain().map().observedCells());
  EXPECT_EQ(restarted.terrain().predictor().trainingSize(),
            explorer.terrain().predictor().trainingSize());
  std::remove(path.c_str());
  std::remove(TerrainModel::hapticStatePath(path).c_str());
}

TEST(Explorer, LoadStateRefusesAMapAndHapticFileOfTwoSavesAndKeepsItsState) {
  const ExplorerParams p = quietParams();
  // The haptic cells and training set of one save next to the map of another that never saw
  // the touched wall (a floor alone, shifted 5 m away).
  const std::string touched = touchedState(kPurple, 1.0, p, "pair_touched");
  TerrainModel elsewhere(p.terrain);
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation().x() = -5.0;
  elsewhere.addCloud(far, floorAndWall(kWood), 0.0);
  const std::string mixed = statePath("pair_mixed");
  elsewhere.saveState(mixed);
  {
    std::ifstream in(TerrainModel::hapticStatePath(touched));
    std::ofstream(TerrainModel::hapticStatePath(mixed)) << in.rdbuf();
  }
  Explorer explorer = touchedExplorer(kWood, 3.0);
  const std::size_t observed = explorer.terrain().map().observedCells();
  const std::size_t haptic = explorer.terrain().haptics().size();
  const std::size_t training = explorer.terrain().predictor().trainingSize();
  const std::vector<std::uint8_t> traversable = explorer.terrain().layers().traversable.data();
  try {
    explorer.loadState(mixed);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("pair_mixed.map.haptic"), std::string::npos) << what;
    EXPECT_NE(what.find("do not belong together"), std::string::npos) << what;
  }
  EXPECT_EQ(explorer.terrain().map().observedCells(), observed);
  EXPECT_EQ(explorer.terrain().haptics().size(), haptic);
  EXPECT_EQ(explorer.terrain().predictor().trainingSize(), training);
  EXPECT_EQ(explorer.terrain().layers().traversable.data(), traversable);
  EXPECT_EQ(explorer.status().haptic_cells, haptic);
  // The matching pair loads.
  EXPECT_NO_THROW(explorer.loadState(touched));
  EXPECT_EQ(explorer.terrain().predictor().trainingSize(), explorer.status().training_samples);
  removeState(touched);
  removeState(mixed);
}

}  // namespace
}  // namespace haptic_exploration

namespace haptic_exploration {
namespace {

// The floor patch is surrounded by unknown cells: the explorer explores towards them, unless
// they lie beyond max_explore_distance_m from its start, when it turns to probing (eq. 26).
TEST(Explorer, ExploresOnlyWithinMaxExploreDistanceOfTheStart) {
  for (const double radius_m : {0.0, 0.4}) {
    ExplorerParams p = quietParams();
    p.max_explore_distance_m = radius_m;
    Explorer explorer(p);
    explorer.addCloud(Eigen::Isometry3d::Identity(), floorAndWall(kWood), 0.0);
    explorer.update(at(0.5, 0.0), 1.0);
    const ExplorationDecision& d = explorer.lastDecision();
    if (radius_m == 0.0) {
      EXPECT_EQ(d.reason, DecisionReason::kExplore) << d.detail;
    } else {
      EXPECT_EQ(d.reason, DecisionReason::kProbeInit) << d.detail;
    }
  }
  ExplorerParams bad = quietParams();
  bad.max_explore_distance_m = -1.0;
  EXPECT_NE(bad.validate().find("max_explore_distance_m"), std::string::npos);
}

}  // namespace
}  // namespace haptic_exploration

namespace haptic_exploration {
namespace {

// A wall learned passable (a curtain) is traversable, and the unknown ground beyond it makes
// its cells informative; still no exploration goal lies on it: the robot looks around from free
// ground, not from inside an obstacle it pushes through.
TEST(Explorer, NoExplorationGoalOnAnApparentObstacleLearnedPassable) {
  ExplorerParams p = quietParams();
  p.min_information_gain = 1.0;
  p.strategy.min_cluster_size = 1;
  Explorer explorer = touchedExplorer(kPurple, 1.0, p);
  const TerrainLayers& l = explorer.terrain().layers();
  const CellIndex wall = explorer.terrain().map().toIndex({1.55, 0.5});
  ASSERT_EQ(l.geometric[wall], kGeomObstacle);
  ASSERT_EQ(l.traversable[wall], 1);  // learned passable
  ASSERT_GT(l.information_gain[wall], 1.f);
  explorer.update(at(0.5, 0.0), 2.0);
  const ExplorationDecision& d = explorer.lastDecision();
  ASSERT_EQ(d.reason, DecisionReason::kExplore) << d.detail;
  ASSERT_FALSE(d.candidates.empty());
  for (const GoalCandidate& c : d.candidates) {
    EXPECT_NE(l.geometric.valueOr(c.cell, kGeomUnknown), kGeomObstacle)
        << "goal candidate (" << c.cell.x << ", " << c.cell.y << ") on the wall";
  }
}

/// Floor x in [0, 2.2], y in [-1, 1], and a 0.35 m wide slot of 0.5 m tall walls from x = 1.0
/// to its closed end at x = 2.0: every cell inside lies within the 0.2 m robot radius of a wall.
ColoredPointCloud floorWithASlot() {
  std::vector<Eigen::Vector3f> pts;
  for (float x = 0.01f; x < 2.2f; x += 0.02f) {
    for (float y = -0.99f; y < 1.0f; y += 0.02f) {
      const float ay = std::abs(y);
      const bool side = x >= 1.0f && x < 2.1f && ay >= 0.175f && ay < 0.275f;
      const bool end = x >= 2.0f && x < 2.1f && ay < 0.275f;
      pts.emplace_back(x, y, side || end ? 0.5f : 0.0f);
    }
  }
  ColoredPointCloud cloud;
  cloud.resize(static_cast<Eigen::Index>(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    cloud.points.col(static_cast<Eigen::Index>(i)) = pts[i];
    cloud.colors[i] = pts[i].z() > 0.f ? kWood : kFloor;
  }
  return cloud;
}

// The map can close a gap around a robot that walked in while its far side was unobserved: the
// robot then stands in cells too close to obstacles, beyond the escape disc, and no path leaves.
// The disc is widened (to max_escape_radius_m) before the mission ends.
TEST(Explorer, ARobotInAPocketTooCloseToObstaclesWalksOutOfIt) {
  ExplorerParams p = quietParams();
  p.terrain.learning_enabled = false;  // the baseline: the slot's walls are walls
  p.max_escape_radius_m = 0.0;
  Explorer trapped(p);
  trapped.addCloud(Eigen::Isometry3d::Identity(), floorWithASlot(), 0.0);
  trapped.update(at(1.8, 0.0), 1.0);
  EXPECT_EQ(trapped.status().state, ExplorerState::kFinished) << trapped.status().detail;
  EXPECT_TRUE(trapped.lastDecision().unreachable_work);
  p.max_escape_radius_m = ExplorerParams{}.max_escape_radius_m;
  ASSERT_EQ(p.max_escape_radius_m, 1.2);
  Explorer explorer(p);
  explorer.addCloud(Eigen::Isometry3d::Identity(), floorWithASlot(), 0.0);
  explorer.update(at(1.8, 0.0), 1.0);
  ASSERT_TRUE(explorer.status().has_goal) << explorer.status().detail;
  EXPECT_EQ(explorer.status().state, ExplorerState::kRunning);
  EXPECT_NE(explorer.status().detail.find("leaving a pocket: escape disc"), std::string::npos)
      << explorer.status().detail;
  EXPECT_FALSE(explorer.lastDecision().path.empty());
  // The kept goal's re-plans use the same disc: the robot walks on, out of the slot.
  const VelocityCommand cmd = explorer.update(at(1.8, 0.0), 1.5);
  EXPECT_TRUE(explorer.status().has_goal) << explorer.status().detail;
  EXPECT_TRUE(moves(cmd));
  p.max_escape_radius_m = -1.0;
  EXPECT_NE(p.validate().find("max_escape_radius_m"), std::string::npos) << p.validate();
}

TEST(Explorer, ModesNameTheStrategyAndLearningOffMeansTheBaseline) {
  ExplorerParams p;
  EXPECT_EQ(effectiveMode(p), ExplorationMode::kProposed);
  p.terrain.learning_enabled = false;  // the nodes' `learning` switch
  EXPECT_EQ(effectiveMode(p), ExplorationMode::kBaseline);
  p.mode = ExplorationMode::kFrontier;
  EXPECT_EQ(effectiveMode(p), ExplorationMode::kFrontier);
  EXPECT_STREQ(toString(ExplorationMode::kProposed), "proposed");
  EXPECT_STREQ(toString(ExplorationMode::kBaseline), "baseline");
  EXPECT_STREQ(toString(ExplorationMode::kFrontier), "frontier");
  // Only the proposed mode learns.
  p = {};
  p.mode = ExplorationMode::kBaseline;
  EXPECT_FALSE(Explorer(p).params().terrain.learning_enabled);
  p.frontier.gain_scale = -1.0;
  EXPECT_NE(p.validate().find("frontier.FrontierStrategyParams.gain_scale"), std::string::npos)
      << p.validate();
}

// The explore_lite peer chooses frontiers, and a bumper reading, even one that sets off the
// sampling reflex, teaches it nothing: apparent obstacles are walls.
TEST(Explorer, FrontierModeGoesToFrontiersAndTouchesNothing) {
  for (const ExplorationMode mode : {ExplorationMode::kFrontier, ExplorationMode::kProposed}) {
    SCOPED_TRACE(toString(mode));
    ExplorerParams p = quietParams();
    p.mode = mode;
    Explorer explorer(p);
    explorer.addCloud(Eigen::Isometry3d::Identity(), floorAndWall(kWood), 0.0);
    explorer.update(at(0.5, 0.0), 0.0);
    const ExplorationDecision& d = explorer.lastDecision();
    ASSERT_EQ(d.reason, DecisionReason::kExplore) << d.detail;
    EXPECT_EQ(d.detail.find("frontier") != std::string::npos, mode == ExplorationMode::kFrontier)
        << d.detail;
    // explore_lite has no use for I_model (eq. 8): not computed.
    EXPECT_EQ(explorer.terrain().layers().information_gain.empty(),
              mode == ExplorationMode::kFrontier);
    for (int i = 0; i < 30; ++i) {
      explorer.addBumperForce(bumperAt(1.52, 0.0), 3.0, 0.1 + 0.1 * i);
      explorer.update(at(0.5, 0.0), 0.1 + 0.1 * i);
    }
    EXPECT_EQ(explorer.status().samplings, 1u);  // the reflex still stops the robot
    if (mode == ExplorationMode::kFrontier) {
      EXPECT_EQ(explorer.status().haptic_readings, 0u);
      EXPECT_EQ(explorer.terrain().haptics().size(), 0u);
    } else {
      EXPECT_GT(explorer.status().haptic_readings, 0u);
    }
  }
}

}  // namespace
}  // namespace haptic_exploration

namespace haptic_exploration {
namespace {

// Walks the commands (base-frame velocities) at 10 Hz from (x, y, yaw) for at most max_s;
// returns the final pose.
Eigen::Vector3d walk(Explorer& explorer, Eigen::Vector3d pose, double t0, double max_s) {
  const double dt = 0.1;
  for (double t = t0; t < t0 + max_s; t += dt) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(pose.x(), pose.y(), 0.0);
    T.linear() = Eigen::AngleAxisd(pose.z(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const VelocityCommand c = explorer.update(T, t);
    if (explorer.status().state != ExplorerState::kRunning) break;
    const double cy = std::cos(pose.z()), sy = std::sin(pose.z());
    pose.x() += (c.vx_mps * cy - c.vy_mps * sy) * dt;
    pose.y() += (c.vx_mps * sy + c.vy_mps * cy) * dt;
    pose.z() += c.yaw_rate_rps * dt;
  }
  return pose;
}

TEST(Explorer, PassiveMapsAndLearnsFromEveryContactButNeverDrives) {
  // A running explorer that has not started probing: a contact is not haptic ground truth.
  Explorer live(quietParams());
  live.addCloud(Eigen::Isometry3d::Identity(), floorAndWall(kPurple), 0.0);
  live.addBumperForce(bumperAt(1.52, 0.0), 0.8, 0.0);
  EXPECT_EQ(live.terrain().haptics().size(), 0u);

  Explorer replay(quietParams());
  replay.setPassive(true);
  EXPECT_EQ(replay.status().state, ExplorerState::kPaused);
  replay.resume();  // a replay does not drive
  EXPECT_EQ(replay.status().state, ExplorerState::kPaused);
  EXPECT_THROW(replay.goTo(Eigen::Vector2d(1.0, 0.0)), std::logic_error);
  replay.addCloud(Eigen::Isometry3d::Identity(), floorAndWall(kPurple), 0.0);
  // Below the contact force: no contact; at or above it: ground truth, whatever the reflexes.
  replay.addBumperForce(bumperAt(1.52, 0.0), 0.5 * quietParams().contact_force_N, 0.0);
  EXPECT_EQ(replay.terrain().haptics().size(), 0u);
  for (int i = 0; i < 10; ++i) replay.addBumperForce(bumperAt(1.52, 0.0), 0.8, 0.01 * i);
  EXPECT_GT(replay.terrain().haptics().size(), 0u);
  EXPECT_EQ(replay.status().haptic_readings, 10u);
  const VelocityCommand cmd = replay.update(at(0.5, 0.0), 1.0);
  EXPECT_FALSE(moves(cmd));
  // The layers and the predictions follow the recording.
  EXPECT_GT(replay.status().observed_area_m2, 1.0);
  EXPECT_EQ(replay.status().haptic_cells, replay.terrain().haptics().size());
  EXPECT_GT(replay.status().training_samples, 0u);
  EXPECT_FALSE(replay.terrain().layers().traversable.empty());
  replay.reset();
  EXPECT_TRUE(replay.passive());
  EXPECT_EQ(replay.status().state, ExplorerState::kPaused);
}

TEST(ExplorerOperatorGoal, DrivesThereWithTheMissionsPlannerAndPauses) {
  Explorer explorer(quietParams());
  EXPECT_FALSE(explorer.startPosition().has_value());
  explorer.addCloud(Eigen::Isometry3d::Identity(), floorAndWall(kWood), 0.0);
  explorer.update(at(0.5, 0.0), 0.0);
  ASSERT_TRUE(explorer.startPosition().has_value());
  EXPECT_TRUE(explorer.startPosition()->isApprox(Eigen::Vector2d(0.5, 0.0)));
  explorer.pause();
  explorer.goTo(Eigen::Vector2d(1.0, 0.6));  // starts the paused mission
  EXPECT_EQ(explorer.status().state, ExplorerState::kRunning);
  EXPECT_TRUE(explorer.status().operator_goal);
  const Eigen::Vector3d end = walk(explorer, Eigen::Vector3d(0.5, 0.0, 0.0), 0.1, 120.0);
  EXPECT_EQ(explorer.status().state, ExplorerState::kPaused);
  EXPECT_FALSE(explorer.status().operator_goal);
  EXPECT_EQ(explorer.status().detail, "reached the operator goal");
  EXPECT_LT((end.head<2>() - Eigen::Vector2d(1.0, 0.6)).norm(), 0.2) << end.transpose();
  // resume() explores again.
  explorer.resume();
  EXPECT_EQ(explorer.status().state, ExplorerState::kRunning);
}

TEST(ExplorerOperatorGoal, AGoalOutsideTheMapPausesSayingWhy) {
  Explorer explorer(quietParams());
  explorer.addCloud(Eigen::Isometry3d::Identity(), floorAndWall(kWood), 0.0);
  explorer.update(at(0.5, 0.0), 0.0);
  explorer.goTo(Eigen::Vector2d(40.0, 40.0));
  EXPECT_FALSE(moves(explorer.update(at(0.5, 0.0), 0.1)));
  EXPECT_EQ(explorer.status().state, ExplorerState::kPaused);
  EXPECT_NE(explorer.status().detail.find("operator goal not reached"), std::string::npos)
      << explorer.status().detail;
}

TEST(ExplorerOperatorGoal, BadGoalsAndAStoppedMissionAreRefused) {
  Explorer explorer(quietParams());
  EXPECT_THROW(explorer.goTo(Eigen::Vector2d(std::nan(""), 0.0)), std::invalid_argument);
  explorer.stop();
  EXPECT_THROW(explorer.goTo(Eigen::Vector2d(1.0, 0.0)), std::logic_error);
}

}  // namespace
}  // namespace haptic_exploration
