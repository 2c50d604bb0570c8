#pragma once
// The settings of each node: the core's config structs plus the node's own (frames, rates),
// with their field lists, i.e. every YAML key of config/<node>.yaml. Kept out of the nodelet
// sources so the config test can load each config file onto them.
//
// The mission thresholds (t_trav, F_trav, I_thr) are one file, config/mission_thresholds.yaml,
// loaded into ~thresholds of every node that uses one; a node hands them to its components
// (handOver()), whose own keys for them do not exist. handOver() copies such node-level
// values into the components they configure; the loader calls it before validate().
//
// The robot description (frames, camera and bumper mounts) is one file too, config/robot.yaml,
// loaded into ~robot of every node that needs a robot frame; no node has its own key for one.

#include <cmath>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "haptic_exploration/common/field_list.hpp"
#include "haptic_exploration/exploration/explorer.hpp"
#include "haptic_exploration/exploration/mission_thresholds.hpp"
#include "haptic_exploration/haptic/bumper_calibration_params.hpp"
#include "haptic_exploration/robot/robot_description.hpp"
#include "haptic_exploration/sim/rgbd_camera.hpp"
#include "haptic_exploration/sim/simulator.hpp"
#include "sensor_diagnostics.hpp"

namespace haptic_exploration::nodes {

/// "<sub-struct>/<message>" of the first non-empty validate() message, or empty.
inline std::string firstError(std::initializer_list<std::pair<const char*, std::string>> results) {
  for (const auto& [name, message] : results) {
    if (!message.empty()) return std::string(name) + "/" + message;
  }
  return {};
}

inline bool validCameraInput(const std::string& mode) { return mode == "cloud" || mode == "depth"; }

// ---- hexapod_sim -------------------------------------------------------------------------------

/// Everything the node is configured with; the structs' defaults are the only defaults.
struct HexapodSimSettings {
  std::string world = "arena_indoor";  ///< worlds/<name>.yaml or a path
  sim::SimulatorParams sim;
  sim::RgbdCameraParams camera;
  double cmd_vel_timeout_s = 0.5;  ///< stop when no cmd_vel came for this long (sim time)
  double max_sim_time_s = 0.0;     ///< > 0: shut ROS down at this sim time (ends the launch)
  double step_s = 0.005;           ///< sim time advanced between two publications (odom rate)
  RobotDescription robot;          ///< ~robot (config/robot.yaml): the mounts the simulator builds
  std::string odom_frame = "odom";
  /// The camera driver's optical frame (realsense2_camera's colour optical frame; the sim
  /// publishes camera_link -> it, as the driver does).
  std::string optical_frame = "camera_color_optical_frame";
  /// Lockstep (as Gazebo's): sim time runs at most max_lead_s ahead of the stamp of the last
  /// message on this topic (a MissionStatus, stamped with the consumer's ROS time), so a fast
  /// simulation never outruns the stack's control loop. Empty: free-running.
  std::string lockstep_topic = "explorer/status";
  /// Two control periods of the explorer (10 Hz): the simulator computes the next period while
  /// the stack works on this one. With one period the two take turns (each waits for the
  /// other's tick). A command reaches the simulated robot at most this much sim time after the
  /// tick that computed it.
  double max_lead_s = 0.2;
  /// Wall time to wait for the lockstep topic before running free (consumer absent or dead).
  double lockstep_timeout_s = 5.0;
  std::string validate() const {
    if (!(max_lead_s > 0.0)) return "max_lead_s must be > 0";
    if (!(lockstep_timeout_s > 0.0)) return "lockstep_timeout_s must be > 0";
    if (!(cmd_vel_timeout_s > 0.0)) return "cmd_vel_timeout_s must be > 0";
    if (!(max_sim_time_s >= 0.0)) return "max_sim_time_s must be >= 0";
    if (!(step_s > 0.0)) return "step_s must be > 0";
    if (odom_frame.empty() || optical_frame.empty())
      return "odom_frame and optical_frame must be set";
    return firstError({{"sim", sim.validate()}, {"camera", camera.validate()}});
  }
  void handOver() { sim.robot = robot; }
};

template <class V>
void visitFields(V& v, HexapodSimSettings& c) {
  v("world", c.world);
  v("cmd_vel_timeout_s", c.cmd_vel_timeout_s);
  v("max_sim_time_s", c.max_sim_time_s);
  v("step_s", c.step_s);
  v("odom_frame", c.odom_frame);
  v("optical_frame", c.optical_frame);
  v("lockstep_topic", c.lockstep_topic);
  v("max_lead_s", c.max_lead_s);
  v("lockstep_timeout_s", c.lockstep_timeout_s);
  visitNamespace(v, "robot", c.robot);
  visitNamespace(v, "sim", c.sim);
  visitNamespace(v, "camera", c.camera);
}

// ---- elevation_mapper --------------------------------------------------------------------------

struct ElevationMapperSettings {
  ElevationMapParams map;
  GeometricTraversabilityParams traversability;
  std::string map_frame = "map";
  MissionThresholds thresholds;  ///< t_trav for the map, F_trav for the displayed traversability
  int tile_size = 16;            ///< cells per tile side (16 x 16 x 5 cm = 0.8 m)
  double update_rate_Hz = 2.0;   ///< changed tiles out (Table 2: mapping at 2 Hz)
  double view_rate_Hz = 1.0;     ///< ~map_cloud and ~traversability out
  double full_update_period_s = 0.0;  ///< > 0: a full update this often (else on connect only)
  int cloud_queue_size = 5;           ///< clouds waiting for their transform
  /// cloud (realsense's PointCloud2) | depth (aligned depth + colour + camera_info), see
  /// camera_input.hpp; a launch argument (stack.launch camera_input:=).
  std::string camera_input = "cloud";
  DiagnosticsSettings diagnostics;  ///< the camera's rate and stamp age in /diagnostics
  std::string validate() const {
    if (tile_size < 1 || tile_size > 256) return "tile_size must be in [1, 256]";
    if (!validCameraInput(camera_input)) return "camera_input must be cloud or depth";
    if (!(update_rate_Hz > 0.0)) return "update_rate_Hz must be > 0";
    if (!(view_rate_Hz > 0.0)) return "view_rate_Hz must be > 0";
    if (!(full_update_period_s >= 0.0)) return "full_update_period_s must be >= 0";
    if (cloud_queue_size < 1) return "cloud_queue_size must be >= 1";
    return firstError({{"thresholds", thresholds.validate()},
                       {"diagnostics", diagnostics.validate()},
                       {"map", map.validate()},
                       {"traversability", traversability.validate()}});
  }
  void handOver() { traversability.max_step_height_m = thresholds.t_trav_m; }
};

template <class V>
void visitFields(V& v, ElevationMapperSettings& c) {
  v("map_frame", c.map_frame);
  v("tile_size", c.tile_size);
  v("update_rate_Hz", c.update_rate_Hz);
  v("view_rate_Hz", c.view_rate_Hz);
  v("full_update_period_s", c.full_update_period_s);
  v("cloud_queue_size", c.cloud_queue_size);
  v("camera_input", c.camera_input);
  visitNamespace(v, "thresholds", c.thresholds);
  visitNamespace(v, "diagnostics", c.diagnostics);
  visitNamespace(v, "map", c.map);
  SkippingVisitor<V> without_thresholds(v, {"traversability/max_step_height_m"});
  visitNamespace(without_thresholds, "traversability", c.traversability);
}

// ---- haptic_fuser ------------------------------------------------------------------------------

struct HapticFuserSettings {
  MissionThresholds thresholds;  ///< F_trav for the haptic cells
  HapticMapParams haptic;
  /// calibration_kind, calibration_torques_Nm, calibration_forces_N: Table 4 by default.
  BumperCalibrationParams calibration;
  /// Readings below this force touch nothing and are not fused [N] (servo noise ~0.03 N).
  double min_contact_force_N = 0.3;
  std::string map_frame = "map";
  /// ~robot (config/robot.yaml): bumper_frame (where a reading is fused) and bumper_joint (its
  /// name in /bumper/joint_states).
  RobotDescription robot;
  int tile_size = 16;
  double update_rate_Hz = 2.0;
  double full_update_period_s = 0.0;  ///< > 0: a full update this often (else on connect only)
  double bumper_timeout_s = 1.0;      ///< warn when no reading came for this long
  DiagnosticsSettings diagnostics;    ///< the joint states' rate and stamp age in /diagnostics
  std::string validate() const {
    if (const std::string error = calibration.validate(); !error.empty()) return error;
    if (!(min_contact_force_N >= 0.0)) return "min_contact_force_N must be >= 0";
    if (tile_size < 1 || tile_size > 256) return "tile_size must be in [1, 256]";
    if (!(update_rate_Hz > 0.0)) return "update_rate_Hz must be > 0";
    if (!(full_update_period_s >= 0.0)) return "full_update_period_s must be >= 0";
    if (!(bumper_timeout_s > 0.0)) return "bumper_timeout_s must be > 0";
    return firstError({{"thresholds", thresholds.validate()},
                       {"robot", robot.validate()},
                       {"diagnostics", diagnostics.validate()},
                       {"haptic", haptic.validate()}});
  }
  void handOver() { haptic.traversable_force_N = thresholds.f_trav_N; }
};

template <class V>
void visitFields(V& v, HapticFuserSettings& c) {
  visitFields(v, c.calibration);
  v("min_contact_force_N", c.min_contact_force_N);
  v("map_frame", c.map_frame);
  v("tile_size", c.tile_size);
  v("update_rate_Hz", c.update_rate_Hz);
  v("full_update_period_s", c.full_update_period_s);
  v("bumper_timeout_s", c.bumper_timeout_s);
  visitNamespace(v, "thresholds", c.thresholds);
  visitNamespace(v, "robot", c.robot);
  visitNamespace(v, "diagnostics", c.diagnostics);
  SkippingVisitor<V> without_thresholds(v, {"haptic/traversable_force_N"});
  visitNamespace(without_thresholds, "haptic", c.haptic);
}

// ---- force_learner -----------------------------------------------------------------------------

struct ForceLearnerSettings {
  MissionThresholds thresholds;  ///< F_trav and I_thr of the predictions
  ForcePredictorParams predictor;
  HistogramDescriptorParams histogram;  ///< A^hist disc (descriptor: hist)
  /// Training-force clamp [N], as the explorer's terrain.max_training_force_N (TrainingSet).
  /// Apparent obstacles rising less than thresholds.t_trav_m / 2 are depressions, never learned.
  double max_training_force_N = kDefaultMaxTrainingForceN;
  std::string map_frame = "map";
  int tile_size = 16;
  double update_rate_Hz = 1.0;        ///< predictions out (paper: GP relearnt at 0.03 Hz)
  double full_update_period_s = 0.0;  ///< > 0: a full update this often (else on connect only)
  std::string validate() const {
    if (tile_size < 1 || tile_size > 256) return "tile_size must be in [1, 256]";
    if (!(update_rate_Hz > 0.0)) return "update_rate_Hz must be > 0";
    if (!(full_update_period_s >= 0.0)) return "full_update_period_s must be >= 0";
    if (!(max_training_force_N > thresholds.f_trav_N) || !std::isfinite(max_training_force_N)) {
      return "max_training_force_N must be finite and above thresholds/f_trav_N";
    }
    return firstError({{"thresholds", thresholds.validate()},
                       {"predictor", predictor.validate()},
                       {"histogram", histogram.validate()}});
  }
  void handOver() {
    predictor.traversable_force_N = thresholds.f_trav_N;
    predictor.entropy_threshold_nat = thresholds.i_thr_nat;
  }
};

template <class V>
void visitFields(V& v, ForceLearnerSettings& c) {
  v("map_frame", c.map_frame);
  v("tile_size", c.tile_size);
  v("update_rate_Hz", c.update_rate_Hz);
  v("full_update_period_s", c.full_update_period_s);
  v("max_training_force_N", c.max_training_force_N);
  visitNamespace(v, "thresholds", c.thresholds);
  SkippingVisitor<V> without_thresholds(
      v, {"predictor/traversable_force_N", "predictor/entropy_threshold_nat"});
  visitNamespace(without_thresholds, "predictor", c.predictor);
  visitNamespace(v, "histogram", c.histogram);
}

// ---- explorer ----------------------------------------------------------------------------------

struct ExplorerSettings {
  ExplorerParams explorer;
  std::string map_frame = "map";
  /// ~robot (config/robot.yaml): base_frame, and the camera height of the information gain's
  /// line of sight until tf gives the camera's mount.
  RobotDescription robot;
  double control_rate_Hz = 10.0;      ///< update() and cmd_vel rate (ROS time)
  double map_rate_Hz = 1.0;           ///< changed tiles, ~map_cloud and ~traversability out
  double full_update_period_s = 0.0;  ///< > 0: a full update this often (else on connect only)
  int tile_size = 16;
  int cloud_queue_size = 5;
  std::string camera_input = "cloud";  ///< cloud | depth, as the elevation_mapper's
  bool autostart = true;               ///< false: paused until ~start
  /// true (replay.launch): the explorer replays recorded sensors, maps and learns but never
  /// drives (Explorer::setPassive); ~start and goals are refused.
  bool replay = false;
  bool learning = true;         ///< false: the paper's baseline (terrain.learning_enabled)
  double max_linear_mps = 0.1;  ///< cmd_vel clamp, dynamic_reconfigure-able
  double max_angular_radps = 0.5;
  /// No cloud for this long (wall clock) -> the camera counts as stopped: a throttled warning
  /// and the robot stands still until clouds come back [s].
  double camera_timeout_s = 5.0;
  /// No bumper force for this long (wall clock) -> the bumper counts as stopped: a throttled
  /// warning, learning pauses, exploration goes on [s].
  double bumper_timeout_s = 5.0;
  DiagnosticsSettings diagnostics;  ///< camera and bumper-force rates and stamp ages
  /// ~return_home drives here [m, map frame]: empty = where the mission started, else [x, y].
  std::vector<double> home_xy_m;
  std::string validate() const {
    if (!home_xy_m.empty() &&
        (home_xy_m.size() != 2 || !std::isfinite(home_xy_m[0]) || !std::isfinite(home_xy_m[1]))) {
      return "home_xy_m must be empty (the start) or two finite numbers [x, y]";
    }
    if (!(control_rate_Hz > 0.0)) return "control_rate_Hz must be > 0";
    if (!(camera_timeout_s > 0.0)) return "camera_timeout_s must be > 0";
    if (!(bumper_timeout_s > 0.0)) return "bumper_timeout_s must be > 0";
    if (!(map_rate_Hz > 0.0)) return "map_rate_Hz must be > 0";
    if (!(full_update_period_s >= 0.0)) return "full_update_period_s must be >= 0";
    if (tile_size < 1 || tile_size > 256) return "tile_size must be in [1, 256]";
    if (cloud_queue_size < 1) return "cloud_queue_size must be >= 1";
    if (!validCameraInput(camera_input)) return "camera_input must be cloud or depth";
    if (!(max_linear_mps >= 0.0) || !(max_angular_radps >= 0.0)) return "speed limits must be >= 0";
    return firstError({{"robot", robot.validate()},
                       {"diagnostics", diagnostics.validate()},
                       {"explorer", explorer.validate()}});
  }
  void handOver() {
    explorer.terrain.learning_enabled = learning;
    explorer.terrain.information_gain.camera_height_m = robot.cameraHeightAboveFloor();
  }
};

template <class V>
void visitFields(V& v, ExplorerSettings& c) {
  v("map_frame", c.map_frame);
  v("control_rate_Hz", c.control_rate_Hz);
  v("map_rate_Hz", c.map_rate_Hz);
  v("full_update_period_s", c.full_update_period_s);
  v("tile_size", c.tile_size);
  v("cloud_queue_size", c.cloud_queue_size);
  v("camera_input", c.camera_input);
  v("autostart", c.autostart);
  v("replay", c.replay);
  v("learning", c.learning);
  v("max_linear_mps", c.max_linear_mps);
  v("max_angular_radps", c.max_angular_radps);
  v("camera_timeout_s", c.camera_timeout_s);
  v("bumper_timeout_s", c.bumper_timeout_s);
  v("home_xy_m", c.home_xy_m);
  // ~thresholds (config/mission_thresholds.yaml) is explorer.thresholds; ~learning is the
  // terrain's learning switch; the camera height comes from ~robot.
  visitNamespace(v, "thresholds", c.explorer.thresholds);
  visitNamespace(v, "robot", c.robot);
  visitNamespace(v, "diagnostics", c.diagnostics);
  SkippingVisitor<V> explorer(v, {"explorer/thresholds", "explorer/terrain/learning_enabled",
                                  "explorer/terrain/information_gain/camera_height_m"});
  visitNamespace(explorer, "explorer", c.explorer);
}

// ---- robot_frames ------------------------------------------------------------------------------

/// What static_transform_publisher (which Debian 12 does not package) would do for this robot:
/// base_link -> camera_link and base_link -> bumper_link (the plate at its preset angle) on
/// /tf_static, and map -> odom unless a localisation publishes it.
struct RobotFramesSettings {
  RobotDescription robot;  ///< ~robot (config/robot.yaml)
  std::string map_frame = "map";
  std::string odom_frame = "odom";
  /// true: publish map -> odom = identity (no localisation: odometry is the map); false when a
  /// localisation publishes map -> odom.
  bool static_map_to_odom = true;
  std::string validate() const {
    if (static_map_to_odom &&
        (map_frame.empty() || odom_frame.empty() || map_frame == odom_frame)) {
      return "map_frame and odom_frame must be set and differ for static_map_to_odom";
    }
    return firstError({{"robot", robot.validate()}});
  }
};

template <class V>
void visitFields(V& v, RobotFramesSettings& c) {
  v("map_frame", c.map_frame);
  v("odom_frame", c.odom_frame);
  v("static_map_to_odom", c.static_map_to_odom);
  visitNamespace(v, "robot", c.robot);
}

}  // namespace haptic_exploration::nodes
