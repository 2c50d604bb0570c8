#pragma once
// Field lists of the haptic module's config structs (YAML keys of config/haptic_fuser.yaml).

#include "haptic_exploration/haptic/haptic_map.hpp"
#include "parameters.hpp"

namespace haptic_exploration {

template <class V>
void visitFields(V& v, KalmanForceFuserParams& p) {
  v("sensor_variance", p.sensor_variance);
  v("initial_variance", p.initial_variance);
}

template <class V>
void visitFields(V& v, HapticMapParams& p) {
  v("cell_size_m", p.cell_size_m);
  v("bumper_width_m", p.bumper_width_m);
  v("traversable_force_N", p.traversable_force_N);
  visitNamespace(v, "fuser", p.fuser);
}

}  // namespace haptic_exploration
