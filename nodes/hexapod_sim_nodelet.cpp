// hexapod_sim: the Bullet hexapod world as a ROS driver would present the real robot.
// Publishes what the real robot's drivers publish: /clock, the realsense2_camera topics and its
// camera_link -> optical frame, /odom and odom -> base_link, and /bumper/joint_states; follows
// cmd_vel, stopping when commands stop for cmd_vel_timeout_s. The mounts (base_link ->
// camera_link, bumper_link) are the stack's robot_frames, from the same robot description the
// simulated body is built from. Sim time runs in its own thread, as fast as the CPU allows
// (real_time_factor 0) or at a fixed factor; stamps are the simulator's time, never the wall.

#include <geometry_msgs/Twist.h>
#include <haptic_exploration/MissionStatus.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>
#include <std_srvs/Trigger.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <pluginlib/class_list_macros.hpp>
#include <thread>

#include "conversions.hpp"
#include "haptic_exploration/common/depth_projection.hpp"
#include "haptic_exploration/world/world_loader.hpp"
#include "image_conversions.hpp"
#include "node_settings.hpp"
#include "nodelet_base.hpp"

namespace haptic_exploration::nodes {

namespace {

geometry_msgs::TransformStamped stampedTransform(const Eigen::Isometry3d& T,
                                                 const std::string& parent,
                                                 const std::string& child, ros::Time stamp) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform = toTransformMsg(T);
  return t;
}

}  // namespace

class HexapodSimNode {
  const std::string name_;      // nodeName(): first in each log line
  CallbackGuard guard_{name_};  // no exception leaves a callback

 public:
  /// The camera publishes its cloud organised (publishCamera), projected there.
  static sim::RgbdCameraParams cameraParams(const HexapodSimSettings& config) {
    sim::RgbdCameraParams p = config.camera;
    p.project_cloud = false;
    return p;
  }

  /// @throw std::invalid_argument / std::runtime_error for a bad config or world file.
  HexapodSimNode(ros::NodeHandle nh, ros::NodeHandle pnh, HexapodSimSettings config)
      : name_(nodeName(pnh)),
        nh_(nh),
        pnh_(pnh),
        config_(std::move(config)),
        camera_(cameraParams(config_)) {
    world_ = world::loadWorld(config_.world);
    sim_ = std::make_unique<sim::Simulator>(world_, config_.sim);
    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    tf_pub_ = nh_.advertise<tf2_msgs::TFMessage>("/tf", 100);
    odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odom", 50);
    joint_pub_ = nh_.advertise<sensor_msgs::JointState>("bumper/joint_states", 100);
    color_pub_ = nh_.advertise<sensor_msgs::Image>("camera/color/image_raw", 2);
    color_info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("camera/color/camera_info", 2);
    depth_pub_ = nh_.advertise<sensor_msgs::Image>("camera/aligned_depth_to_color/image_raw", 2);
    depth_info_pub_ =
        nh_.advertise<sensor_msgs::CameraInfo>("camera/aligned_depth_to_color/camera_info", 2);
    points_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("camera/depth/color/points", 2);
    markers_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("robot_markers", 1, true);
    cmd_sub_ = nh_.subscribe("cmd_vel", 10, &HexapodSimNode::onCmdVel, this);
    if (!config_.lockstep_topic.empty()) {
      lockstep_sub_ = nh_.subscribe(config_.lockstep_topic, 10, &HexapodSimNode::onAck, this);
    }
    reset_srv_ = pnh_.advertiseService("reset", &HexapodSimNode::onReset, this);
    publishStaticFrames();
    publishRobotMarkers();
    thread_ = std::thread([this] { run(); });
  }

  ~HexapodSimNode() {
    stop_ = true;
    ack_cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

 private:
  void onCmdVel(const geometry_msgs::Twist& msg) {
    std::lock_guard<std::mutex> lock(command_mutex_);
    command_ = sim::BaseVelocity{msg.linear.x, msg.linear.y, msg.angular.z};
    command_fresh_ = true;
  }

  void onAck(const MissionStatus& msg) {
    {
      std::lock_guard<std::mutex> lock(ack_mutex_);
      ack_s_ = msg.header.stamp.toSec();
      ++acks_;
    }
    ack_cv_.notify_all();
  }

  // Lockstep: wait (wall time, bounded) until the consumer's clock is within max_lead_s of ours.
  // Before its first message the consumer counts as being at t = 0 (it needs our /clock first).
  void waitForConsumer(double sim_s) {
    if (config_.lockstep_topic.empty()) return;
    std::unique_lock<std::mutex> lock(ack_mutex_);
    if (free_running_ && acks_ == acks_when_freed_) return;  // consumer still silent
    free_running_ = false;
    const bool caught_up =
        ack_cv_.wait_for(lock, std::chrono::duration<double>(config_.lockstep_timeout_s),
                         [&] { return stop_ || sim_s - ack_s_ <= config_.max_lead_s; });
    if (!caught_up) {
      NODE_WARN(name_, "no %s within %.0f s (wall): running free until it comes",
                config_.lockstep_topic.c_str(), config_.lockstep_timeout_s);
      free_running_ = true;
      acks_when_freed_ = acks_;
    }
  }

  // Restarts the world: sim time jumps back to 0, which every node on /clock must survive.
  bool onReset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    reset_requested_ = true;
    res.success = true;
    res.message = "world '" + world_.name + "' restarts at t = 0";
    return true;
  }

  void publishStaticFrames() {
    // As realsense2_camera (publish_tf): its body frame to its optical frame.
    static_broadcaster_.sendTransform(stampedTransform(
        T_camera_link_optical(), config_.robot.camera_frame, config_.optical_frame, ros::Time(0)));
  }

  void publishRobotMarkers() {
    visualization_msgs::MarkerArray markers;
    visualization_msgs::Marker trunk;
    trunk.header.frame_id = config_.robot.base_frame;
    trunk.ns = "robot";
    trunk.id = 0;
    trunk.type = visualization_msgs::Marker::CUBE;
    trunk.pose.orientation.w = 1.0;
    trunk.frame_locked = true;  // follow base_link as it moves (the marker is latched once)
    trunk.scale.x = 0.30;       // the trunk box of the sim's fast model, 40 cm footprint with legs
    trunk.scale.y = 0.34;
    trunk.scale.z = 0.10;
    trunk.color.r = 0.2f;
    trunk.color.g = 0.4f;
    trunk.color.b = 0.9f;
    trunk.color.a = 0.8f;
    markers.markers.push_back(trunk);
    visualization_msgs::Marker plate = trunk;
    plate.header.frame_id = config_.robot.bumper_frame;
    plate.id = 1;
    plate.pose.position.x = -0.005;
    plate.scale.x = 0.01;
    plate.scale.y = 0.30;
    plate.scale.z = 0.08;
    plate.color.r = 0.9f;
    plate.color.g = 0.6f;
    plate.color.b = 0.1f;
    markers.markers.push_back(plate);
    markers_pub_.publish(markers);
  }

  void run() {
    double next_camera_s = 0.0;
    double last_command_s = -1e9;
    while (!stop_ && ros::ok()) {
      if (reset_requested_.exchange(false)) {
        sim_ = std::make_unique<sim::Simulator>(world_, config_.sim);
        camera_ = sim::RgbdCamera(cameraParams(config_));
        next_camera_s = 0.0;
        last_command_s = -1e9;
        {
          std::lock_guard<std::mutex> lock(ack_mutex_);
          ack_s_ = 0.0;  // the consumer's clock restarts with ours
        }
        NODE_WARN(name_, "world reset, sim time jumps back to 0");
      }
      applyCommand(last_command_s);
      waitForConsumer(sim_->time());
      sim_->advance(config_.step_s);
      const double t = sim_->time();
      const ros::Time stamp(t);
      rosgraph_msgs::Clock clock;
      clock.clock = stamp;
      clock_pub_.publish(clock);
      publishOdometry();
      publishBumper();
      if (t + 1e-9 >= next_camera_s) {
        publishCamera(t);
        next_camera_s = t + camera_.period_s();
      }
      if (config_.max_sim_time_s > 0.0 && t >= config_.max_sim_time_s) {
        NODE_INFO(name_, "max_sim_time_s = %.1f s reached, shutting down", config_.max_sim_time_s);
        ros::requestShutdown();
        break;
      }
    }
  }

  void applyCommand(double& last_command_s) {
    const double t = sim_->time();
    std::lock_guard<std::mutex> lock(command_mutex_);
    if (command_fresh_) {
      command_fresh_ = false;
      last_command_s = t;
      try {
        sim_->setCommand(command_);
      } catch (const std::invalid_argument& e) {
        NODE_WARN_THROTTLE(5.0, name_, "cmd_vel ignored: %s", e.what());
      }
    } else if (t - last_command_s > config_.cmd_vel_timeout_s) {
      sim_->setCommand(sim::BaseVelocity{});
    }
  }

  void publishOdometry() {
    tf2_msgs::TFMessage tf;
    for (const sim::OdometrySample& s : sim_->takeOdometrySamples()) {
      nav_msgs::Odometry odom;
      odom.header.stamp = ros::Time(s.stamp_s);
      odom.header.frame_id = config_.odom_frame;
      odom.child_frame_id = config_.robot.base_frame;
      odom.pose.pose = toPoseMsg(s.T_odom_base);
      odom.twist.twist.linear.x = s.linear_velocity_base_mps.x();
      odom.twist.twist.linear.y = s.linear_velocity_base_mps.y();
      odom.twist.twist.linear.z = s.linear_velocity_base_mps.z();
      odom.twist.twist.angular.z = s.yaw_rate_rps;
      odom_pub_.publish(odom);
      tf.transforms.push_back(stampedTransform(s.T_odom_base, config_.odom_frame,
                                               config_.robot.base_frame, odom.header.stamp));
    }
    if (!tf.transforms.empty()) tf_pub_.publish(tf);
  }

  void publishBumper() {
    for (const sim::BumperSample& s : sim_->takeBumperSamples()) {
      sensor_msgs::JointState js;
      js.header.stamp = ros::Time(s.stamp_s);
      js.name = {config_.robot.bumper_joint};
      js.position = {sim_->bumperDeflectionRad()};
      js.velocity = {0.0};
      js.effort = {s.torque_Nm};
      joint_pub_.publish(js);
    }
  }

  void publishCamera(double t) {
    const bool any = color_pub_.getNumSubscribers() + depth_pub_.getNumSubscribers() +
                         points_pub_.getNumSubscribers() + color_info_pub_.getNumSubscribers() >
                     0;
    if (!any) return;  // rendering is the sim's largest cost: only when someone listens
    meshes_.clear();
    sim_->collectSceneMeshes(meshes_);
    camera_.render(meshes_, sim_->cameraPose(), t, frame_);
    std_msgs::Header header;
    header.stamp = ros::Time(t);
    header.frame_id = config_.optical_frame;
    const auto& K = frame_.intrinsics;
    const auto info = toCameraInfo(K, header);
    color_info_pub_.publish(info);
    depth_info_pub_.publish(info);
    if (color_pub_.getNumSubscribers() > 0) {
      color_pub_.publish(toColorImage(frame_.color, K.width, K.height, header));
    }
    if (depth_pub_.getNumSubscribers() > 0) {
      depth_pub_.publish(toDepthImage(frame_.depth_m, K.width, K.height, header));
    }
    if (points_pub_.getNumSubscribers() > 0) {
      // Organised, NaN where there is no return (realsense2_camera with ordered_pc:=true),
      // so that the stack can find the depth edges in it. Shared pointer: subscribers in the
      // same nodelet manager get it without a copy.
      projectDepthImageOrganized(K, frame_.depth_m, frame_.color, organized_cloud_);
      points_pub_.publish(boost::make_shared<sensor_msgs::PointCloud2>(
          toPointCloud2(organized_cloud_, header, static_cast<std::uint32_t>(K.width),
                        static_cast<std::uint32_t>(K.height))));
    }
  }

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;
  HexapodSimSettings config_;
  world::WorldDescription world_;
  std::unique_ptr<sim::Simulator> sim_;
  sim::RgbdCamera camera_;
  RgbdFrame frame_;
  ColoredPointCloud organized_cloud_;
  std::vector<sim::ColoredMesh> meshes_;
  ros::Publisher clock_pub_, tf_pub_, odom_pub_, joint_pub_, color_pub_, color_info_pub_,
      depth_pub_, depth_info_pub_, points_pub_, markers_pub_;
  ros::Subscriber cmd_sub_, lockstep_sub_;
  std::mutex ack_mutex_;
  std::condition_variable ack_cv_;
  double ack_s_ = 0.0;      // consumer's latest clock [s]
  std::uint64_t acks_ = 0;  // messages received on the lockstep topic
  std::uint64_t acks_when_freed_ = 0;
  bool free_running_ = false;
  ros::ServiceServer reset_srv_;
  tf2_ros::StaticTransformBroadcaster static_broadcaster_;
  std::mutex command_mutex_;
  sim::BaseVelocity command_;
  bool command_fresh_ = false;
  std::atomic<bool> reset_requested_{false};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

class HexapodSim : public SettingsNodelet<HexapodSimSettings, HexapodSimNode> {};

}  // namespace haptic_exploration::nodes

PLUGINLIB_EXPORT_CLASS(haptic_exploration::nodes::HexapodSim, nodelet::Nodelet)
