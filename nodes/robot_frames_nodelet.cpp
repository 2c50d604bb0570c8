// robot_frames: the robot description's mounts on /tf_static, through
// tf2_ros::StaticTransformBroadcaster (latched, so late subscribers and bag replays get them):
// base_link -> camera_link (realsense2_camera publishes camera_link -> its optical frames),
// base_link -> bumper_link, and map -> odom = identity unless ~static_map_to_odom is false.
//
// In one process (a nodelet manager: the simulator's, or realsense2_camera's with
// external_manager) every StaticTransformBroadcaster shares the process's one latched /tf_static
// publication, and a subscriber that connects later gets only the last message sent on it: the
// frames of the other broadcasters are lost to it. robot_frames therefore listens to /tf_static
// and, whenever a message from its own process lacks a frame it knows, sends the union of the
// process's static frames, which becomes the latched message.
//
// bumper_link is the plate at its preset angle: under the servo's stiffness (25 N m/rad) a push
// of F_trav = 2 N through the 0.165 m arm deflects the plate by L sin(F L / k) = 2 mm, a
// twenty-fifth of a map cell, so the haptic reading is fused there without a joint-state
// driven frame.

#include <geometry_msgs/TransformStamped.h>
#include <ros/ros.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <map>
#include <pluginlib/class_list_macros.hpp>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "conversions.hpp"
#include "node_settings.hpp"
#include "nodelet_base.hpp"

namespace haptic_exploration::nodes {
namespace {

geometry_msgs::TransformStamped staticTransform(const Eigen::Isometry3d& T,
                                                const std::string& parent,
                                                const std::string& child) {
  geometry_msgs::TransformStamped t;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform = toTransformMsg(T);
  return t;
}

}  // namespace

class RobotFramesNode {
  const std::string name_;      // nodeName(): first in each log line
  CallbackGuard guard_{name_};  // no exception leaves a callback

 public:
  RobotFramesNode(ros::NodeHandle nh, ros::NodeHandle pnh, RobotFramesSettings config)
      : name_(nodeName(pnh)), config_(std::move(config)) {
    // Before sending: the latched message of a broadcaster that sent first arrives here too.
    tf_static_sub_ = nh.subscribe("/tf_static", 20, &RobotFramesNode::onTfStatic, this);
    const RobotDescription& robot = config_.robot;
    std::vector<geometry_msgs::TransformStamped> frames{
        staticTransform(robot.T_base_camera_link(), robot.base_frame, robot.camera_frame),
        staticTransform(robot.T_base_bumper(0.0), robot.base_frame, robot.bumper_frame)};
    if (config_.static_map_to_odom) {
      frames.push_back(
          staticTransform(Eigen::Isometry3d::Identity(), config_.map_frame, config_.odom_frame));
    }
    for (const auto& t : frames) known_[t.child_frame_id] = t;
    broadcaster_.sendTransform(frames);
    const std::string map_to_odom =
        config_.static_map_to_odom
            ? "; " + config_.map_frame + " -> " + config_.odom_frame + " = identity"
            : std::string();
    NODE_INFO(name_, "%s -> %s at (%.3f, %.3f, %.3f) m, pitch %.3f rad; %s -> %s%s",
              robot.base_frame.c_str(), robot.camera_frame.c_str(), robot.camera_mount.x_m,
              robot.camera_mount.y_m, robot.camera_mount.z_m, robot.camera_mount.pitch_rad,
              robot.base_frame.c_str(), robot.bumper_frame.c_str(), map_to_odom.c_str());
  }

 private:
  void onTfStatic(const ros::MessageEvent<tf2_msgs::TFMessage const>& event) {
    // Another process latches its own message: only this process's publication can lose frames.
    if (event.getPublisherName() != ros::this_node::getName()) return;
    std::set<std::string> in_message;
    for (const auto& t : event.getMessage()->transforms) {
      in_message.insert(t.child_frame_id);
      known_[t.child_frame_id] = t;
    }
    if (in_message.size() == known_.size()) return;  // it holds every frame: the latched one
    std::vector<geometry_msgs::TransformStamped> all;
    all.reserve(known_.size());
    for (const auto& [child, t] : known_) all.push_back(t);
    broadcaster_.sendTransform(all);
  }

  RobotFramesSettings config_;
  std::map<std::string, geometry_msgs::TransformStamped> known_;  // by child frame
  tf2_ros::StaticTransformBroadcaster broadcaster_;
  ros::Subscriber tf_static_sub_;
};

class RobotFrames : public SettingsNodelet<RobotFramesSettings, RobotFramesNode> {};

}  // namespace haptic_exploration::nodes

PLUGINLIB_EXPORT_CLASS(haptic_exploration::nodes::RobotFrames, nodelet::Nodelet)
