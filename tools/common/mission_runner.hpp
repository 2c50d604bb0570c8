#pragma once
// The whole escape mission in one process (no roscore): the Bullet simulator stands in for the
// robot, the simulated D435 feeds the map, the servo torque goes through the bumper calibration,
// and the Explorer decides. Deterministic for a seed. Used by haptic_exploration_mission and by
// the tests that run a short mission.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/mission_config.hpp"
#include "haptic_exploration/evaluation/mission_recorder.hpp"
#include "haptic_exploration/exploration/explorer.hpp"
#include "haptic_exploration/haptic/bumper_calibration.hpp"
#include "haptic_exploration/map/depth_edge_filter.hpp"
#include "haptic_exploration/sim/rgbd_camera.hpp"
#include "haptic_exploration/sim/simulator.hpp"
#include "haptic_exploration/world/world_description.hpp"

namespace haptic_exploration::tools {

struct MissionParams {
  std::string world = "arena_indoor";  ///< world name or YAML path (world::loadWorld)
  /// proposed (Algorithm 2 with learning), baseline (the paper's) or frontier (explore_lite's);
  /// overrides explorer.mode and explorer.terrain.learning_enabled.
  ExplorationMode mode = ExplorationMode::kProposed;
  std::uint32_t seed = 1;
  double max_sim_time_s = 1800.0;
  double control_period_s = 0.1;  ///< locomotion at 10 Hz (Table 2)
  double record_period_s = 1.0;   ///< time series resolution of the report
  /// A section counts as explored when this fraction of its reachable floor was observed.
  double section_explored_fraction = 0.5;
  /// Simulator (and robot), camera and explorer: the config's (missionParams()), so a mission
  /// is the one escape_mission.launch runs from the same config/.
  sim::SimulatorParams simulator{};
  sim::RgbdCameraParams camera{};
  ExplorerParams explorer{};
  /// How the servo torque becomes a force: the config's (haptic_fuser.yaml), Table 4 by default.
  BumperCalibrationParams calibration{};
  std::string validate() const;
};

/// A mission with the simulator, camera and explorer of `config` and the other fields' defaults.
MissionParams missionParams(const MissionConfig& config);

class MissionRunner {
 public:
  /// Loads the world and builds simulator, camera and explorer.
  /// @throw std::invalid_argument / std::runtime_error naming what is wrong.
  explicit MissionRunner(MissionParams params);
  ~MissionRunner();

  /// Runs until the explorer finishes or max_sim_time_s; `progress` (if set) is called every
  /// `progress_period_s` of sim time with the latest sample.
  evaluation::MissionResult run(
      const std::function<void(const evaluation::MissionSample&)>& progress = {},
      double progress_period_s = 30.0);

  const Explorer& explorer() const { return *explorer_; }
  const sim::Simulator& simulator() const { return *simulator_; }
  const world::WorldDescription& world() const { return world_; }
  const MissionParams& params() const { return params_; }

 private:
  MissionParams params_;
  world::WorldDescription world_;
  std::unique_ptr<sim::Simulator> simulator_;
  sim::RgbdCamera camera_;
  /// The robot's side of the camera, as camera_input's depth path: the map's depth edges out.
  DepthEdgeFilter depth_edges_;
  std::unique_ptr<Explorer> explorer_;
  BumperCalibration calibration_;
  std::unique_ptr<evaluation::MissionRecorder> recorder_;
};

/// Writes report.json and the PNG figures of a finished mission into `out_dir`; returns the
/// files written. @throw std::runtime_error naming a file that cannot be written.
std::vector<std::string> writeMissionReport(const MissionRunner& runner,
                                            const evaluation::MissionResult& result,
                                            const std::string& out_dir);

}  // namespace haptic_exploration::tools
