#include "haptic_exploration/exploration/reflexes.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace haptic_exploration {
namespace {

bool nonNegativeFinite(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

std::string ReflexParams::validate() const {
  if (!nonNegativeFinite(obstacle_approach_distance_m)) {
    return "ReflexParams.obstacle_approach_distance_m must be finite and >= 0";
  }
  if (!nonNegativeFinite(push_timeout_s)) return "ReflexParams.push_timeout_s must be >= 0";
  if (!(std::isfinite(traversable_force_N) && traversable_force_N > 0.0)) {
    return "ReflexParams.traversable_force_N must be finite and > 0";
  }
  if (!nonNegativeFinite(sampling_duration_s)) {
    return "ReflexParams.sampling_duration_s must be >= 0";
  }
  if (!nonNegativeFinite(backoff_duration_s)) return "ReflexParams.backoff_duration_s must be >= 0";
  if (!nonNegativeFinite(push_speed_mps)) return "ReflexParams.push_speed_mps must be >= 0";
  if (!(std::isfinite(push_stall_timeout_s) && push_stall_timeout_s > 0.0)) {
    return "ReflexParams.push_stall_timeout_s must be finite and > 0";
  }
  if (!nonNegativeFinite(push_stall_distance_m)) {
    return "ReflexParams.push_stall_distance_m must be finite and >= 0";
  }
  if (!nonNegativeFinite(sampling_speed_mps)) return "ReflexParams.sampling_speed_mps must be >= 0";
  if (!nonNegativeFinite(backoff_speed_mps)) return "ReflexParams.backoff_speed_mps must be >= 0";
  return {};
}

const char* toString(ReflexMode mode) {
  switch (mode) {
    case ReflexMode::kFollowPath:
      return "follow_path";
    case ReflexMode::kPushThrough:
      return "push_through";
    case ReflexMode::kSampling:
      return "sampling";
    case ReflexMode::kBackingOff:
      return "backing_off";
  }
  return "unknown";
}

double apparentObstacleDistanceOnPath(const std::vector<CellIndex>& path,
                                      const GridLayer<std::int8_t>& geometric, double x_m,
                                      double y_m, double resolution_m) {
  double best = std::numeric_limits<double>::infinity();
  for (const CellIndex c : path) {
    if (geometric.valueOr(c, 1) != 0) continue;
    const double dx = (c.x + 0.5) * resolution_m - x_m;
    const double dy = (c.y + 0.5) * resolution_m - y_m;
    best = std::min(best, std::sqrt(dx * dx + dy * dy));
  }
  return best;
}

Reflexes::Reflexes(ReflexParams params) : params_(params) {
  if (const std::string error = params_.validate(); !error.empty()) {
    throw std::invalid_argument(error);
  }
}

void Reflexes::setTraversableForce(double traversable_force_N) {
  ReflexParams next = params_;
  next.traversable_force_N = traversable_force_N;
  if (const std::string error = next.validate(); !error.empty()) {
    throw std::invalid_argument("Reflexes::setTraversableForce: " + error);
  }
  params_ = next;
}

void Reflexes::reset() {
  mode_ = ReflexMode::kFollowPath;
  has_time_ = false;
  last_now_s_ = mode_since_s_ = last_near_s_ = 0.0;
  stall_check_s_ = stall_check_travelled_m_ = 0.0;
}

void Reflexes::holdTimers(double held_s) {
  if (!(held_s > 0.0) || !std::isfinite(held_s)) return;
  mode_since_s_ += held_s;
  last_near_s_ += held_s;
  stall_check_s_ += held_s;
}

ReflexOutput Reflexes::output(bool replan) const {
  ReflexOutput out;
  out.mode = mode_;
  out.request_replan = replan;
  switch (mode_) {
    case ReflexMode::kFollowPath:
      break;
    case ReflexMode::kPushThrough:
      out.override_velocity = true;
      out.command.vx_mps = params_.push_speed_mps;
      break;
    case ReflexMode::kSampling:
      out.override_velocity = true;
      out.sampling = true;
      out.command.vx_mps = params_.sampling_speed_mps;
      break;
    case ReflexMode::kBackingOff:
      out.override_velocity = true;
      out.command.vx_mps = -params_.backoff_speed_mps;
      break;
  }
  return out;
}

ReflexOutput Reflexes::update(const ReflexInputs& in) {
  if (!std::isfinite(in.now_s)) {
    throw std::invalid_argument("Reflexes::update: now_s must be finite, got " +
                                std::to_string(in.now_s));
  }
  bool clock_reset = false;
  if (has_time_ && in.now_s < last_now_s_) {
    reset();  // simulation reset or clock jump: no timer can be trusted
    clock_reset = true;
  }
  has_time_ = true;
  last_now_s_ = in.now_s;
  const double now = in.now_s;
  // NaN distance / force: no obstacle / no reading (comparisons with NaN are false).
  const bool near = in.obstacle_distance_m <= params_.obstacle_approach_distance_m;
  const bool pushed_hard = in.bumper_force_N > params_.traversable_force_N;
  bool replan = clock_reset;
  bool stalled = false;

  switch (mode_) {
    case ReflexMode::kFollowPath:
    case ReflexMode::kPushThrough:
      if (pushed_hard) {  // reflex 2 pre-empts reflex 1
        mode_ = ReflexMode::kSampling;
        mode_since_s_ = now;
      } else if (mode_ == ReflexMode::kPushThrough && std::isfinite(in.travelled_m) &&
                 now - stall_check_s_ >= params_.push_stall_timeout_s) {
        stalled = in.travelled_m - stall_check_travelled_m_ < params_.push_stall_distance_m;
        stall_check_s_ = now;
        stall_check_travelled_m_ = in.travelled_m;
        if (stalled) {
          mode_ = ReflexMode::kBackingOff;
          mode_since_s_ = now;
        } else if (near) {
          last_near_s_ = now;
        }
      } else if (near) {
        if (mode_ == ReflexMode::kFollowPath) {
          stall_check_s_ = now;
          stall_check_travelled_m_ = std::isfinite(in.travelled_m) ? in.travelled_m : 0.0;
        }
        mode_ = ReflexMode::kPushThrough;
        last_near_s_ = now;
      } else if (mode_ == ReflexMode::kPushThrough &&
                 now - last_near_s_ >= params_.push_timeout_s) {
        mode_ = ReflexMode::kFollowPath;
        replan = true;
      }
      break;
    case ReflexMode::kSampling:
      if (now - mode_since_s_ >= params_.sampling_duration_s) {
        mode_ = ReflexMode::kBackingOff;
        mode_since_s_ = now;
      }
      break;
    case ReflexMode::kBackingOff:
      if (now - mode_since_s_ >= params_.backoff_duration_s) {
        mode_ = ReflexMode::kFollowPath;
        replan = true;
      }
      break;
  }
  ReflexOutput out = output(replan);
  out.clock_reset = clock_reset;
  out.push_stalled = stalled;
  return out;
}

}  // namespace haptic_exploration
