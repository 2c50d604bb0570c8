#include "haptic_exploration/exploration/detail/contact_settling.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace haptic_exploration::detail {

ContactSettling::ContactSettling(double settle_distance_m) : settle_distance_m_(settle_distance_m) {
  if (!std::isfinite(settle_distance_m) || settle_distance_m < 0.0) {
    throw std::invalid_argument("ContactSettling: settle_distance_m must be finite and >= 0, got " +
                                std::to_string(settle_distance_m));
  }
}

bool ContactSettling::isGroundTruth(const Eigen::Vector2d& bumper_xy, double force_N,
                                    double traversable_force_N) {
  if (settle_distance_m_ == 0.0) return true;  // eq. (9) as written: no contact to track
  if (!in_contact_ || (bumper_xy - last_xy_).norm() > settle_distance_m_) {
    in_contact_ = true;
    settled_ = false;
    start_xy_ = bumper_xy;
  }
  last_xy_ = bumper_xy;
  if (!settled_ && (bumper_xy - start_xy_).norm() >= settle_distance_m_) settled_ = true;
  return settled_ || force_N > traversable_force_N;
}

}  // namespace haptic_exploration::detail
