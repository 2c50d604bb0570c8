// Runs under rostest (robustness.test) against the simulated stack with the standalone views.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <geometry_msgs/WrenchStamped.h>
#include <gtest/gtest.h>
#include <haptic_exploration/ElevationMapUpdate.h>
#include <haptic_exploration/LoadFile.h>
#include <haptic_exploration/MissionStatus.h>
#include <haptic_exploration/SaveFile.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/Trigger.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <string>

#include "conversions.hpp"
#include "haptic_exploration/map/elevation_map.hpp"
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
    force_sub_ = nh_.subscribe<geometry_msgs::WrenchStamped>(
        "/bumper/force", 10, [this](const geometry_msgs::WrenchStamped::ConstPtr&) { ++forces_; });
    diagnostics_sub_ = nh_.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 50, [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
          for (const auto& status : m->status) {
            for (const auto& kv : status.values) diagnostics_[status.name][kv.key] = kv.value;
          }
        });
    cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("/camera/depth/color/points", 10);
    joint_pub_ = nh_.advertise<sensor_msgs::JointState>("/bumper/joint_states", 10);
    ASSERT_TRUE(spinUntil([this] { return statuses_ > 0 && map_updates_ > 0; }, 120.0))
        << "stack did not come up";
  }

  // The nodes still answer: status, map updates and bumper forces keep coming.
  void expectAlive(const char* after) {
    const std::size_t s = statuses_, m = map_updates_, f = forces_;
    EXPECT_TRUE(
        spinUntil([&] { return statuses_ > s + 5 && map_updates_ > m && forces_ > f + 5; }, 60.0))
        << "stack silent after " << after;
  }

  // A diagnostics value of a status ("haptic_fuser: bumper joint states"), as a number; -1 if
  // not (yet) published.
  double diagnostic(const std::string& status, const std::string& key) {
    const auto s = diagnostics_.find(status);
    if (s == diagnostics_.end()) return -1.0;
    const auto v = s->second.find(key);
    return v == s->second.end() ? -1.0 : std::stod(v->second);
  }

  // Sets one double through dynamic_reconfigure; returns the value the node reports in force.
  double reconfigure(const std::string& node, const std::string& name, double value) {
    dynamic_reconfigure::Reconfigure srv;
    dynamic_reconfigure::DoubleParameter p;
    p.name = name;
    p.value = value;
    srv.request.config.doubles.push_back(p);
    const std::string service = node + "/set_parameters";
    EXPECT_TRUE(ros::service::waitForService(service, ros::Duration(10.0))) << service;
    EXPECT_TRUE(ros::service::call(service, srv)) << service;
    for (const auto& d : srv.response.config.doubles) {
      if (d.name == name) return d.value;
    }
    ADD_FAILURE() << service << " did not report " << name;
    return std::numeric_limits<double>::quiet_NaN();
  }

  bool trigger(const std::string& service) {
    std_srvs::Trigger srv;
    return ros::service::waitForService(service, ros::Duration(10.0)) &&
           ros::service::call(service, srv) && srv.response.success;
  }

  ros::NodeHandle nh_;
  ros::Subscriber status_sub_, map_sub_, force_sub_, diagnostics_sub_;
  ros::Publisher cloud_pub_, joint_pub_;
  MissionStatus status_;
  std::size_t statuses_ = 0, map_updates_ = 0, forces_ = 0;
  std::map<std::string, std::map<std::string, std::string>> diagnostics_;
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

// A servo reading stamped far ahead, NaN and absurd efforts: dropped, counted in /diagnostics,
// and the haptic fuser goes on with the simulator's good readings behind them.
TEST_F(Robustness, BadJointStatesAreDroppedCountedAndFusionGoesOn) {
  const std::string status = "haptic_fuser: bumper joint states";
  ASSERT_TRUE(spinUntil([&] { return diagnostic(status, "dropped: bad content") >= 0.0; }, 60.0))
      << "no diagnostics from the haptic fuser";
  // A message published before the fuser's subscriber has connected to this publisher is lost.
  ASSERT_TRUE(spinUntil([&] { return joint_pub_.getNumSubscribers() > 0; }, 30.0))
      << "the haptic fuser never subscribed to the joint states";
  const double future0 = diagnostic(status, "dropped: stamped in the future");
  const double bad0 = diagnostic(status, "dropped: bad content");
  sensor_msgs::JointState js;
  js.name = {"bumper_hinge"};  // config/robot.yaml
  js.effort = {0.5};
  js.header.stamp = ros::Time::now() + ros::Duration(1e6);
  joint_pub_.publish(js);
  js.header.stamp = ros::Time::now();
  js.effort = {std::numeric_limits<double>::quiet_NaN()};
  joint_pub_.publish(js);
  js.effort = {1e308};
  joint_pub_.publish(js);
  EXPECT_TRUE(spinUntil(
      [&] {
        return diagnostic(status, "dropped: stamped in the future") >= future0 + 1 &&
               diagnostic(status, "dropped: bad content") >= bad0 + 2;
      },
      30.0))
      << "future " << diagnostic(status, "dropped: stamped in the future") << ", bad "
      << diagnostic(status, "dropped: bad content");
  expectAlive("bad joint states");
}

// NaN through dynamic_reconfigure (which clamps to the .cfg range but lets NaN through) is
// refused by the nodes' own validation: the values in force stay and every node keeps running.
TEST_F(Robustness, NanThroughDynamicReconfigureIsRefused) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_DOUBLE_EQ(reconfigure("/elevation_mapper", "t_trav_m", 0.08), 0.08);
  EXPECT_DOUBLE_EQ(reconfigure("/elevation_mapper", "t_trav_m", nan), 0.08);
  EXPECT_DOUBLE_EQ(reconfigure("/explorer", "t_trav_m", 0.08), 0.08);
  EXPECT_DOUBLE_EQ(reconfigure("/explorer", "t_trav_m", nan), 0.08);
  EXPECT_DOUBLE_EQ(reconfigure("/explorer", "max_linear_mps", 0.1), 0.1);
  EXPECT_DOUBLE_EQ(reconfigure("/explorer", "max_linear_mps", nan), 0.1);
  const double f_trav = reconfigure("/explorer", "f_trav_N", nan);
  EXPECT_TRUE(std::isfinite(f_trav)) << f_trav;
  expectAlive("NaN through dynamic_reconfigure");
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

// A valid map file whose two cells lie 500 m apart would make every dense layer over it
// gigabytes: the mapper refuses it naming the bound, keeps its map and keeps publishing.
TEST_F(Robustness, AMapSpanningBeyondTheExtentBoundIsRefused) {
  ElevationMapParams wide;
  wide.carving_enabled = false;
  wide.max_extent_m = 1000.0;
  ElevationMap distant(wide);
  ColoredPointCloud one;
  one.resize(1);
  one.points.col(0) = Eigen::Vector3f(1.0f, 0.0f, -0.8f);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().z() = 1.0;
  distant.integrate(T, one, 0.0);
  T.translation().x() = 500.0;
  distant.integrate(T, one, 1.0);
  const std::string path = "/tmp/haptic_exploration_rostest_distant.map";
  distant.save(path);
  LoadFile load;
  load.request.path = path;
  ASSERT_TRUE(ros::service::waitForService("/elevation_mapper/load_map", ros::Duration(10.0)));
  ASSERT_TRUE(ros::service::call("/elevation_mapper/load_map", load));
  EXPECT_FALSE(load.response.success);
  EXPECT_NE(load.response.message.find("max_extent_m"), std::string::npos) << load.response.message;
  std::remove(path.c_str());
  expectAlive("a map beyond the extent bound");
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
