#pragma once
// What the explorer sends on cmd_vel. While it drives, its command every control tick; when it
// is paused, stopped or finished, one zero command and then silence, so that a joystick or
// twist_mux can take the robot over without the stack fighting it.

#include <geometry_msgs/Twist.h>

#include <cmath>
#include <optional>

namespace haptic_exploration::nodes {

class CommandGate {
 public:
  /// The twist to publish now, or nullopt to stay silent. A command with a non-finite component
  /// is replaced by zero (a robot is never sent NaN).
  std::optional<geometry_msgs::Twist> next(bool driving, const geometry_msgs::Twist& command) {
    if (!driving) {
      if (silent_) return std::nullopt;
      silent_ = true;
      return geometry_msgs::Twist();
    }
    silent_ = false;
    if (!finite(command)) return geometry_msgs::Twist();
    return command;
  }

  static bool finite(const geometry_msgs::Twist& t) {
    return std::isfinite(t.linear.x) && std::isfinite(t.linear.y) && std::isfinite(t.linear.z) &&
           std::isfinite(t.angular.x) && std::isfinite(t.angular.y) && std::isfinite(t.angular.z);
  }

 private:
  bool silent_ = false;
};

}  // namespace haptic_exploration::nodes
