#pragma once
// The config files: one per node, its settings struct, and the keys launch arguments set
// (kept out of the YAML, or the file would override the argument).

#include <map>
#include <set>
#include <string>

#include "node_settings.hpp"

namespace haptic_exploration::nodes {

/// f(name, settings, omitted_keys) for every node with a config/<name>.yaml.
template <class F>
void forEachNodeConfig(F&& f) {
  {
    HexapodSimSettings s;
    f("hexapod_sim", s,
      std::set<std::string>{"world", "max_sim_time_s", "sim/seed", "sim/real_time_factor",
                            "camera/seed"});
  }
  {
    ElevationMapperSettings s;
    f("elevation_mapper", s, std::set<std::string>{});
  }
  {
    HapticFuserSettings s;
    f("haptic_fuser", s, std::set<std::string>{});
  }
  {
    ForceLearnerSettings s;
    f("force_learner", s, std::set<std::string>{});
  }
  {
    ExplorerSettings s;
    f("explorer", s, std::set<std::string>{"learning", "autostart"});
  }
}

/// Table 3 of the paper, next to the keys that carry it.
inline std::map<std::string, std::string> table3Comments() {
  const std::string t = "Table 3: ";
  return {
      {"map/cell_size_m", t + "d_nu"},
      {"explorer/terrain/map/cell_size_m", t + "d_nu"},
      {"traversability/max_step_height_m", t + "t_trav"},
      {"explorer/terrain/geometry/max_step_height_m", t + "t_trav"},
      {"haptic/cell_size_m", t + "d_nu"},
      {"explorer/terrain/haptic/cell_size_m", t + "d_nu"},
      {"haptic/traversable_force_N", t + "F_trav"},
      {"explorer/terrain/haptic/traversable_force_N", t + "F_trav"},
      {"haptic/fuser/sensor_variance", t + "sigma_sensor^2"},
      {"explorer/terrain/haptic/fuser/sensor_variance", t + "sigma_sensor^2"},
      {"predictor/gp/noise_variance", t + "sigma_n^2"},
      {"explorer/terrain/predictor/gp/noise_variance", t + "sigma_n^2"},
      {"predictor/gp/signal_stddev", t + "sigma_exp"},
      {"explorer/terrain/predictor/gp/signal_stddev", t + "sigma_exp"},
      {"predictor/gp/lengthscale", t + "l_exp (0.4 for hist)"},
      {"explorer/terrain/predictor/gp/lengthscale", t + "l_exp (0.4 for hist)"},
      {"predictor/traversable_force_N", t + "F_trav"},
      {"explorer/terrain/predictor/traversable_force_N", t + "F_trav"},
      {"predictor/entropy_threshold_nat", t + "I_thr"},
      {"explorer/terrain/predictor/entropy_threshold_nat", t + "I_thr"},
      {"histogram/radius_m", t + "r_hist"},
      {"explorer/terrain/histogram/radius_m", t + "r_hist"},
      {"explorer/terrain/information_gain/sensor_range_m", t + "delta_sensor"},
      {"explorer/strategy/information_gain/sensor_range_m", t + "delta_sensor"},
      {"explorer/strategy/prediction_entropy_threshold_nat", t + "I_thr"},
      {"explorer/strategy/cluster_radius_m", t + "d_cl"},
      {"explorer/strategy/min_cluster_size", t + "n_cl^thr"},
      {"explorer/reflexes/traversable_force_n", t + "F_trav"},
  };
}

}  // namespace haptic_exploration::nodes
