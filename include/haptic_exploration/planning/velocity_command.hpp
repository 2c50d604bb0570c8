#pragma once

namespace haptic_exploration {

/// Body-frame velocity command of the walking robot (what /cmd_vel carries): x forward, y left,
/// yaw counter-clockwise; in base_link.
struct VelocityCommand {
  double vx_mps = 0.0;        ///< forward velocity [m/s]
  double vy_mps = 0.0;        ///< lateral velocity [m/s]
  double yaw_rate_rps = 0.0;  ///< yaw rate [rad/s]
};

}  // namespace haptic_exploration
