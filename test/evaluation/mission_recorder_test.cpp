#include "haptic_exploration/evaluation/mission_recorder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "haptic_exploration/evaluation/mission_report.hpp"
#include "haptic_exploration/world/world_loader.hpp"

namespace haptic_exploration::evaluation {
namespace {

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

TEST(MissionRecorder, StartPoseIsTheWorldsRobotStart) {
  const world::WorldDescription world = world::loadWorld("arena_indoor");
  const Eigen::Isometry3d T = MissionRecorder::startPose(world);
  EXPECT_NEAR(T.translation().x(), world.robot_start_position_m.x(), 1e-12);
  EXPECT_NEAR(T.translation().y(), world.robot_start_position_m.y(), 1e-12);
  const Eigen::Vector3d x_axis = T.linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(x_axis.y(), x_axis.x()) * 180.0 / M_PI, world.robot_start_yaw_deg, 1e-9);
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
  EXPECT_EQ(report["driver"], "ros");
  EXPECT_EQ(report["seed"], 9);
  EXPECT_EQ(report["finished_reason"], "shutdown");
  EXPECT_EQ(report["series"].size(), 2u);
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace haptic_exploration::evaluation
