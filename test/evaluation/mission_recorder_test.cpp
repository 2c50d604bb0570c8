#include "haptic_exploration/evaluation/mission_recorder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "haptic_exploration/evaluation/mission_report.hpp"
#include "haptic_exploration/world/world_loader.hpp"
#include "test_support/floor_and_wall_scene.hpp"

namespace haptic_exploration::evaluation {
namespace {

using test_scene::bumperAt;
using test_scene::floorAndWall;
using test_scene::kWood;

Eigen::Isometry3d at(double x, double y) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, 0.0);
  return T;
}

// The scene of test_support/floor_and_wall_scene.hpp seen at once, with nothing left to explore
// (no exploration goal: min_information_gain out of reach), a robot that never moves from
// (0.5, 0), and short timeouts, so every mission ends within seconds of its clock.
ExplorerParams sceneParams(ExplorationMode mode) {
  ExplorerParams p;
  p.mode = mode;
  p.terrain.map.carving_enabled = false;
  p.terrain.map.min_range_m = 0.0;
  p.look_around_rate_radps = 0.0;
  p.min_information_gain = 1e12;
  p.strategy.progress_timeout_s = 3.0;
  p.frontier.progress_timeout_s = 3.0;
  p.finish_when_only_blacklisted_s = 5.0;
  return p;
}

// Runs the explorer on the scene until it leaves the running state or 600 s pass.
void runScene(Explorer& explorer) {
  explorer.addCloud(Eigen::Isometry3d::Identity(), floorAndWall(kWood), 0.0);
  for (double t = 0.0; t < 600.0 && explorer.status().state == ExplorerState::kRunning; t += 0.5) {
    explorer.update(at(0.5, 0.0), t);
  }
}

// An explorer that resumes from a model that has seen the scene and was pushed 10 times with
// 3 N at (1.52, 0): the predictor is learned on the wall's colour.
Explorer touchedExplorer(ExplorerParams p, const std::string& name) {
  TerrainModel model(withThresholds(p, p.thresholds).terrain);
  model.addCloud(Eigen::Isometry3d::Identity(), floorAndWall(kWood), 0.0);
  model.refresh();
  for (int i = 0; i < 10; ++i) model.addBumperForce(bumperAt(1.52, 0.0), 3.0, 0.01 * i);
  model.refresh();
  const std::string path = testing::TempDir() + "/he_recorder_" + name + ".map";
  model.saveState(path);
  Explorer explorer(p);
  explorer.loadState(path);
  std::filesystem::remove(path);
  std::filesystem::remove(TerrainModel::hapticStatePath(path));
  return explorer;
}

// report.json as writeMissionReport writes it for `result` (into a temporary folder, removed).
nlohmann::json writtenReport(const MissionReportContext& context, const Explorer& explorer,
                             const MissionResult& result, const std::string& name) {
  const std::string out = (std::filesystem::temp_directory_path() / name).string();
  std::filesystem::remove_all(out);
  writeMissionReport(context, explorer, result, out);
  std::ifstream in(out + "/report.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  std::filesystem::remove_all(out);
  return report;
}

MissionRecorder arenaRecorder(MissionRecorderParams params = {}) {
  const world::WorldDescription world = world::loadWorld("arena_indoor");
  return MissionRecorder(world, MissionRecorder::startPose(world), params);
}

TEST(MissionRecorder, RecordsOnTheRecordPeriodGridAndOnceAfterAGap) {
  MissionRecorder recorder = arenaRecorder();
  const Explorer explorer;
  EXPECT_NE(recorder.record(explorer, 0.1), nullptr);  // the first call always records
  EXPECT_EQ(recorder.record(explorer, 0.5), nullptr);
  EXPECT_NE(recorder.record(explorer, 1.0), nullptr);  // t = 1 s of the grid 0, 1, 2, ...
  EXPECT_EQ(recorder.record(explorer, 1.9), nullptr);
  // A ROS node that lagged from 2 s to 5.3 s records once and resumes a period later.
  EXPECT_NE(recorder.record(explorer, 5.3), nullptr);
  EXPECT_EQ(recorder.record(explorer, 6.2), nullptr);
  EXPECT_NE(recorder.record(explorer, 6.3), nullptr);
  ASSERT_EQ(recorder.series().size(), 4u);
  EXPECT_DOUBLE_EQ(recorder.series()[2].sim_time_s, 5.3);
  EXPECT_EQ(recorder.series()[0].entropy_histogram.size(), static_cast<std::size_t>(kEntropyBins));
  recorder.reset();  // sim time jumped back: the series starts over
  EXPECT_TRUE(recorder.series().empty());
  EXPECT_NE(recorder.record(explorer, 0.05), nullptr);
}

// A full series drops every other sample and records on a grid twice as coarse: 4 samples at
// most, period 1 s: t = 0..3, then {0, 2} + 4, 6, then {0, 4} + 8, 12, ...
TEST(MissionRecorder, AFullSeriesHalvesItselfAndDoublesThePeriod) {
  MissionRecorderParams params;
  params.max_series_samples = 4;
  MissionRecorder recorder = arenaRecorder(params);
  const Explorer explorer;
  std::vector<double> recorded;
  for (int t = 0; t <= 13; ++t) {
    if (recorder.record(explorer, t) != nullptr) recorded.push_back(t);
    EXPECT_LE(recorder.series().size(), 4u);
  }
  EXPECT_EQ(recorded, (std::vector<double>{0, 1, 2, 3, 4, 6, 8, 12}));
  std::vector<double> kept;
  for (const MissionSample& s : recorder.series()) kept.push_back(s.sim_time_s);
  EXPECT_EQ(kept, (std::vector<double>{0, 4, 8, 12}));
  EXPECT_DOUBLE_EQ(recorder.recordPeriod(), 4.0);
  recorder.reset();
  EXPECT_DOUBLE_EQ(recorder.recordPeriod(), 1.0);
  params.max_series_samples = 1;
  EXPECT_NE(params.validate().find("max_series_samples"), std::string::npos);
}

TEST(MissionRecorder, AnEmptyMapExploresNothingOfTheWorldsReachableFloor) {
  MissionRecorder recorder = arenaRecorder();
  Explorer explorer;
  recorder.record(explorer, 0.0);
  recorder.record(explorer, 1.0);
  const MissionResult r = recorder.finish(explorer, 1.5, "max_sim_time", 0.25);
  EXPECT_EQ(r.finished_reason, "max_sim_time");
  EXPECT_DOUBLE_EQ(r.sim_time_s, 1.5);
  EXPECT_DOUBLE_EQ(r.wall_time_s, 0.25);
  EXPECT_EQ(r.series.size(), 3u);  // the recorded two and the final sample
  EXPECT_DOUBLE_EQ(r.series.back().sim_time_s, 1.5);
  ASSERT_EQ(r.sections.size(), recorder.world().sections.size());
  double reachable = 0.0;
  for (const SectionResult& s : r.sections) {
    EXPECT_EQ(s.explored_area_m2, 0.0) << s.name;
    EXPECT_FALSE(s.explored) << s.name;
    reachable += s.reachable_area_m2;
  }
  EXPECT_NEAR(r.reachable_area_m2, reachable, 1e-9);
  EXPECT_NEAR(r.reachable_area_m2, recorder.world().reachableFloorArea_m2(0.02), 0.05);
  EXPECT_EQ(r.explored_fraction, 0.0);
}

// Each sample splits its explored floor by section (coverage vs time per section) and carries
// the explorer's path length.
TEST(MissionRecorder, SamplesSplitTheExploredFloorBySectionAndCarryThePathLength) {
  MissionRecorder recorder = arenaRecorder();
  ExplorerParams p = sceneParams(ExplorationMode::kProposed);
  p.min_information_gain = 0.0;
  Explorer explorer(p);
  explorer.addCloud(Eigen::Isometry3d::Identity(), floorAndWall(kWood), 0.0);
  explorer.update(at(0.5, 0.0), 0.0);
  explorer.update(at(0.5, 0.25), 0.5);
  const MissionSample* s = recorder.record(explorer, 1.0);
  ASSERT_NE(s, nullptr);
  ASSERT_EQ(s->section_explored_m2.size(), recorder.world().sections.size());
  double sum = 0.0;
  for (double a : s->section_explored_m2) sum += a;
  EXPECT_GT(s->explored_area_m2, 0.0);
  EXPECT_NEAR(sum, s->explored_area_m2, 1e-9);
  EXPECT_DOUBLE_EQ(s->path_length_m, 0.25);
  const MissionResult r = recorder.finish(explorer, 1.5, "max_sim_time", 0.1);
  EXPECT_DOUBLE_EQ(r.path_length_m, 0.25);
  for (std::size_t i = 0; i < r.sections.size(); ++i) {
    EXPECT_NEAR(r.series.back().section_explored_m2[i], r.sections[i].explored_area_m2, 1e-9);
  }
}

TEST(MissionRecorder, StartPoseIsTheWorldsRobotStart) {
  const world::WorldDescription world = world::loadWorld("arena_indoor");
  const Eigen::Isometry3d T = MissionRecorder::startPose(world);
  EXPECT_NEAR(T.translation().x(), world.robot_start_position_m.x(), 1e-12);
  EXPECT_NEAR(T.translation().y(), world.robot_start_position_m.y(), 1e-12);
  const Eigen::Vector3d x_axis = T.linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(x_axis.y(), x_axis.x()) * 180.0 / M_PI, world.robot_start_yaw_deg, 1e-9);
}

// "finished": Algorithm 2's condition holds on every apparent obstacle. The baseline predicts
// nothing, so with nothing to explore it is done; a proposed mission that learned the wall
// with every prediction below I_thr is too.
TEST(MissionRecorder, FinishedWhenAlgorithm2sConditionHoldsEverywhere) {
  Explorer baseline(sceneParams(ExplorationMode::kBaseline));
  runScene(baseline);
  EXPECT_EQ(baseline.status().state, ExplorerState::kFinished) << baseline.status().detail;
  EXPECT_EQ(endReason(baseline), "finished") << baseline.status().detail;
  EXPECT_EQ(unresolvedObstacles(baseline).cells, 0u);

  Explorer learned = touchedExplorer(sceneParams(ExplorationMode::kProposed), "finished");
  ASSERT_TRUE(learned.terrain().predictor().learned());
  runScene(learned);
  EXPECT_EQ(learned.status().state, ExplorerState::kFinished) << learned.status().detail;
  EXPECT_EQ(endReason(learned), "finished") << learned.status().detail;
  const UnresolvedObstacles none = unresolvedObstacles(learned);
  EXPECT_EQ(none.cells, 0u);
  EXPECT_TRUE(std::isnan(none.mean_entropy_nat));
}

// "finished_unprobeable": I_thr below every prediction, so every wall cell asks to be probed;
// the robot never gets there (its legs are stuck), each probe goal is blacklisted after the
// progress timeout and, once only tried ones remain, the strategy finishes with them unresolved.
TEST(MissionRecorder, FinishedUnprobeableWhenObstaclesAboveIthrCouldNotBeProbed) {
  ExplorerParams p = sceneParams(ExplorationMode::kProposed);
  p.thresholds.i_thr_nat = -20.0;
  Explorer explorer = touchedExplorer(p, "unprobeable");
  runScene(explorer);
  ASSERT_EQ(explorer.status().state, ExplorerState::kFinished) << explorer.status().detail;
  EXPECT_EQ(explorer.lastDecision().reason, DecisionReason::kFinished);
  EXPECT_EQ(endReason(explorer), "finished_unprobeable") << explorer.status().detail;
  const UnresolvedObstacles left = unresolvedObstacles(explorer);
  EXPECT_GT(left.cells, 0u);
  EXPECT_EQ(left.cells, explorer.lastDecision().unresolved_obstacles);
  EXPECT_GT(left.mean_entropy_nat, -20.0);
  // The recorder's result and report.json carry both.
  MissionRecorder recorder = arenaRecorder();
  const MissionResult r = recorder.finish(explorer, 10.0, endReason(explorer), 1.0);
  EXPECT_EQ(r.unresolved_obstacle_cells, left.cells);
  EXPECT_DOUBLE_EQ(r.unresolved_mean_entropy_nat, left.mean_entropy_nat);
  MissionReportContext context;
  const nlohmann::json report = writtenReport(context, explorer, r, "he_report_unprobeable_test");
  EXPECT_EQ(report["finished_reason"], "finished_unprobeable");
  EXPECT_EQ(report["unresolved_obstacle_cells"], left.cells);
  EXPECT_NEAR(report["unresolved_mean_entropy_nat"].get<double>(), left.mean_entropy_nat, 1e-9);
  EXPECT_EQ(report["mode"], "proposed");
  EXPECT_EQ(report["descriptor"], "ab");
}

// Where the unresolved cells lie: the scene's wall (x in [1.5, 1.6], y in [-1, 1]) is covered by
// a thin wall object on y < 0 and a block on 0 < y < 0.5; the rest of it lies outside every
// object. Each cell goes to the first object whose footprint (grown by one cell) holds it.
TEST(MissionRecorder, UnresolvedCellsAreAttributedToTheObjectsTheyLieOn) {
  ExplorerParams p = sceneParams(ExplorationMode::kProposed);
  p.thresholds.i_thr_nat = -20.0;  // every wall cell stays unresolved
  Explorer explorer = touchedExplorer(p, "attributed");
  runScene(explorer);
  ASSERT_EQ(endReason(explorer), "finished_unprobeable") << explorer.status().detail;

  world::WorldDescription world = world::loadWorld("arena_indoor");
  world.objects.clear();
  world::WorldObject wall;
  wall.name = "thin_wall";
  wall.position_m = {1.55, -0.5, 0.25};
  wall.size_m = {0.12, 1.0, 0.5};  // 0.12 m thin, 1 m long: a wall, left out of `objects`
  world::WorldObject block = wall;
  block.name = "block";
  block.position_m = {1.55, 0.25, 0.25};
  block.size_m = {0.4, 0.5, 0.5};
  world.objects = {wall, block};
  world::Section floor;  // up to y = 0.8: the wall's cells beyond lie outside every section
  floor.name = "floor";
  floor.polygons_m = {{{-1.0, -1.5}, {3.0, -1.5}, {3.0, 0.8}, {-1.0, 0.8}}};
  world.sections = {floor};
  MissionRecorder recorder(world, Eigen::Isometry3d::Identity());
  const MissionResult r = recorder.finish(explorer, 10.0, endReason(explorer), 1.0);
  ASSERT_EQ(r.objects.size(), 1u);
  EXPECT_EQ(r.objects[0].name, "block");

  // By hand: the footprints grown by 0.05 m, the wall's first.
  const auto inside = [](const Eigen::Vector2d& c, double x0, double x1, double y0, double y1) {
    return c.x() >= x0 && c.x() <= x1 && c.y() >= y0 && c.y() <= y1;
  };
  std::size_t on_wall = 0, on_block = 0, elsewhere = 0, outside = 0;
  const TerrainLayers& layers = explorer.terrain().layers();
  for (std::size_t i = 0; i < layers.geometric.size(); ++i) {
    if (!isUnresolvedObstacle(explorer, i)) continue;
    const Eigen::Vector2d c = explorer.terrain().map().cellCenter(layers.geometric.cellAt(i));
    if (inside(c, 1.44, 1.66, -1.05, 0.05)) {
      ++on_wall;
    } else if (inside(c, 1.30, 1.80, -0.05, 0.55)) {
      ++on_block;
    } else {
      ++elsewhere;
      if (c.y() > 0.8) ++outside;
    }
  }
  EXPECT_GT(on_wall, 0u);
  EXPECT_GT(on_block, 0u);
  EXPECT_GT(elsewhere, outside);
  EXPECT_GT(outside, 0u);
  EXPECT_EQ(on_wall + on_block + elsewhere, r.unresolved_obstacle_cells);
  EXPECT_EQ(r.unresolved_on_walls, on_wall);
  EXPECT_EQ(r.objects[0].unresolved_cells, on_block);
  EXPECT_EQ(r.unresolved_elsewhere, elsewhere);
  EXPECT_EQ(r.unresolved_outside_sections, outside);

  MissionReportContext context;
  const nlohmann::json report = writtenReport(context, explorer, r, "he_report_attributed_test");
  EXPECT_EQ(report["unresolved_on_walls"], on_wall);
  EXPECT_EQ(report["unresolved_elsewhere"], elsewhere);
  EXPECT_EQ(report["unresolved_outside_sections"], outside);
  EXPECT_EQ(report["objects"][0]["unresolved_cells"], on_block);
}

// "all_goals_tried": goals the robot gave up on (explore goals without progress) were all that
// was left for finish_when_only_blacklisted_s; in frontier mode, frontiers without progress.
TEST(MissionRecorder, AllGoalsTriedWhenOnlyBlacklistedGoalsRemain) {
  ExplorerParams p = sceneParams(ExplorationMode::kBaseline);
  p.min_information_gain = 10.0;  // the floor's border has unknown cells to see
  Explorer explorer(p);
  runScene(explorer);
  ASSERT_EQ(explorer.status().state, ExplorerState::kFinished) << explorer.status().detail;
  EXPECT_EQ(explorer.lastDecision().reason, DecisionReason::kBlocked);
  EXPECT_EQ(endReason(explorer), "all_goals_tried");

  Explorer frontier(sceneParams(ExplorationMode::kFrontier));
  runScene(frontier);
  ASSERT_EQ(frontier.status().state, ExplorerState::kFinished) << frontier.status().detail;
  EXPECT_EQ(endReason(frontier), "all_goals_tried") << frontier.status().detail;
  EXPECT_EQ(unresolvedObstacles(frontier).cells, 0u);  // nothing predicted: walls
}

TEST(MissionRecorder, EndReasonFollowsTheExplorersState) {
  Explorer explorer;
  EXPECT_EQ(endReason(explorer), "");
  explorer.pause();
  EXPECT_EQ(endReason(explorer), "");  // paused is not over
  explorer.stop();
  EXPECT_EQ(endReason(explorer), "stopped");
}

TEST(MissionRecorder, BadParametersAreNamed) {
  MissionRecorderParams p;
  p.record_period_s = 0.0;
  EXPECT_NE(p.validate().find("record_period_s"), std::string::npos);
  EXPECT_THROW(arenaRecorder(p), std::invalid_argument);
  p = {};
  p.section_explored_fraction = 1.5;
  EXPECT_NE(p.validate().find("section_explored_fraction"), std::string::npos);
}

TEST(MissionReport, ContextNamesTheDriverAndTheMode) {
  MissionRecorder recorder = arenaRecorder();
  const Explorer explorer;
  recorder.record(explorer, 0.0);
  const MissionResult result = recorder.finish(explorer, 1.0, "shutdown", 0.5);
  MissionReportContext context;
  context.world = "arena_indoor";
  context.learning = false;
  context.seed = 9;
  context.driver = "ros";
  const std::string out =
      (std::filesystem::temp_directory_path() / "he_report_context_test").string();
  std::filesystem::remove_all(out);
  const std::vector<std::string> files = writeMissionReport(context, explorer, result, out);
  // No map yet: report.json and the four time-series figures.
  EXPECT_EQ(files.size(), 5u);
  std::ifstream in(out + "/report.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  EXPECT_EQ(report["mode"], "baseline");
  EXPECT_EQ(report["descriptor"], "ab");
  EXPECT_EQ(report["lengthscale"], 1.0);
  EXPECT_EQ(report["unresolved_obstacle_cells"], 0);
  EXPECT_TRUE(report["unresolved_mean_entropy_nat"].is_null());
  EXPECT_EQ(report["driver"], "ros");
  EXPECT_EQ(report["seed"], 9);
  EXPECT_EQ(report["finished_reason"], "shutdown");
  EXPECT_EQ(report["series"].size(), 2u);
  std::filesystem::remove_all(out);
}

TEST(MissionReport, WithoutGroundTruthTheExploredAreaIsTheObservedFloorAndTheRestIsNull) {
  MissionRecorder recorder = MissionRecorder::withoutGroundTruth();
  EXPECT_FALSE(recorder.hasGroundTruth());
  Explorer explorer(sceneParams(ExplorationMode::kProposed));
  explorer.addCloud(Eigen::Isometry3d::Identity(), floorAndWall(kWood), 0.0);
  explorer.update(at(0.5, 0.0), 0.0);
  recorder.record(explorer, 0.0);
  const MissionResult result = recorder.finish(explorer, 2.0, "shutdown", 1.0);
  EXPECT_FALSE(result.ground_truth);
  ASSERT_GT(explorer.terrain().observedAreaM2(), 1.0);
  EXPECT_DOUBLE_EQ(result.explored_area_m2, explorer.terrain().observedAreaM2());
  EXPECT_TRUE(result.sections.empty());
  EXPECT_TRUE(result.objects.empty());
  MissionReportContext context;
  context.world = "replay of run.bag";
  context.driver = "ros";
  const nlohmann::json report =
      writtenReport(context, explorer, result, "he_report_no_ground_truth_test");
  EXPECT_EQ(report["ground_truth"], false);
  EXPECT_EQ(report["world"], "replay of run.bag");
  EXPECT_TRUE(report["explored_fraction"].is_null());
  EXPECT_TRUE(report["reachable_area_m2"].is_null());
  EXPECT_DOUBLE_EQ(report["explored_area_m2"].get<double>(), result.explored_area_m2);
  EXPECT_DOUBLE_EQ(report["observed_area_m2"].get<double>(), explorer.terrain().observedAreaM2());
  EXPECT_DOUBLE_EQ(report["series"].back()["observed_area_m2"].get<double>(),
                   explorer.terrain().observedAreaM2());
  EXPECT_TRUE(report["sections"].empty());
  EXPECT_TRUE(report["objects"].empty());

  // With a world the same flag says so.
  MissionRecorder arena = arenaRecorder();
  EXPECT_TRUE(arena.hasGroundTruth());
  EXPECT_TRUE(arena.finish(explorer, 2.0, "shutdown", 1.0).ground_truth);
}

}  // namespace
}  // namespace haptic_exploration::evaluation
