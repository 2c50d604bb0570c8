// Runs under rostest (robot_launch.test): robot.launch alone, without drivers, as on a robot
// before realsense2_camera, the odometry and the servo driver are up.
#include <gtest/gtest.h>
#include <haptic_exploration/MissionStatus.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <string>
#include <vector>

#include "spin_until.hpp"

namespace haptic_exploration {
namespace {

TEST(RobotLaunch, StartsWithoutAnErrorPublishesTheMountsAndWaitsPaused) {
  ros::NodeHandle nh;
  // Every node's log lines as they publish them (/rosout: rostest runs no rosout aggregator).
  std::vector<std::string> lines, errors;
  bool warned_camera = false;
  const ros::Subscriber log_sub =
      nh.subscribe<rosgraph_msgs::Log>("/rosout", 100, [&](const rosgraph_msgs::Log::ConstPtr& m) {
        lines.push_back(m->name + ": " + m->msg);
        if (m->level >= rosgraph_msgs::Log::ERROR) errors.push_back(lines.back());
        warned_camera = warned_camera || m->msg.find("explorer: no cloud for") != std::string::npos;
      });
  MissionStatus status;
  std::size_t statuses = 0;
  const ros::Subscriber status_sub =
      nh.subscribe<MissionStatus>("/explorer/status", 10, [&](const MissionStatus::ConstPtr& m) {
        status = *m;
        ++statuses;
      });
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  // Wall clock: use_sim_time is false here, as on the robot.
  EXPECT_TRUE(spinUntil([&] { return statuses > 5; }, 60.0)) << "no /explorer/status";
  EXPECT_EQ(status.state, "paused");  // autostart is false on the robot
  EXPECT_TRUE(spinUntil(
      [&] {
        return buffer.canTransform("base_link", "camera_link", ros::Time(0)) &&
               buffer.canTransform("base_link", "bumper_link", ros::Time(0)) &&
               buffer.canTransform("map", "odom", ros::Time(0));
      },
      30.0))
      << "robot_frames' mounts are not on /tf_static";
  for (const char* service : {"/explorer/start", "/explorer/return_home", "/haptic_fuser/save"}) {
    EXPECT_TRUE(ros::service::waitForService(service, ros::Duration(10.0))) << service;
  }
  spinUntil([&] { return warned_camera; }, 20.0);  // the explorer warns about its camera
  EXPECT_TRUE(errors.empty()) << errors.size() << " error lines, first: " << errors.front();
  EXPECT_TRUE(warned_camera) << "the explorer did not warn about its silent camera ("
                             << lines.size() << " lines logged)";
}

}  // namespace
}  // namespace haptic_exploration

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "robot_launch_probe");
  return RUN_ALL_TESTS();
}
