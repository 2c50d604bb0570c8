// Runs under rostest (escape_mission.test) against the whole simulated stack.
#include <gtest/gtest.h>
#include <haptic_exploration/ElevationMapUpdate.h>
#include <haptic_exploration/MissionStatus.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <cmath>

#include "spin_until.hpp"

namespace haptic_exploration {
namespace {

TEST(EscapeMission, RobotWalksTheMapGrowsAndTheStackPublishesItsViews) {
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  const double budget = pnh.param("budget_wall_s", 240.0);
  // Section 1 of arena_indoor (the office) has 14 m^2 of floor: more than ~16 m^2 observed means
  // the robot went through the first curtain. The default only asks for a closed loop.
  const double min_explored_m2 = pnh.param("min_explored_m2", 5.0);
  const int min_haptic_samples = pnh.param("min_haptic_samples", 0);
  MissionStatus status;
  bool has_status = false;
  double first_area = -1.0;
  nav_msgs::Odometry odom;
  bool has_odom = false;
  std::size_t tiles = 0, full_updates = 0, paths = 0;
  std::size_t grid_cells = 0;
  auto s1 =
      nh.subscribe<MissionStatus>("/explorer/status", 10, [&](const MissionStatus::ConstPtr& m) {
        status = *m;
        if (!has_status) first_area = m->explored_area_m2;
        has_status = true;
      });
  auto s2 =
      nh.subscribe<nav_msgs::Odometry>("/odom", 10, [&](const nav_msgs::Odometry::ConstPtr& m) {
        odom = *m;
        has_odom = true;
      });
  auto s3 = nh.subscribe<ElevationMapUpdate>("/explorer/map_updates", 10,
                                             [&](const ElevationMapUpdate::ConstPtr& m) {
                                               tiles += m->tiles.size();
                                               full_updates += m->full ? 1 : 0;
                                             });
  auto s4 = nh.subscribe<nav_msgs::Path>(
      "/explorer/path", 1,
      [&](const nav_msgs::Path::ConstPtr& m) { paths += m->poses.empty() ? 0 : 1; });
  auto s5 = nh.subscribe<nav_msgs::OccupancyGrid>(
      "/explorer/traversability", 1,
      [&](const nav_msgs::OccupancyGrid::ConstPtr& m) { grid_cells = m->data.size(); });

  ASSERT_TRUE(spinUntil([&] { return has_status && has_odom; }, 90.0)) << "stack did not come up";
  EXPECT_EQ(status.state, "running");
  {
    // A subscriber that connects late gets every static frame: the simulator's camera_link ->
    // optical frame and robot_frames' mounts, also when one process (single_process) sends both.
    tf2_ros::Buffer buffer;
    tf2_ros::TransformListener listener(buffer);
    EXPECT_TRUE(spinUntil(
        [&] {
          return buffer.canTransform("base_link", "camera_color_optical_frame", ros::Time(0)) &&
                 buffer.canTransform("base_link", "bumper_link", ros::Time(0)) &&
                 buffer.canTransform("map", "odom", ros::Time(0));
        },
        20.0))
        << "a late tf listener misses static frames";
  }
  const double x0 = odom.pose.pose.position.x, y0 = odom.pose.pose.position.y;
  const bool walked = spinUntil(
      [&] {
        // The loop is closed when the robot walks on its own commands and maps what it sees.
        return std::hypot(odom.pose.pose.position.x - x0, odom.pose.pose.position.y - y0) > 0.5 &&
               status.explored_area_m2 > min_explored_m2 &&
               status.haptic_samples >= static_cast<std::uint32_t>(min_haptic_samples) &&
               paths > 0 && tiles > 0;
      },
      budget);
  ROS_INFO(
      "mission probe: sim %.1f s, explored %.2f m^2 (from %.2f), %u haptic samples, reason "
      "%s (%s), %zu tiles (%zu full updates), %zu paths, grid %zu cells",
      status.mission_time_s, status.explored_area_m2, first_area, status.haptic_samples,
      status.reason.c_str(), status.detail.c_str(), tiles, full_updates, paths, grid_cells);
  EXPECT_TRUE(walked) << "explored " << status.explored_area_m2 << " m^2 (want > "
                      << min_explored_m2 << "), " << status.haptic_samples
                      << " haptic samples, moved "
                      << std::hypot(odom.pose.pose.position.x - x0, odom.pose.pose.position.y - y0)
                      << " m";
  EXPECT_GT(full_updates, 0u);  // a new subscriber gets the whole map
  EXPECT_GT(grid_cells, 0u);
}

}  // namespace
}  // namespace haptic_exploration

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "mission_probe");
  return RUN_ALL_TESTS();
}
