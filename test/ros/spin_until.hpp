#pragma once
// The rostests' wait: spin the node's callbacks until a condition holds or a wall-clock budget
// runs out.

#include <ros/ros.h>

namespace haptic_exploration {

/// Spins (every period_wall_s) until pred() or budget_wall_s of wall time has passed; returns
/// pred().
template <class Pred>
bool spinUntil(Pred pred, double budget_wall_s, double period_wall_s = 0.05) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(budget_wall_s);
  while (ros::ok() && !pred() && ros::WallTime::now() < end) {
    ros::spinOnce();
    ros::WallDuration(period_wall_s).sleep();
  }
  return pred();
}

}  // namespace haptic_exploration
