#pragma once
// The settings a mission takes from the package's config/ (the nodes' YAML files), read the way
// the ROS nodes read them, so haptic_exploration_mission and escape_mission.launch run the same
// simulator, camera, robot and explorer:
//   robot.yaml               the robot description (mounts; the nodes' ~robot): the
//                            simulator's robot and the information gain's camera height
//   hexapod_sim.yaml         sim: (the simulated robot), camera: (the simulated D435)
//   explorer.yaml            explorer: (ExplorerParams without its thresholds and camera height)
//   mission_thresholds.yaml  t_trav_m, f_trav_N, i_thr_nat (the nodes' ~thresholds)
//   haptic_fuser.yaml        calibration_kind, calibration_torques_Nm, calibration_forces_N: the
//                            bumper calibration the haptic_fuser node turns torques into forces by
// The other keys of those files configure the nodes alone (frames, topics, rates) and are left
// to them.

#include <functional>
#include <string>

#include "haptic_exploration/exploration/explorer.hpp"
#include "haptic_exploration/haptic/bumper_calibration_params.hpp"
#include "haptic_exploration/sim/rgbd_camera.hpp"
#include "haptic_exploration/sim/simulator.hpp"

namespace haptic_exploration::sim {

struct MissionConfig {
  sim::SimulatorParams simulator{};
  sim::RgbdCameraParams camera{};
  ExplorerParams explorer{};
  BumperCalibrationParams calibration{};  ///< Table 4 unless haptic_fuser.yaml sets another
};

/// Reads `path`: a directory holding (some of) the files above, or one YAML file with their
/// contents under `robot:`, `hexapod_sim:`, `explorer:`, `mission_thresholds:` and
/// `haptic_fuser:`. What is
/// not set keeps the structs' defaults. The explorer's dynamic_reconfigure keys at the top of
/// explorer.yaml (t_trav_m, f_trav_N, i_thr_nat) override the thresholds, as the node honours
/// them. `warn` gets "<file>: <key>: unknown key, ignored" for each key below sim:, camera:,
/// explorer: or in mission_thresholds.yaml that no field list knows (haptic_fuser.yaml's other
/// keys configure the node alone and are not looked at).
/// @throw ConfigError "<file>: <key/path>: <problem>" for a value that does not fit its field or
///        fails validate(), a file that cannot be read, or a directory without any of the files.
MissionConfig loadMissionConfig(const std::string& path,
                                const std::function<void(const std::string&)>& warn = {});

/// Reads a file of the one-file form above on top of `config`: what the file sets replaces
/// config's values, the rest stays (e.g. config/calibration/outdoor_terrains.yaml, an
/// experiment's bumper calibration for haptic_fuser: and its training-force clamp for explorer:,
/// which `rosparam load` puts into those nodes). Unknown keys go to `warn` as above.
/// @throw ConfigError as loadMissionConfig; `config` may then be partly updated.
void overlayMissionConfig(const std::string& file, MissionConfig& config,
                          const std::function<void(const std::string&)>& warn = {});

}  // namespace haptic_exploration::sim
