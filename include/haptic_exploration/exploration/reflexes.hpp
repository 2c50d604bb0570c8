#pragma once
// The two reflexes of Section 5.1 as a behaviour state machine on an injected clock (sim time or
// wall time, seconds as a double passed to every update):
//  1. within 0.25 m of an apparent obstacle on the path, walk forward through it; the push stops
//     10 s after leaving the obstacle's vicinity;
//  2. when the bumper force exceeds F_trav = 2 N, sample the obstacle for 2 s (the readings go to
//     the haptic model), then walk backwards for 8 s to clear it, then replan.
// A push that makes no headway without the bumper reading F_trav (the body stalled on something
// below or beside the plate: a low rock, a corner) backs off as after sampling and reports the
// stall, so the explorer gives up that goal instead of pushing forever.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "haptic_exploration/common/cell_index.hpp"
#include "haptic_exploration/common/field_list.hpp"
#include "haptic_exploration/common/grid_layer.hpp"
#include "haptic_exploration/planning/velocity_command.hpp"

namespace haptic_exploration {

struct ReflexParams {
  /// Reflex 1 starts this close to an apparent obstacle on the path [m] (Sec. 5.1: 0.25 m).
  double obstacle_approach_distance_m = 0.25;
  /// The push stops this long after leaving the obstacle's vicinity [s] (Sec. 5.1: 10 s).
  double push_timeout_s = 10.0;
  /// F_trav: bumper forces above it trigger reflex 2 [N] (Table 3: 2 N).
  double traversable_force_N = 2.0;
  /// Sampling time after the trigger [s] (Sec. 5.1: 2 s).
  double sampling_duration_s = 2.0;
  /// Backward walk after sampling [s] (Sec. 5.1: 8 s).
  double backoff_duration_s = 8.0;
  /// Forward speed while pushing through [m/s].
  double push_speed_mps = 0.05;
  /// A push that moved the robot less than push_stall_distance_m in push_stall_timeout_s has
  /// stalled [s, m]: at push_speed_mps a free push covers 1 m in 20 s.
  double push_stall_timeout_s = 20.0;
  double push_stall_distance_m = 0.1;
  /// Forward speed while sampling [m/s]: keeps the bumper loaded, so a reading is not an
  /// outlier of the bumper swinging back.
  double sampling_speed_mps = 0.05;
  /// Backward speed while clearing the obstacle [m/s] (> 0; the command is negative).
  double backoff_speed_mps = 0.05;

  /// Empty when valid, else a message naming the bad field.
  std::string validate() const;
};

/// The config keys of ReflexParams (common/field_list.hpp).
template <class V>
void visitFields(V& v, ReflexParams& p) {
  v("obstacle_approach_distance_m", p.obstacle_approach_distance_m);
  v("push_timeout_s", p.push_timeout_s);
  v("traversable_force_N", p.traversable_force_N);
  v("sampling_duration_s", p.sampling_duration_s);
  v("backoff_duration_s", p.backoff_duration_s);
  v("push_speed_mps", p.push_speed_mps);
  v("push_stall_timeout_s", p.push_stall_timeout_s);
  v("push_stall_distance_m", p.push_stall_distance_m);
  v("sampling_speed_mps", p.sampling_speed_mps);
  v("backoff_speed_mps", p.backoff_speed_mps);
}

enum class ReflexMode { kFollowPath, kPushThrough, kSampling, kBackingOff };

/// Name of a mode ("follow_path", "push_through", "sampling", "backing_off").
const char* toString(ReflexMode mode);

struct ReflexInputs {
  double now_s = 0.0;  ///< injected clock [s]
  /// Distance from the robot to the nearest apparent obstacle cell on the current path [m];
  /// +inf (or NaN) when there is none.
  double obstacle_distance_m = std::numeric_limits<double>::infinity();
  /// Calibrated bumper force [N]; NaN when there is no reading this step.
  double bumper_force_N = 0.0;
  /// Distance the robot has travelled so far (any origin, non-decreasing) [m], for the stall
  /// check of a push; NaN: unknown, no stall check.
  double travelled_m = std::numeric_limits<double>::quiet_NaN();
};

struct ReflexOutput {
  ReflexMode mode = ReflexMode::kFollowPath;
  /// True: drive `command` instead of the path follower's command.
  bool override_velocity = false;
  VelocityCommand command;
  /// True while sampling: this step's bumper readings go to the haptic model.
  bool sampling = false;
  /// One-shot: a reflex just ended (or the clock was reset); plan a new path now.
  bool request_replan = false;
  /// The clock went backwards (e.g. a simulation reset): the state machine was reset.
  bool clock_reset = false;
  /// One-shot: a push just stalled (see ReflexParams::push_stall_timeout_s); backing off now.
  bool push_stalled = false;
};

/// ReflexInputs::obstacle_distance_m for a planned path: the Euclidean distance [m] from the
/// robot position (map frame, x_m / y_m) to the nearest cell centre of `path` that is an apparent
/// obstacle (geometric == 0; cell (x, y) has its centre at ((x + 0.5) d, (y + 0.5) d)); +inf when
/// the path has none. Cells outside `geometric` are ignored.
double apparentObstacleDistanceOnPath(const std::vector<CellIndex>& path,
                                      const GridLayer<std::int8_t>& geometric, double x_m,
                                      double y_m, double resolution_m);

class Reflexes {
 public:
  /// @throw std::invalid_argument naming the bad field of `params`.
  explicit Reflexes(ReflexParams params = {});

  /// Advances the state machine to `in.now_s`.
  /// @throw std::invalid_argument if in.now_s is not finite.
  ReflexOutput update(const ReflexInputs& in);
  /// Back to kFollowPath, forgetting all timers.
  void reset();
  ReflexMode mode() const { return mode_; }
  /// The robot was held still for `held_s` (paused, camera silent) without updates: the mode's
  /// timers resume where they stopped, so the hold counts neither as pushing nor as backing off.
  void holdTimers(double held_s);
  /// Changes F_trav (the sampling trigger) at run time; the current mode and its timers stay.
  /// @throw std::invalid_argument naming the field (nothing changed) unless finite and > 0.
  void setTraversableForce(double traversable_force_N);
  const ReflexParams& params() const { return params_; }

 private:
  ReflexOutput output(bool replan) const;

  ReflexParams params_;
  ReflexMode mode_ = ReflexMode::kFollowPath;
  bool has_time_ = false;
  double last_now_s_ = 0.0;
  double mode_since_s_ = 0.0;  // entry time of sampling / backing off
  double last_near_s_ = 0.0;   // last time within the obstacle vicinity while pushing
  // Stall check of a push: travelled_m and the time at the start of the current window.
  double stall_check_s_ = 0.0;
  double stall_check_travelled_m_ = 0.0;
};

}  // namespace haptic_exploration
