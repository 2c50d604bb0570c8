#include "haptic_exploration/haptic/kalman_force_fuser.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace haptic_exploration {

std::string KalmanForceFuserParams::validate() const {
  if (!std::isfinite(sensor_variance) || sensor_variance <= 0.0) {
    return "KalmanForceFuserParams.sensor_variance must be finite and > 0, got " +
           std::to_string(sensor_variance);
  }
  if (!std::isfinite(initial_variance) || initial_variance <= 0.0) {
    return "KalmanForceFuserParams.initial_variance must be finite and > 0, got " +
           std::to_string(initial_variance);
  }
  return {};
}

KalmanForceFuser::KalmanForceFuser(KalmanForceFuserParams params) : params_(params) {
  const std::string error = params.validate();
  if (!error.empty()) throw std::invalid_argument("KalmanForceFuser: " + error);
}

void KalmanForceFuser::fuse(FusedForce& state, double z_N) const {
  if (!std::isfinite(z_N)) {
    throw std::invalid_argument("KalmanForceFuser::fuse: measurement z_N is not finite");
  }
  if (state.measurements == 0) {  // F_0 = first measurement, sigma_0^2 (Sec. 4.2)
    state.force_N = z_N;
    state.variance = params_.initial_variance;
  }
  const double s = params_.sensor_variance;
  const double p = state.variance;
  state.force_N = (s * state.force_N + p * z_N) / (s + p);  // eq. (9)
  state.variance = s * p / (s + p);
  // k saturates rather than wrap to 0, which would read as "no measurement" (and not load).
  if (state.measurements < std::numeric_limits<std::uint32_t>::max()) ++state.measurements;
}

}  // namespace haptic_exploration
