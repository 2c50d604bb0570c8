#pragma once
// The three thresholds of Table 3 that decide the mission: t_trav (what the camera calls an
// obstacle), F_trav (what the robot can push through) and I_thr (which predictions are unsure
// enough to probe). ExplorerParams owns the one copy and hands it to every component that uses a
// value (the geometric traversability, the haptic map, the force predictor, the goal strategy,
// the reflexes); the ROS nodes that run one component alone read the same struct from
// config/mission_thresholds.yaml, and dynamic_reconfigure tunes it by the same names.
//
// Unit suffixes (config keys, dynamic_reconfigure names, C++ fields): the SI symbol with its
// case: _m, _m2, _s, _kg, _N, _Nm, _Hz, _rad, _deg, _nat; a quotient is _<a>_per_<b>
// (_Nm_per_rad, _rad_per_m), speeds are _mps and _radps.

#include <cmath>
#include <string>

#include "haptic_exploration/common/field_list.hpp"

namespace haptic_exploration {

struct MissionThresholds {
  double t_trav_m = 0.12;   ///< t_trav: obstacle step height of eq. (5-6) [m]
  double f_trav_N = 2.0;    ///< F_trav: force the robot pushes through, eq. (2), (4), reflex 2 [N]
  double i_thr_nat = 0.26;  ///< I_thr: prediction entropy worth probing, Alg. 2 / eq. (25) [nat]
  /// Empty if valid, else a message naming the bad field.
  std::string validate() const {
    if (!(std::isfinite(t_trav_m) && t_trav_m > 0.0)) return "t_trav_m must be finite and > 0";
    if (!(std::isfinite(f_trav_N) && f_trav_N > 0.0)) return "f_trav_N must be finite and > 0";
    if (!std::isfinite(i_thr_nat)) return "i_thr_nat must be finite";
    return {};
  }
};

/// The config keys of MissionThresholds (common/field_list.hpp).
template <class V>
void visitFields(V& v, MissionThresholds& p) {
  v("t_trav_m", p.t_trav_m);
  v("f_trav_N", p.f_trav_N);
  v("i_thr_nat", p.i_thr_nat);
}

}  // namespace haptic_exploration
