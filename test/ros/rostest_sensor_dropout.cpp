// Runs under rostest (sensor_dropout.test) against the explorer node alone. The probe plays the
// robot: static tf map -> base_link -> bumper_link and map -> test_camera, a floor cloud at 5 Hz
// and a free bumper (0 N) at 50 Hz, each of which a test can switch off. The robot never moves,
// so the goals it picks make no progress and get blacklisted one after the other.
#include <dynamic_reconfigure/Reconfigure.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Twist.h>
#include <geometry_msgs/WrenchStamped.h>
#include <gtest/gtest.h>
#include <haptic_exploration/LoadFile.h>
#include <haptic_exploration/MissionStatus.h>
#include <haptic_exploration/SaveFile.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "conversions.hpp"
#include "spin_until.hpp"

namespace haptic_exploration {
namespace {

// This test times sensor silences of a few seconds: it spins at 50 Hz, not the default 20 Hz.
template <class Pred>
bool spinUntilFast(Pred pred, double budget_wall_s) {
  return spinUntil(pred, budget_wall_s, 0.02);
}

void spinFor(double wall_s) {
  spinUntilFast([] { return false; }, wall_s);
}

geometry_msgs::TransformStamped transform(const std::string& parent, const std::string& child,
                                          double x, double y, double z) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = ros::Time::now();
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform.translation.x = x;
  t.transform.translation.y = y;
  t.transform.translation.z = z;
  t.transform.rotation.w = 1.0;
  return t;
}

/// Floor x in [0, 2], y in [-1, 1] at z = 0 (in test_camera, which sits on the map origin) and
/// a 0.5 m wall at x in [1.5, 1.6].
ColoredPointCloud floorCloud() {
  std::vector<Eigen::Vector3f> pts;
  for (float x = 0.01f; x < 2.0f; x += 0.02f) {
    for (float y = -0.99f; y < 1.0f; y += 0.02f) {
      pts.emplace_back(x, y, x >= 1.5f && x < 1.6f ? 0.5f : 0.0f);
    }
  }
  ColoredPointCloud cloud;
  cloud.resize(static_cast<Eigen::Index>(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    cloud.points.col(static_cast<Eigen::Index>(i)) = pts[i];
    cloud.colors[i] = pts[i].z() > 0.f ? Rgb8{140, 95, 55} : Rgb8{150, 150, 145};
  }
  return cloud;
}

// Every goal the explorer published since the probe started (main() subscribes).
std::set<std::pair<long, long>> g_goals;

void onGoal(const geometry_msgs::PoseStamped::ConstPtr& m) {
  g_goals.insert({std::lround(m->pose.position.x * 100), std::lround(m->pose.position.y * 100)});
}

bool moving(const geometry_msgs::Twist& t) {
  return t.linear.x != 0.0 || t.linear.y != 0.0 || t.angular.z != 0.0;
}

class SensorDropout : public testing::Test {
 protected:
  void SetUp() override {
    tf_.sendTransform(std::vector<geometry_msgs::TransformStamped>{
        transform("map", "base_link", 0.5, 0.0, 0.0),
        transform("base_link", "bumper_link", 0.25, 0.0, 0.05),
        transform("map", "test_camera", 0.0, 0.0, 0.0)});
    status_sub_ = nh_.subscribe<MissionStatus>("/explorer/status", 10,
                                               [this](const MissionStatus::ConstPtr& m) {
                                                 status_ = *m;
                                                 ++statuses_;
                                               });
    cmd_sub_ = nh_.subscribe<geometry_msgs::Twist>("/cmd_vel", 50,
                                                   [this](const geometry_msgs::Twist::ConstPtr& m) {
                                                     ++commands_;
                                                     if (moving(*m)) ++moving_commands_;
                                                   });
    log_sub_ = nh_.subscribe<rosgraph_msgs::Log>(
        "/rosout", 100, [this](const rosgraph_msgs::Log::ConstPtr& m) {
          if (m->name == "/explorer" && m->level == rosgraph_msgs::Log::WARN) {
            warnings_.push_back(m->msg);
          }
        });
    cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("/camera/depth/color/points", 2);
    force_pub_ = nh_.advertise<geometry_msgs::WrenchStamped>("/bumper/force", 50);
    std_msgs::Header header;
    header.frame_id = "test_camera";
    cloud_ = nodes::toPointCloud2(floorCloud(), header);
    cloud_timer_ = nh_.createWallTimer(ros::WallDuration(0.2), [this](const ros::WallTimerEvent&) {
      if (!camera_on_) return;
      cloud_.header.stamp = ros::Time::now();
      cloud_pub_.publish(cloud_);
    });
    force_timer_ = nh_.createWallTimer(ros::WallDuration(0.02), [this](const ros::WallTimerEvent&) {
      if (!bumper_on_) return;
      geometry_msgs::WrenchStamped w;
      w.header.stamp = ros::Time::now();
      w.header.frame_id = "bumper_link";
      force_pub_.publish(w);
    });
    ASSERT_TRUE(spinUntilFast(
        [this] {
          return statuses_ > 0 && status_.camera_alive && status_.bumper_alive &&
                 status_.decisions > 0 && status_.explored_area_m2 > 1.0;
        },
        60.0))
        << "explorer did not come up: " << status_.state << " / " << status_.detail;
  }

  // The node still answers: status keeps coming.
  void expectAlive(const char* after) {
    const std::size_t s = statuses_;
    EXPECT_TRUE(spinUntilFast([&] { return statuses_ > s + 5; }, 20.0))
        << "explorer silent after " << after;
  }

  ros::NodeHandle nh_;
  tf2_ros::StaticTransformBroadcaster tf_;
  bool warned(const std::string& text) const {
    for (const std::string& w : warnings_) {
      if (w.find(text) != std::string::npos) return true;
    }
    return false;
  }

  ros::Subscriber status_sub_, cmd_sub_, log_sub_;
  std::vector<std::string> warnings_;
  ros::Publisher cloud_pub_, force_pub_;
  ros::WallTimer cloud_timer_, force_timer_;
  sensor_msgs::PointCloud2 cloud_;
  std::atomic<bool> camera_on_{true}, bumper_on_{true};
  MissionStatus status_;
  std::size_t statuses_ = 0, commands_ = 0, moving_commands_ = 0;
};

TEST_F(SensorDropout, ASilentBumperPausesLearningWhileExplorationGoesOn) {
  bumper_on_ = false;
  ASSERT_TRUE(spinUntilFast([this] { return !status_.bumper_alive; }, 10.0))
      << "bumper silent for " << status_.bumper_silent_s << " s but reported alive";
  EXPECT_GT(status_.bumper_silent_s, 1.0);
  EXPECT_TRUE(spinUntilFast([this] { return warned("no bumper force"); }, 5.0))
      << "no warning on /rosout";
  const std::uint32_t samples = status_.haptic_samples;
  moving_commands_ = 0;
  bool probed = false;
  spinUntilFast(
      [&] {
        probed = probed || status_.reflex == "push_through" || status_.reflex == "sampling" ||
                 status_.reason == "probe_init" || status_.reason == "probe_entropy";
        return false;
      },
      3.0);
  EXPECT_EQ(status_.state, "running");
  EXPECT_TRUE(status_.camera_alive);
  EXPECT_FALSE(probed) << "probing with a dead bumper";
  EXPECT_EQ(status_.haptic_samples, samples);
  EXPECT_GT(moving_commands_, 10u) << "exploration stopped with the bumper";
  bumper_on_ = true;
  EXPECT_TRUE(spinUntilFast([this] { return status_.bumper_alive; }, 10.0));
}

TEST_F(SensorDropout, ASilentCameraStopsTheRobotUntilCloudsComeBack) {
  camera_on_ = false;
  ASSERT_TRUE(spinUntilFast([this] { return !status_.camera_alive; }, 10.0))
      << "camera silent for " << status_.camera_silent_s << " s but reported alive";
  EXPECT_TRUE(spinUntilFast([this] { return warned("no cloud for"); }, 5.0))
      << "no warning on /rosout";
  spinFor(0.3);  // commands already in flight
  const std::size_t commands = commands_;
  moving_commands_ = 0;
  spinFor(2.0);
  EXPECT_GT(commands_, commands + 10) << "cmd_vel must keep coming (zero) while the camera is out";
  EXPECT_EQ(moving_commands_, 0u) << "the robot moved blind";
  EXPECT_FALSE(status_.camera_alive);
  EXPECT_TRUE(status_.bumper_alive);
  EXPECT_EQ(status_.state, "running");
  camera_on_ = true;
  ASSERT_TRUE(spinUntilFast([this] { return status_.camera_alive; }, 10.0));
  moving_commands_ = 0;
  EXPECT_TRUE(spinUntilFast([this] { return moving_commands_ > 5; }, 10.0))
      << "the robot did not move on after the clouds came back";
}

TEST_F(SensorDropout, ThresholdsChangeLiveAndBadOnesAreRefused) {
  auto reconfigure = [](double f_trav_N) {
    dynamic_reconfigure::Reconfigure srv;
    dynamic_reconfigure::DoubleParameter p;
    p.name = "f_trav_N";
    p.value = f_trav_N;
    srv.request.config.doubles.push_back(p);
    EXPECT_TRUE(ros::service::call("/explorer/set_parameters", srv));
    for (const auto& d : srv.response.config.doubles) {
      if (d.name == "f_trav_N") return d.value;
    }
    return std::nan("");
  };
  ASSERT_TRUE(ros::service::waitForService("/explorer/set_parameters", ros::Duration(10.0)));
  const std::uint32_t area_before = static_cast<std::uint32_t>(status_.explored_area_m2 * 100);
  EXPECT_EQ(reconfigure(3.0), 3.0);
  // F_trav above the training force cap (6.34 N) would make every rigid sample passable.
  EXPECT_EQ(reconfigure(10.0), 3.0) << "an invalid F_trav was accepted";
  EXPECT_EQ(reconfigure(2.0), 2.0);
  expectAlive("reconfigure");
  // The map was not reset by the change.
  EXPECT_GE(static_cast<std::uint32_t>(status_.explored_area_m2 * 100), area_before);
}

TEST_F(SensorDropout, StateSavesAndReloadsAndABadFileIsAnAnswer) {
  const std::string path =
      "/tmp/haptic_exploration_rostest_state_" + std::to_string(::getpid()) + ".map";
  SaveFile save;
  save.request.path = path;
  ASSERT_TRUE(ros::service::waitForService("/explorer/save_state", ros::Duration(10.0)));
  ASSERT_TRUE(ros::service::call("/explorer/save_state", save));
  EXPECT_TRUE(save.response.success) << save.response.message;
  const double area = status_.explored_area_m2;
  LoadFile load;
  load.request.path = path;
  ASSERT_TRUE(ros::service::call("/explorer/load_state", load));
  EXPECT_TRUE(load.response.success) << load.response.message;
  EXPECT_NE(load.response.message.find("training samples"), std::string::npos);
  load.request.path = "/nonexistent/state.map";
  ASSERT_TRUE(ros::service::call("/explorer/load_state", load));
  EXPECT_FALSE(load.response.success);
  EXPECT_NE(load.response.message.find("/nonexistent/state.map"), std::string::npos)
      << load.response.message;
  expectAlive("save/load state");
  EXPECT_GE(status_.explored_area_m2, area - 1e-9);  // the failed load lost nothing
  std::remove(path.c_str());
  std::remove((path + ".haptic").c_str());
}

// The robot stands where the mission started: ~return_home plans from there to there, is at
// the goal at once and pauses; ~resume explores again. A goal outside the map pauses too.
TEST_F(SensorDropout, ReturnHomeAndAnOperatorGoalPauseAtTheirEnd) {
  ros::ServiceClient home = nh_.serviceClient<std_srvs::Trigger>("/explorer/return_home");
  std_srvs::Trigger call;
  ASSERT_TRUE(home.call(call));
  EXPECT_TRUE(call.response.success) << call.response.message;
  EXPECT_TRUE(spinUntilFast(
      [&] {
        return status_.state == "paused" &&
               status_.detail.find("reached the operator goal") != std::string::npos;
      },
      20.0))
      << status_.state << " / " << status_.detail;
  ros::ServiceClient resume = nh_.serviceClient<std_srvs::Trigger>("/explorer/resume");
  ASSERT_TRUE(resume.call(call));
  EXPECT_TRUE(spinUntilFast([&] { return status_.state == "running"; }, 20.0));
  ros::Publisher goal_pub = nh_.advertise<geometry_msgs::PoseStamped>("/move_base_simple/goal", 1);
  ASSERT_TRUE(spinUntilFast([&] { return goal_pub.getNumSubscribers() > 0; }, 10.0));
  geometry_msgs::PoseStamped far;
  far.header.frame_id = "map";
  far.pose.position.x = 50.0;
  far.pose.orientation.w = 1.0;
  goal_pub.publish(far);
  EXPECT_TRUE(spinUntilFast(
      [&] {
        return status_.state == "paused" &&
               status_.detail.find("operator goal not reached") != std::string::npos;
      },
      20.0))
      << status_.state << " / " << status_.detail;
  ASSERT_TRUE(resume.call(call));
}

TEST_F(SensorDropout, GoalsThatCannotBeReachedAreReplacedWithoutAHang) {
  // The robot never moves: each goal times out without progress (3 s), is blacklisted and the
  // next is taken; once all are, the explorer waits (blocked) and keeps answering.
  EXPECT_TRUE(spinUntilFast([] { return g_goals.size() >= 2; }, 30.0))
      << "only " << g_goals.size() << " goal(s): " << status_.detail;
  EXPECT_TRUE(spinUntilFast([this] { return status_.reason == "blocked"; }, 40.0))
      << status_.reason << ": " << status_.detail;
  expectAlive("every goal blacklisted");
  EXPECT_EQ(status_.state, "running");
}

}  // namespace
}  // namespace haptic_exploration

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "dropout_probe");
  ros::NodeHandle nh;  // keeps the node alive across the fixtures' handles
  const ros::Subscriber goals = nh.subscribe("/explorer/goal", 10, &haptic_exploration::onGoal);
  return RUN_ALL_TESTS();
}
