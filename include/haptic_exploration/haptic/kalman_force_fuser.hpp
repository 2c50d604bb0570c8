#pragma once
// Per-cell Kalman fusion of bumper force measurements, eq. (9) of the paper.

#include <cstdint>
#include <string>

#include "haptic_exploration/common/field_list.hpp"

namespace haptic_exploration {

struct KalmanForceFuserParams {
  double sensor_variance = 0.01;  ///< sigma_sensor^2 [N^2] (Table 3)
  double initial_variance = 1.0;  ///< sigma_0^2 [N^2] (Sec. 4.2)
  /// Empty if valid, else a message naming the bad field (both finite and > 0).
  std::string validate() const;
};

/// The config keys of KalmanForceFuserParams (common/field_list.hpp).
template <class V>
void visitFields(V& v, KalmanForceFuserParams& p) {
  v("sensor_variance", p.sensor_variance);
  v("initial_variance", p.initial_variance);
}

/// The filter state of one cell.
struct FusedForce {
  double force_N = 0.0;            ///< F_k [N]
  double variance = 0.0;           ///< sigma_k^2 [N^2]
  std::uint32_t measurements = 0;  ///< k
};

/// eq. (9): F_k = (s F_{k-1} + sigma_{k-1}^2 z_k) / (s + sigma_{k-1}^2),
///          sigma_k^2 = s sigma_{k-1}^2 / (s + sigma_{k-1}^2),   s = sigma_sensor^2,
/// with F_0 = z_1 (the first measurement) and sigma_0^2 = initial_variance. So after the first
/// measurement F_1 = z_1, sigma_1^2 = s/(s+1); in closed form 1/sigma_k^2 = 1/sigma_0^2 + k/s and
/// F_k = sigma_k^2 (z_1/sigma_0^2 + sum_i z_i / s).
class KalmanForceFuser {
 public:
  /// @throw std::invalid_argument if params.validate() fails.
  explicit KalmanForceFuser(KalmanForceFuserParams params = {});

  /// Fuses the measurement z [N] into state (a default FusedForce is the empty cell).
  /// @throw std::invalid_argument if z_N is not finite.
  void fuse(FusedForce& state, double z_N) const;

  const KalmanForceFuserParams& params() const { return params_; }

 private:
  KalmanForceFuserParams params_;
};

}  // namespace haptic_exploration
