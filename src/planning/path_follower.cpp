#include "haptic_exploration/planning/path_follower.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace haptic_exploration {
namespace {

double wrapAngle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a < 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

bool positiveFinite(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

std::string PathFollowerParams::validate() const {
  if (!positiveFinite(max_linear_mps)) return "PathFollowerParams.max_linear_mps must be > 0";
  if (!positiveFinite(max_angular_radps)) return "PathFollowerParams.max_angular_radps must be > 0";
  if (!(std::isfinite(turn_in_place_threshold_rad) && turn_in_place_threshold_rad >= 0.0 &&
        turn_in_place_threshold_rad <= M_PI)) {
    return "PathFollowerParams.turn_in_place_threshold_rad must be in [0, pi]";
  }
  if (!positiveFinite(lookahead_m)) return "PathFollowerParams.lookahead_m must be > 0";
  if (!positiveFinite(goal_tolerance_m)) return "PathFollowerParams.goal_tolerance_m must be > 0";
  if (!positiveFinite(heading_gain_per_s)) {
    return "PathFollowerParams.heading_gain_per_s must be > 0";
  }
  if (!(std::isfinite(slowdown_distance_m) && slowdown_distance_m >= 0.0)) {
    return "PathFollowerParams.slowdown_distance_m must be >= 0";
  }
  return {};
}

const char* toString(PathFollower::Status status) {
  switch (status) {
    case PathFollower::Status::kIdle:
      return "idle";
    case PathFollower::Status::kTurning:
      return "turning";
    case PathFollower::Status::kWalking:
      return "walking";
    case PathFollower::Status::kReached:
      return "reached";
    case PathFollower::Status::kInvalidPose:
      return "invalid_pose";
  }
  return "unknown";
}

PathFollower::PathFollower(PathFollowerParams params) : params_(params) {
  if (const std::string error = params_.validate(); !error.empty()) {
    throw std::invalid_argument(error);
  }
}

void PathFollower::setPath(std::vector<Eigen::Vector2d> path_map) {
  for (const Eigen::Vector2d& p : path_map) {
    if (!p.allFinite()) throw std::invalid_argument("PathFollower::setPath: non-finite point");
  }
  // Drop repeated points: zero-length segments have no direction.
  path_map.erase(std::unique(path_map.begin(), path_map.end(),
                             [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
                               return (a - b).squaredNorm() < 1e-18;
                             }),
                 path_map.end());
  path_ = std::move(path_map);
  progress_ = 0;
  reached_ = false;
  status_ = path_.empty() ? Status::kIdle : Status::kTurning;
}

VelocityCommand PathFollower::compute(const Eigen::Vector3d& pose_xy_yaw) {
  if (path_.empty()) {
    status_ = Status::kIdle;
    return {};
  }
  if (!pose_xy_yaw.allFinite()) {
    status_ = Status::kInvalidPose;
    return {};
  }
  if (reached_) {
    status_ = Status::kReached;
    return {};
  }
  const Eigen::Vector2d p = pose_xy_yaw.head<2>();
  const double yaw = pose_xy_yaw.z();
  const double to_goal = (path_.back() - p).norm();
  if (to_goal <= params_.goal_tolerance_m) {
    reached_ = true;
    status_ = Status::kReached;
    return {};
  }

  // Projection onto the path, searched forward from the last progress over a bounded arc length
  // so that a path passing near itself does not make the robot skip ahead.
  Eigen::Vector2d projection = path_.front();
  if (path_.size() >= 2) {
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_segment = progress_;
    double arc = 0.0;
    const double search_arc = params_.lookahead_m + 1.0;
    for (std::size_t i = progress_; i + 1 < path_.size() && arc <= search_arc; ++i) {
      const Eigen::Vector2d a = path_[i], b = path_[i + 1];
      const Eigen::Vector2d ab = b - a;
      const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      const Eigen::Vector2d q = a + t * ab;
      const double d = (p - q).squaredNorm();
      if (d < best) {
        best = d;
        best_segment = i;
        projection = q;
      }
      if (i > progress_) arc += ab.norm();
    }
    progress_ = best_segment;
  }
  // Carrot: lookahead_m further along the path from the projection.
  double remaining = params_.lookahead_m;
  Eigen::Vector2d carrot = path_.back();
  Eigen::Vector2d from = projection;
  for (std::size_t i = progress_ + 1; i < path_.size(); ++i) {
    const double len = (path_[i] - from).norm();
    if (len >= remaining) {
      carrot = from + (path_[i] - from) * (remaining / len);
      break;
    }
    remaining -= len;
    from = path_[i];
  }
  carrot_ = carrot;

  const Eigen::Vector2d to_carrot = carrot - p;
  const double error = wrapAngle(std::atan2(to_carrot.y(), to_carrot.x()) - yaw);
  VelocityCommand cmd;
  cmd.yaw_rate_rps = std::clamp(params_.heading_gain_per_s * error, -params_.max_angular_radps,
                                params_.max_angular_radps);
  if (std::abs(error) > params_.turn_in_place_threshold_rad) {
    status_ = Status::kTurning;  // a legged robot turns on the spot before walking off
    return cmd;
  }
  status_ = Status::kWalking;
  const double slow = params_.slowdown_distance_m > 0.0
                          ? std::min(1.0, to_goal / params_.slowdown_distance_m)
                          : 1.0;
  cmd.vx_mps = params_.max_linear_mps * slow * std::max(0.0, std::cos(error));
  return cmd;
}

}  // namespace haptic_exploration
