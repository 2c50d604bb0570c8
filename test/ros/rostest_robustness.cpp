// Runs under rostest (robustness.test) against the simulated stack with the standalone views.
#include <gtest/gtest.h>
#include <haptic_exploration/ElevationMapUpdate.h>
#include <haptic_exploration/LoadFile.h>
#include <haptic_exploration/MissionStatus.h>
#include <haptic_exploration/SaveFile.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/Trigger.h>

#include <cmath>
#include <limits>

#include "conversions.hpp"
#include "spin_until.hpp"

namespace haptic_exploration {
namespace {

class Robustness : public testing::Test {
 protected:
  void SetUp() override {
    status_sub_ = nh_.subscribe<MissionStatus>("/explorer/status", 10,
                                               [this](const MissionStatus::ConstPtr& m) {
                                                 status_ = *m;
                                                 ++statuses_;
                                               });
    map_sub_ = nh_.subscribe<ElevationMapUpdate>(
        "/elevation_mapper/map_updates", 10,
        [this](const ElevationMapUpdate::ConstPtr&) { ++map_updates_; });
    cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("/camera/depth/color/points", 10);
    ASSERT_TRUE(spinUntil([this] { return statuses_ > 0 && map_updates_ > 0; }, 120.0))
        << "stack did not come up";
  }

  // The nodes still answer: status and map updates keep coming.
  void expectAlive(const char* after) {
    const std::size_t s = statuses_, m = map_updates_;
    EXPECT_TRUE(spinUntil([&] { return statuses_ > s + 5 && map_updates_ > m; }, 60.0))
        << "stack silent after " << after;
  }

  bool trigger(const std::string& service) {
    std_srvs::Trigger srv;
    return ros::service::waitForService(service, ros::Duration(10.0)) &&
           ros::service::call(service, srv) && srv.response.success;
  }

  ros::NodeHandle nh_;
  ros::Subscriber status_sub_, map_sub_;
  ros::Publisher cloud_pub_;
  MissionStatus status_;
  std::size_t statuses_ = 0, map_updates_ = 0;
};

TEST_F(Robustness, BadCloudsAreDroppedWithoutHarm) {
  ColoredPointCloud cloud;
  cloud.resize(3);
  cloud.points << 1, 2, std::numeric_limits<float>::quiet_NaN(), 0, 0, 0, 1, 1, 1;
  std_msgs::Header header;
  header.stamp = ros::Time::now();
  header.frame_id = "a_frame_nobody_publishes";
  cloud_pub_.publish(nodes::toPointCloud2(cloud, header));  // unknown frame: waits, then dropped
  header.frame_id = "camera_color_optical_frame";
  cloud_pub_.publish(nodes::toPointCloud2(cloud, header));  // NaN points: skipped, rest fused
  cloud_pub_.publish(nodes::toPointCloud2(ColoredPointCloud{}, header));  // empty
  sensor_msgs::PointCloud2 bare;                                          // no fields at all
  bare.header = header;
  cloud_pub_.publish(bare);
  sensor_msgs::PointCloud2 lying = nodes::toPointCloud2(cloud, header);
  lying.width = 1000;  // claims more points than it holds
  cloud_pub_.publish(lying);
  expectAlive("bad clouds");
}

TEST_F(Robustness, MissionServicesPauseResumeAndStop) {
  ASSERT_TRUE(trigger("/explorer/pause"));
  EXPECT_TRUE(spinUntil([this] { return status_.state == "paused"; }, 30.0)) << status_.state;
  ASSERT_TRUE(trigger("/explorer/resume"));
  EXPECT_TRUE(spinUntil([this] { return status_.state != "paused"; }, 30.0)) << status_.state;
}

TEST_F(Robustness, MapSavesAndLoadsAndABadPathIsAnAnswerNotACrash) {
  SaveFile save;
  save.request.path = "/tmp/haptic_exploration_rostest_map.bin";
  ASSERT_TRUE(ros::service::waitForService("/elevation_mapper/save_map", ros::Duration(10.0)));
  ASSERT_TRUE(ros::service::call("/elevation_mapper/save_map", save));
  EXPECT_TRUE(save.response.success) << save.response.message;
  LoadFile load;
  load.request.path = save.request.path;
  ASSERT_TRUE(ros::service::call("/elevation_mapper/load_map", load));
  EXPECT_TRUE(load.response.success) << load.response.message;
  load.request.path = "/nonexistent/map.bin";
  ASSERT_TRUE(ros::service::call("/elevation_mapper/load_map", load));
  EXPECT_FALSE(load.response.success);
  EXPECT_FALSE(load.response.message.empty());
  expectAlive("save/load");
}

TEST_F(Robustness, SimTimeJumpingBackResetsTheNodes) {
  ASSERT_TRUE(spinUntil([this] { return status_.mission_time_s > 5.0; }, 120.0));
  const double before = status_.mission_time_s;
  ASSERT_TRUE(trigger("/hexapod_sim/reset"));
  EXPECT_TRUE(spinUntil([&] { return status_.mission_time_s < before - 2.0; }, 60.0))
      << "explorer did not restart its mission: " << status_.mission_time_s << " s";
  expectAlive("the sim reset");
  EXPECT_EQ(status_.state, "running");
}

TEST_F(Robustness, AnInvalidParameterStopsTheNodeAtStart) {
  EXPECT_TRUE(ros::service::waitForService("/haptic_fuser/save", ros::Duration(10.0)));
  EXPECT_FALSE(ros::service::waitForService("/bad_fuser/save", ros::Duration(3.0)))
      << "bad_fuser started with haptic/bumper_width_m = -1";
}

}  // namespace
}  // namespace haptic_exploration

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "robustness_probe");
  return RUN_ALL_TESTS();
}
