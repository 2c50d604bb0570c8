#pragma once
// The config files: one per node, its settings struct, and the keys launch arguments set
// (kept out of the YAML, or the file would override the argument); and the mission thresholds,
// one file every node that uses them loads into ~thresholds. A file holds the struct's defaults
// except where a setting below says otherwise (the values of the simulated mission).

#include <map>
#include <set>
#include <string>

#include "node_settings.hpp"

namespace haptic_exploration::nodes {

/// ~thresholds: config/mission_thresholds.yaml, not the node's own file.
inline const std::set<std::string> kThresholdKeys{"thresholds/t_trav_m", "thresholds/f_trav_N",
                                                  "thresholds/i_thr_nat"};

/// ~robot: config/robot.yaml, the robot description (a namespace omits everything below it).
inline const std::set<std::string> kRobotKeys{"robot"};

inline std::set<std::string> keysOf(std::set<std::string> a, const std::set<std::string>& b) {
  a.insert(b.begin(), b.end());
  return a;
}

/// f(name, settings, omitted_keys) for every node with a config/<name>.yaml.
template <class F>
void forEachNodeConfig(F&& f) {
  {
    MissionThresholds s;
    f("mission_thresholds", s, std::set<std::string>{});
  }
  {
    RobotDescription s;
    f("robot", s, std::set<std::string>{});
  }
  {
    RobotFramesSettings s;
    f("robot_frames", s, keysOf(kRobotKeys, {"static_map_to_odom"}));
  }
  {
    HexapodSimSettings s;
    // The light of an office: ambient 0.85, directional 0.15, so one material's faces differ by
    // at most ~15% in brightness (the mission tests are tuned with it).
    s.camera.ambient = 0.85;
    s.camera.diffuse = 0.15;
    f("hexapod_sim", s,
      std::set<std::string>{"world", "max_sim_time_s", "sim/seed", "sim/real_time_factor",
                            "camera/seed", "robot"});
  }
  {
    ElevationMapperSettings s;
    f("elevation_mapper", s, keysOf(kThresholdKeys, {"camera_input"}));
  }
  {
    HapticFuserSettings s;
    f("haptic_fuser", s, keysOf(kThresholdKeys, kRobotKeys));
  }
  {
    ForceLearnerSettings s;
    f("force_learner", s, kThresholdKeys);
  }
  {
    ExplorerSettings s;
    f("explorer", s,
      std::set<std::string>{"learning", "autostart", "replay", "thresholds/t_trav_m",
                            "thresholds/f_trav_N", "thresholds/i_thr_nat", "robot", "camera_input",
                            "explorer/mode"});
  }
}

/// Table 3 of the paper, next to the keys that carry it.
inline std::map<std::string, std::string> table3Comments() {
  const std::string t = "Table 3: ";
  return {
      {"map/cell_size_m", t + "d_nu"},
      {"explorer/terrain/map/cell_size_m", t + "d_nu"},
      {"t_trav_m", t + "t_trav"},
      {"f_trav_N", t + "F_trav"},
      {"i_thr_nat", t + "I_thr"},
      {"haptic/cell_size_m", t + "d_nu"},
      {"explorer/terrain/haptic/cell_size_m", t + "d_nu"},
      {"haptic/fuser/sensor_variance", t + "sigma_sensor^2"},
      {"explorer/terrain/haptic/fuser/sensor_variance", t + "sigma_sensor^2"},
      {"predictor/gp/noise_variance", t + "sigma_n^2"},
      {"explorer/terrain/predictor/gp/noise_variance", t + "sigma_n^2"},
      {"predictor/gp/signal_stddev", t + "sigma_exp"},
      {"explorer/terrain/predictor/gp/signal_stddev", t + "sigma_exp"},
      {"predictor/gp/lengthscale", t + "l_exp (0.4 for hist)"},
      {"explorer/terrain/predictor/gp/lengthscale", t + "l_exp (0.4 for hist)"},
      {"histogram/radius_m", t + "r_hist"},
      {"explorer/terrain/histogram/radius_m", t + "r_hist"},
      {"explorer/terrain/information_gain/sensor_range_m", t + "delta_sensor"},
      {"explorer/strategy/cluster_radius_m", t + "d_cl"},
      {"explorer/strategy/min_cluster_size", t + "n_cl^thr"},
  };
}

}  // namespace haptic_exploration::nodes
