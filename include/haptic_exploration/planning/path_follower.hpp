#pragma once
// Turns a planned path (map frame) into velocity commands for a walking robot: carrot
// (pure-pursuit style look-ahead point) tracking that turns in place when the heading error is
// large and walks otherwise, with speed limits and a slow-down near the goal.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "haptic_exploration/common/field_list.hpp"
#include "haptic_exploration/planning/velocity_command.hpp"

namespace haptic_exploration {

struct PathFollowerParams {
  double max_linear_mps = 0.1;     ///< forward speed limit [m/s] (a small hexapod walks ~0.1 m/s)
  double max_angular_radps = 0.5;  ///< yaw-rate limit [rad/s]
  /// Heading errors above this turn in place (no forward motion) [rad].
  double turn_in_place_threshold_rad = 0.6;
  /// Distance of the carrot along the path ahead of the robot's projection [m].
  double lookahead_m = 0.3;
  /// The path is done when the robot is this close to the last point [m].
  double goal_tolerance_m = 0.1;
  /// Yaw-rate gain on the heading error [1/s].
  double heading_gain_per_s = 1.5;
  /// Forward speed ramps down linearly within this distance of the goal [m].
  double slowdown_distance_m = 0.3;

  /// Empty when valid, else a message naming the bad field.
  std::string validate() const;
};

/// The config keys of PathFollowerParams (common/field_list.hpp).
template <class V>
void visitFields(V& v, PathFollowerParams& p) {
  v("max_linear_mps", p.max_linear_mps);
  v("max_angular_radps", p.max_angular_radps);
  v("turn_in_place_threshold_rad", p.turn_in_place_threshold_rad);
  v("lookahead_m", p.lookahead_m);
  v("goal_tolerance_m", p.goal_tolerance_m);
  v("heading_gain_per_s", p.heading_gain_per_s);
  v("slowdown_distance_m", p.slowdown_distance_m);
}

class PathFollower {
 public:
  enum class Status { kIdle, kTurning, kWalking, kReached, kInvalidPose };

  /// @throw std::invalid_argument naming the bad field of `params`.
  explicit PathFollower(PathFollowerParams params = {});

  /// New path of map-frame points [m] (start to goal); an empty path stops the robot (done()).
  /// @throw std::invalid_argument if a point is not finite.
  void setPath(std::vector<Eigen::Vector2d> path_map);
  /// Velocity command for the robot pose (x [m], y [m], yaw [rad]) in the map frame.
  /// A pose with NaN/inf components yields a zero command and Status::kInvalidPose (the path is
  /// kept: the next valid pose resumes it).
  VelocityCommand compute(const Eigen::Vector3d& pose_xy_yaw);
  /// True when there is no path or its goal has been reached.
  bool done() const { return path_.empty() || reached_; }
  Status status() const { return status_; }
  /// The look-ahead point of the last compute() (map frame) [m].
  const Eigen::Vector2d& carrot() const { return carrot_; }
  const std::vector<Eigen::Vector2d>& path() const { return path_; }
  const PathFollowerParams& params() const { return params_; }

 private:
  PathFollowerParams params_;
  std::vector<Eigen::Vector2d> path_;
  std::size_t progress_ = 0;  // segment index of the robot's projection (never decreases)
  bool reached_ = false;
  Status status_ = Status::kIdle;
  Eigen::Vector2d carrot_ = Eigen::Vector2d::Zero();
};

/// Name of a follower status ("idle", "turning", "walking", "reached", "invalid_pose").
const char* toString(PathFollower::Status status);

}  // namespace haptic_exploration
