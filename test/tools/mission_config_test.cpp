// loadMissionConfig: the mission tool reads the nodes' config files as the nodes do.
#include "common/mission_config.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "haptic_exploration/common/yaml_config.hpp"

namespace haptic_exploration::tools {
namespace {

namespace fs = std::filesystem;

// A fresh directory per test and process (several checkouts may run their tests at once).
class ConfigDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("he_config_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  std::string dir() const { return dir_.string(); }
  std::string errorOf(const std::string& path) {
    try {
      loadMissionConfig(path);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return {};
  }
  fs::path dir_;
};

TEST_F(ConfigDir, ThePackageConfigIsTheSimulatedMission) {
  std::vector<std::string> warnings;
  const MissionConfig c =
      loadMissionConfig(defaultConfigPath(), [&](const std::string& w) { warnings.push_back(w); });
  EXPECT_EQ(warnings, std::vector<std::string>{});
  // The office light of config/hexapod_sim.yaml, the one value of both drivers.
  EXPECT_EQ(c.camera.ambient, 0.85);
  EXPECT_EQ(c.camera.diffuse, 0.15);
  // The information gain's camera is the robot description's (config/robot.yaml): 0.25 m.
  EXPECT_DOUBLE_EQ(c.explorer.terrain.information_gain.camera_height_m, 0.25);
  EXPECT_EQ(c.explorer.terrain.information_gain.camera_height_m,
            c.simulator.robot.cameraHeightAboveFloor());
  EXPECT_EQ(c.explorer.thresholds.f_trav_N, 2.0);
}

TEST_F(ConfigDir, TheRobotDescriptionMovesTheSimulatedCameraAndTheLineOfSight) {
  write("robot.yaml", "base_height_m: 0.2\ncamera_mount:\n  z_m: 0.3\n");
  const MissionConfig c = loadMissionConfig(dir());
  EXPECT_DOUBLE_EQ(c.simulator.robot.base_height_m, 0.2);
  EXPECT_DOUBLE_EQ(c.simulator.robot.camera_mount.z_m, 0.3);
  EXPECT_DOUBLE_EQ(c.explorer.terrain.information_gain.camera_height_m, 0.5);
}

TEST_F(ConfigDir, ABadMountNamesFileAndKey) {
  write("robot.yaml", "camera_mount:\n  pitch_rad: 4.0\n");
  try {
    loadMissionConfig(dir());
    FAIL() << "a pitch beyond pi was accepted";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("robot.yaml"), std::string::npos) << m;
    EXPECT_NE(m.find("camera_mount/pitch_rad"), std::string::npos) << m;
  }
}

TEST_F(ConfigDir, ValuesComeFromTheFilesAndTheThresholdsReachEveryComponent) {
  write("hexapod_sim.yaml",
        "map_frame: map\n"  // the node's own key: not the tool's business
        "sim:\n  max_speed_mps: 0.2\ncamera:\n  ambient: 0.6\n  diffuse: 0.4\n");
  write("mission_thresholds.yaml", "t_trav_m: 0.1\nf_trav_N: 3.0\ni_thr_nat: 0.3\n");
  write("explorer.yaml", "tile_size: 8\nexplorer:\n  strategy:\n    cluster_radius_m: 0.8\n");
  const MissionConfig c = loadMissionConfig(dir());
  EXPECT_EQ(c.simulator.max_speed_mps, 0.2);
  EXPECT_EQ(c.camera.ambient, 0.6);
  EXPECT_EQ(c.explorer.strategy.cluster_radius_m, 0.8);
  EXPECT_EQ(c.explorer.thresholds.t_trav_m, 0.1);
  const ExplorerParams used = withThresholds(c.explorer, c.explorer.thresholds);
  EXPECT_EQ(used.reflexes.traversable_force_N, 3.0);
  EXPECT_EQ(used.terrain.haptic.traversable_force_N, 3.0);
  EXPECT_EQ(used.strategy.prediction_entropy_threshold_nat, 0.3);
}

TEST_F(ConfigDir, TheExplorersReconfigureKeysAreHonoured) {
  write("mission_thresholds.yaml", "f_trav_N: 3.0\n");
  write("explorer.yaml", "f_trav_N: 2.5\n");
  EXPECT_EQ(loadMissionConfig(dir()).explorer.thresholds.f_trav_N, 2.5);
}

TEST_F(ConfigDir, OneFileHoldsTheFilesUnderTheirNames) {
  const std::string path = write("mission.yaml",
                                 "hexapod_sim:\n  camera:\n    ambient: 0.5\n"
                                 "mission_thresholds:\n  t_trav_m: 0.2\n"
                                 "explorer:\n  explorer:\n    replan_period_s: 2.0\n");
  const MissionConfig c = loadMissionConfig(path);
  EXPECT_EQ(c.camera.ambient, 0.5);
  EXPECT_EQ(c.explorer.thresholds.t_trav_m, 0.2);
  EXPECT_EQ(c.explorer.replan_period_s, 2.0);
}

TEST_F(ConfigDir, AnInvalidValueNamesTheFileAndTheKeyPath) {
  write("explorer.yaml", "explorer:\n  strategy:\n    cluster_radius_m: far\n");
  EXPECT_EQ(errorOf(dir()), dir() +
                                "/explorer.yaml: explorer/strategy/cluster_radius_m: "
                                "expected a number, got 'far'");
  write("explorer.yaml", "explorer:\n  replan_period_s: -1\n");
  EXPECT_NE(errorOf(dir()).find("explorer.yaml: explorer: replan_period_s"), std::string::npos)
      << errorOf(dir());
  write("explorer.yaml", "");
  write("hexapod_sim.yaml", "camera:\n  rate_Hz: .inf\n");
  EXPECT_EQ(errorOf(dir()),
            dir() + "/hexapod_sim.yaml: camera/rate_Hz: expected a finite number, got '.inf'");
  write("hexapod_sim.yaml", "");
  write("mission_thresholds.yaml", "f_trav_N: 0\n");
  EXPECT_NE(errorOf(dir()).find("mission_thresholds.yaml: f_trav_N: f_trav_N must be"),
            std::string::npos)
      << errorOf(dir());
  EXPECT_NE(errorOf(dir() + "/none").find("cannot open"), std::string::npos);
  fs::remove_all(dir_);
  fs::create_directories(dir_);
  EXPECT_NE(errorOf(dir()).find("holds none of"), std::string::npos);
}

TEST_F(ConfigDir, UnknownKeysAreWarnedAboutByName) {
  write("hexapod_sim.yaml", "sim:\n  max_speed: 0.2\n");
  write("explorer.yaml", "explorer:\n  thresholds:\n    f_trav_N: 3.0\n");
  std::vector<std::string> warnings;
  loadMissionConfig(dir(), [&](const std::string& w) { warnings.push_back(w); });
  // explorer/thresholds is no key of explorer.yaml: the thresholds have their own file.
  EXPECT_EQ(warnings, (std::vector<std::string>{
                          dir() + "/hexapod_sim.yaml: sim/max_speed: unknown key, ignored",
                          dir() + "/explorer.yaml: explorer/thresholds/f_trav_N: unknown key, "
                                  "ignored"}));
}

TEST_F(ConfigDir, TheHapticFusersCalibrationIsTheMissionsAndItsOtherKeysAreTheNodes) {
  // The package's haptic_fuser.yaml keeps Table 4.
  EXPECT_EQ(loadMissionConfig(defaultConfigPath()).calibration, BumperCalibrationParams{});
  std::vector<std::string> warnings;
  write("haptic_fuser.yaml",
        "calibration_kind: polynomial\ncalibration_torques_Nm: [0, 0.5, 1, 1.5, 2]\n"
        "calibration_forces_N: [0, 3, 6, 9, 12]\nmap_frame: odom\ntile_size: 8\n");
  const MissionConfig c =
      loadMissionConfig(dir(), [&](const std::string& w) { warnings.push_back(w); });
  EXPECT_EQ(warnings, std::vector<std::string>{});  // map_frame, tile_size: the node's
  EXPECT_EQ(c.calibration.kind, "polynomial");
  EXPECT_EQ(c.calibration.torques_Nm, (std::vector<double>{0, 0.5, 1, 1.5, 2}));
  EXPECT_NEAR(c.calibration.build().force(1.25), 7.5, 1e-9);  // the cubic of a line
}

TEST_F(ConfigDir, ABadCalibrationNamesTheFileAndTheKey) {
  write("haptic_fuser.yaml", "calibration_kind: cubic\n");
  const std::string kind = errorOf(dir());
  EXPECT_NE(kind.find("haptic_fuser.yaml"), std::string::npos) << kind;
  EXPECT_NE(kind.find("calibration_kind"), std::string::npos) << kind;
  EXPECT_NE(kind.find("cubic"), std::string::npos) << kind;
  write("haptic_fuser.yaml",
        "calibration_torques_Nm: [0, 0.5, 0.4]\ncalibration_forces_N: [0, 1, 2]\n");
  const std::string table = errorOf(dir());
  EXPECT_NE(table.find("haptic_fuser.yaml"), std::string::npos) << table;
  EXPECT_NE(table.find("increasing"), std::string::npos) << table;
  MissionConfig c;
  EXPECT_THROW(sim::overlayMissionConfig((dir_ / "missing.yaml").string(), c), ConfigError);
}

TEST_F(ConfigDir, AnOverlayReplacesWhatItSetsAndKeepsTheRest) {
  MissionConfig c = loadMissionConfig(defaultConfigPath());
  const double cluster_radius = c.explorer.strategy.cluster_radius_m;
  const std::string path =
      write("over.yaml",
            "haptic_fuser:\n  calibration_kind: polynomial\n"
            "  calibration_torques_Nm: [0, 1, 2, 3]\n  calibration_forces_N: [0, 6, 12, 18]\n"
            "explorer:\n  explorer:\n    terrain:\n      max_training_force_N: 18.0\n");
  sim::overlayMissionConfig(path, c);
  EXPECT_EQ(c.calibration.kind, "polynomial");
  EXPECT_EQ(c.explorer.terrain.max_training_force_N, 18.0);
  EXPECT_EQ(c.explorer.strategy.cluster_radius_m, cluster_radius);  // not in the file
  EXPECT_EQ(c.explorer.thresholds.f_trav_N, 2.0);
}

TEST_F(ConfigDir, TheOutdoorCalibrationFileIsACubicOverTheServosRange) {
  MissionConfig outdoor = loadMissionConfig(defaultConfigPath());
  sim::overlayMissionConfig(defaultConfigPath() + "/calibration/outdoor_terrains.yaml", outdoor);
  const BumperCalibrationParams& p = outdoor.calibration;
  EXPECT_EQ(p.kind, "polynomial");
  const BumperCalibration c = p.build();
  // The GP's clamp is the largest force the cubic calibrates (its last pair).
  EXPECT_NEAR(outdoor.explorer.terrain.max_training_force_N, p.forces_N.back(), 0.005);
  EXPECT_EQ(c.maxTorqueNm(), 3.0);  // the servo's torque limit (config/hexapod_sim.yaml)
  // Where the sim and Table 4 agree (up to 0.51 N m) both read alike within 0.05 N.
  const BumperCalibration table4 = BumperCalibration::table4();
  for (double t : {0.17, 0.34, 0.51}) EXPECT_NEAR(c.force(t), table4.force(t), 0.05) << t;
  // Beyond it the cubic stays the bumper's force; Table 4 heads for its 1e5 N limit row.
  EXPECT_NEAR(c.force(2.26), 13.76, 0.1);
  EXPECT_GT(table4.force(2.26), 1000.0);
}

}  // namespace
}  // namespace haptic_exploration::tools
