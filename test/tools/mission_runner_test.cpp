#include "common/mission_runner.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace haptic_exploration::tools {
namespace {

MissionParams shortMission(double seconds, std::uint32_t seed = 3) {
  MissionParams p = missionParams(loadMissionConfig(defaultConfigPath()));
  p.world = "arena_indoor";
  p.seed = seed;
  p.max_sim_time_s = seconds;
  return p;
}

TEST(MissionRunner, AShortMissionMapsTheStartRoomAndWritesTheReport) {
  MissionRunner runner(shortMission(30.0));
  const evaluation::MissionResult result = runner.run();
  EXPECT_EQ(result.finished_reason, "max_sim_time");
  EXPECT_NEAR(result.sim_time_s, 30.0, 0.2);
  EXPECT_GT(result.camera_frames, 140u);     // 5 Hz
  EXPECT_GT(result.bumper_readings, 8900u);  // 300 Hz
  EXPECT_GT(result.explored_area_m2,
            3.0);  // the office is ~12 m^2; the first look-around sees much
  EXPECT_LE(result.explored_fraction, 1.0);
  ASSERT_EQ(result.sections.size(), 3u);
  EXPECT_GT(result.sections[0].explored_area_m2, result.sections[2].explored_area_m2);
  EXPECT_FALSE(result.series.empty());

  // The report's per-object view covers the boxes and curtains, not the walls.
  const auto named = [&](const std::string& name) {
    return std::any_of(result.objects.begin(), result.objects.end(),
                       [&](const evaluation::ObjectResult& o) { return o.name == name; });
  };
  EXPECT_TRUE(named("room_box_1"));
  EXPECT_TRUE(named("curtain_room_exit"));
  EXPECT_FALSE(named("room_wall_west"));
  EXPECT_FALSE(named("divider_north"));
  // Exploration is bounded by what the robot can see and reach, not by the sections.
  EXPECT_EQ(runner.explorer().params().max_explore_distance_m, 0.0);

  // Per process: several checkouts may run their tests at once.
  const std::string out =
      (std::filesystem::temp_directory_path() / ("he_mission_test_" + std::to_string(::getpid())))
          .string();
  std::filesystem::remove_all(out);
  const std::vector<std::string> files = writeMissionReport(runner, result, out);
  EXPECT_GE(files.size(), 10u);
  for (const std::string& f : files) EXPECT_GT(std::filesystem::file_size(f), 100u) << f;
  std::ifstream in(out + "/report.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  for (const char* key :
       {"explored_fraction", "explored_area_m2", "reachable_area_m2", "sections_explored",
        "haptic_samples", "sim_time_s", "wall_time_s", "finished_reason", "finished_detail",
        "objects", "unresolved_obstacle_cells", "unresolved_mean_entropy_nat", "descriptor"}) {
    EXPECT_TRUE(report.contains(key)) << key;
  }
  EXPECT_EQ(report["mode"], "proposed");
  EXPECT_EQ(report["driver"], "mission_tool");
  std::filesystem::remove_all(out);
}

// The explore_lite peer: frontier goals, apparent obstacles as walls (nothing touched, nothing
// learned).
TEST(MissionRunner, AFrontierMissionExploresWithoutTouchingOrLearning) {
  MissionParams p = shortMission(30.0);
  p.mode = ExplorationMode::kFrontier;
  MissionRunner runner(p);
  const evaluation::MissionResult result = runner.run();
  EXPECT_EQ(result.finished_reason, "max_sim_time");
  EXPECT_GT(result.explored_area_m2, 3.0);
  EXPECT_EQ(result.haptic_samples, 0u);
  EXPECT_EQ(result.haptic_cells, 0u);
  EXPECT_EQ(result.unresolved_obstacle_cells, 0u);
  EXPECT_EQ(runner.explorer().terrain().predictor().trainingSize(), 0u);
  EXPECT_FALSE(runner.explorer().params().terrain.learning_enabled);
  EXPECT_EQ(effectiveMode(runner.explorer().params()), ExplorationMode::kFrontier);
  EXPECT_NE(runner.explorer().lastDecision().detail.find("frontier"), std::string::npos)
      << runner.explorer().lastDecision().detail;
}

TEST(MissionRunner, SameSeedSameMission) {
  MissionRunner a(shortMission(12.0, 7));
  MissionRunner b(shortMission(12.0, 7));
  const evaluation::MissionResult ra = a.run();
  const evaluation::MissionResult rb = b.run();
  EXPECT_EQ(ra.explored_area_m2, rb.explored_area_m2);
  EXPECT_EQ(ra.bumper_readings, rb.bumper_readings);
  EXPECT_EQ(a.simulator().T_world_base().matrix(), b.simulator().T_world_base().matrix());
  EXPECT_EQ(a.explorer().terrain().map().observedCells(),
            b.explorer().terrain().map().observedCells());
}

TEST(MissionRunner, BadInputsAreNamed) {
  MissionParams p = shortMission(10.0);
  p.world = "no_such_world";
  try {
    MissionRunner runner(p);
    FAIL() << "expected an error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_world"), std::string::npos) << e.what();
  }
  p = shortMission(10.0);
  p.control_period_s = 0.0;
  EXPECT_NE(p.validate().find("control_period_s"), std::string::npos);
  EXPECT_THROW(MissionRunner{p}, std::invalid_argument);
}

}  // namespace
}  // namespace haptic_exploration::tools
