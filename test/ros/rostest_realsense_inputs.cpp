// Runs under rostest (realsense_inputs.test): the robot stack's front end fed the messages the
// real drivers publish, as robot.launch runs it on the hexapod. The probe plays the drivers:
// realsense2_camera's aligned depth (16UC1, millimetres), rgb8 colour and camera_info of a flat
// floor seen from the D435 mount with 1 % stereo mismatches, its camera_link -> optical frame,
// the same floor as an organised xyz-only PointCloud2 for a second mapper on cloud input,
// odometry's odom -> base_link, and the bumper servo's JointState. The stack's robot_frames
// publishes the mounts; nothing else provides a frame.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "conversions.hpp"
#include "haptic_exploration/robot/robot_description.hpp"
#include "spin_until.hpp"

namespace haptic_exploration {
namespace {

// The probe's timers fire once per spin: spin at 200 Hz so the 50 Hz bumper keeps its rate.
template <class Pred>
bool spinFast(Pred pred, double budget_wall_s) {
  return spinUntil(pred, budget_wall_s, 0.005);
}

constexpr int kWidth = 160;
constexpr int kHeight = 120;
constexpr double kFx = 80.0;  // ~90 deg horizontal field of view, as the D435's depth
constexpr double kCx = 79.5;
constexpr double kCy = 59.5;

geometry_msgs::TransformStamped stamped(const Eigen::Isometry3d& T, const std::string& parent,
                                        const std::string& child) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = ros::Time::now();
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform = nodes::toTransformMsg(T);
  return t;
}

// A stereo mismatch every kMismatchStepU-th pixel of every kMismatchStepV-th row (1 % of the
// view, as the D435 model's): depth kMismatchScale of the true one, so the point lies 0.15 m
// above the floor, above t_trav (0.12 m). Always the same pixels: the probe repeats one frame.
constexpr int kMismatchStepU = 11;
constexpr int kMismatchStepV = 9;
constexpr double kMismatchScale = 0.4;

bool mismatched(int u, int v) { return u % kMismatchStepU == 5 && v % kMismatchStepV == 4; }

// The floor (z = 0 in odom) as the mounted camera sees it: depth along the optical axis [mm],
// with the mismatches.
std::vector<std::uint16_t> floorDepthMm(const Eigen::Isometry3d& T_odom_optical) {
  std::vector<std::uint16_t> depth(kWidth * kHeight, 0);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const Eigen::Vector3d ray((u - kCx) / kFx, (v - kCy) / kFx, 1.0);  // z = 1 in optical
      const Eigen::Vector3d d = T_odom_optical.linear() * ray;
      if (d.z() >= -1e-6) continue;  // above the horizon
      const double z = -T_odom_optical.translation().z() / d.z();
      if (z > 3.5) continue;  // beyond the range the map takes
      const double returned = mismatched(u, v) ? kMismatchScale * z : z;
      depth[v * kWidth + u] = static_cast<std::uint16_t>(std::lround(returned * 1000.0));
    }
  }
  return depth;
}

class RealsenseInputs : public testing::Test {
 protected:
  void SetUp() override {
    T_odom_base_.translation() = Eigen::Vector3d(0.0, 0.0, robot_.base_height_m);
    // What the drivers publish as static frames: odometry standing still, realsense's optical.
    static_tf_.sendTransform(std::vector<geometry_msgs::TransformStamped>{
        stamped(T_odom_base_, "odom", "base_link"),
        stamped(T_camera_link_optical(), "camera_link", "camera_color_optical_frame")});
    diagnostics_sub_ = nh_.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 50, [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
          for (const auto& s : m->status) diagnostics_[s.name] = s;
        });
    grid_sub_ = nh_.subscribe<nav_msgs::OccupancyGrid>(
        "/elevation_mapper/traversability", 2,
        [this](const nav_msgs::OccupancyGrid::ConstPtr& m) { grid_ = *m; });
    cloud_grid_sub_ = nh_.subscribe<nav_msgs::OccupancyGrid>(
        "/cloud_mapper/traversability", 2,
        [this](const nav_msgs::OccupancyGrid::ConstPtr& m) { cloud_grid_ = *m; });
    force_sub_ = nh_.subscribe<geometry_msgs::WrenchStamped>(
        "/bumper/force", 100,
        [this](const geometry_msgs::WrenchStamped::ConstPtr& m) { last_force_ = *m; });
    depth_pub_ = nh_.advertise<sensor_msgs::Image>("/camera/aligned_depth_to_color/image_raw", 2);
    info_pub_ =
        nh_.advertise<sensor_msgs::CameraInfo>("/camera/aligned_depth_to_color/camera_info", 2);
    color_pub_ = nh_.advertise<sensor_msgs::Image>("/camera/color/image_raw", 2);
    cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("/camera/depth/color/points", 2);
    joint_pub_ = nh_.advertise<sensor_msgs::JointState>("/bumper/joint_states", 50);
    buildMessages();
    camera_timer_ = nh_.createWallTimer(ros::WallDuration(0.2), [this](const ros::WallTimerEvent&) {
      const ros::Time now = ros::Time::now();
      depth_.header.stamp = info_.header.stamp = now;
      color_.header.stamp = now + ros::Duration(0.003);  // a frameset's streams differ by ms
      cloud_.header.stamp = now;
      depth_pub_.publish(depth_);
      info_pub_.publish(info_);
      color_pub_.publish(color_);
      cloud_pub_.publish(cloud_);
    });
    joint_timer_ = nh_.createWallTimer(ros::WallDuration(0.02), [this](const ros::WallTimerEvent&) {
      sensor_msgs::JointState js;
      js.header.stamp = ros::Time::now();
      // A servo driver lists every joint it drives; the stack picks robot.yaml's bumper_joint.
      js.name = {"camera_tilt", robot_.bumper_joint};
      js.position = {0.0, 0.0};
      js.velocity = {0.0, 0.0};
      js.effort = {0.05, 0.34};  // Table 4: 0.34 N m -> 2.02 N
      joint_pub_.publish(js);
    });
  }

  void buildMessages() {
    const Eigen::Isometry3d T_odom_optical =
        T_odom_base_ * robot_.T_base_camera_link() * T_camera_link_optical();
    const std::vector<std::uint16_t> mm = floorDepthMm(T_odom_optical);
    depth_.header.frame_id = "camera_color_optical_frame";
    depth_.width = kWidth;
    depth_.height = kHeight;
    depth_.encoding = "16UC1";
    depth_.is_bigendian = 0;
    depth_.step = kWidth * 2;
    depth_.data.resize(mm.size() * 2);
    std::memcpy(depth_.data.data(), mm.data(), depth_.data.size());
    color_ = depth_;
    color_.encoding = "rgb8";
    color_.step = kWidth * 3;
    color_.data.assign(kWidth * kHeight * 3, 140);
    info_.header.frame_id = depth_.header.frame_id;
    info_.width = kWidth;
    info_.height = kHeight;
    info_.distortion_model = "plumb_bob";
    info_.D.assign(5, 0.0);
    info_.K = {kFx, 0.0, kCx, 0.0, kFx, kCy, 0.0, 0.0, 1.0};
    info_.P = {kFx, 0.0, kCx, 0.0, 0.0, kFx, kCy, 0.0, 0.0, 0.0, 1.0, 0.0};
    info_.R = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
    // The same floor as an organised xyz-only cloud (realsense with ordered_pc:=true, without
    // the colour stream): NaN where there is no return.
    std::vector<Eigen::Vector3f> points;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (int v = 0; v < kHeight; ++v) {
      for (int u = 0; u < kWidth; ++u) {
        const double z = mm[v * kWidth + u] / 1000.0;
        points.push_back(z > 0.0 ? Eigen::Vector3f((u - kCx) / kFx * z, (v - kCy) / kFx * z, z)
                                 : Eigen::Vector3f(nan, nan, nan));
      }
    }
    cloud_.header.frame_id = depth_.header.frame_id;
    sensor_msgs::PointCloud2Modifier modifier(cloud_);
    modifier.setPointCloud2FieldsByString(1, "xyz");
    modifier.resize(points.size());
    cloud_.width = kWidth;
    cloud_.height = kHeight;
    cloud_.row_step = kWidth * cloud_.point_step;
    cloud_.is_dense = false;
    sensor_msgs::PointCloud2Iterator<float> x(cloud_, "x"), y(cloud_, "y"), z(cloud_, "z");
    for (const Eigen::Vector3f& p : points) {
      *x = p.x();
      *y = p.y();
      *z = p.z();
      ++x, ++y, ++z;
    }
  }

  int freeCells() const { return freeCells(grid_); }
  static int freeCells(const nav_msgs::OccupancyGrid& grid) {
    return static_cast<int>(std::count(grid.data.begin(), grid.data.end(), 0));
  }
  // Cells more likely untraversable than not (occupancy > 50).
  static int blockedCells(const nav_msgs::OccupancyGrid& grid) {
    return static_cast<int>(
        std::count_if(grid.data.begin(), grid.data.end(), [](std::int8_t o) { return o > 50; }));
  }
  const diagnostic_msgs::DiagnosticStatus* status(const std::string& name) const {
    const auto it = diagnostics_.find(name);
    return it == diagnostics_.end() ? nullptr : &it->second;
  }
  static std::string value(const diagnostic_msgs::DiagnosticStatus& s, const std::string& key) {
    for (const auto& kv : s.values) {
      if (kv.key == key) return kv.value;
    }
    return {};
  }

  ros::NodeHandle nh_;
  RobotDescription robot_;  // config/robot.yaml holds the defaults
  Eigen::Isometry3d T_odom_base_ = Eigen::Isometry3d::Identity();
  tf2_ros::StaticTransformBroadcaster static_tf_;
  sensor_msgs::Image depth_, color_;
  sensor_msgs::CameraInfo info_;
  sensor_msgs::PointCloud2 cloud_;
  ros::Publisher depth_pub_, info_pub_, color_pub_, cloud_pub_, joint_pub_;
  ros::Subscriber diagnostics_sub_, grid_sub_, cloud_grid_sub_, force_sub_;
  ros::WallTimer camera_timer_, joint_timer_;
  std::map<std::string, diagnostic_msgs::DiagnosticStatus> diagnostics_;
  nav_msgs::OccupancyGrid grid_, cloud_grid_;
  geometry_msgs::WrenchStamped last_force_;
};

// The cloud mapper's warnings about colourless clouds over the whole run (main() subscribes
// before the first test: the warning comes with the first cloud).
int g_colourless_warnings = 0;

void onLog(const rosgraph_msgs::Log::ConstPtr& m) {
  if (m->name == "/cloud_mapper" && m->msg.find("no rgb field") != std::string::npos) {
    ++g_colourless_warnings;
  }
}

// The warning comes once, with the first cloud: /rosout must be connected to the cloud mapper
// before a test publishes one, or it is lost. True once the master lists /cloud_mapper among the
// publishers of /rosout and `sub` has a link to each of them (this node's own included).
bool logConnectedToCloudMapper(const ros::Subscriber& sub) {
  XmlRpc::XmlRpcValue request, response, payload;
  request[0] = ros::this_node::getName();
  if (!ros::master::execute("getSystemState", request, response, payload, false)) return false;
  XmlRpc::XmlRpcValue& publishers = payload[0];
  for (int i = 0; i < publishers.size(); ++i) {
    if (std::string(publishers[i][0]) != "/rosout") continue;
    XmlRpc::XmlRpcValue& nodes = publishers[i][1];
    bool listed = false;
    for (int k = 0; k < nodes.size(); ++k)
      listed = listed || std::string(nodes[k]) == "/cloud_mapper";
    return listed && sub.getNumPublishers() >= static_cast<std::uint32_t>(nodes.size());
  }
  return false;
}

TEST_F(RealsenseInputs, TheStackPublishesTheMountsOfTheRobotDescription) {
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  ASSERT_TRUE(spinFast(
      [&] {
        return buffer.canTransform("base_link", "camera_link", ros::Time(0)) &&
               buffer.canTransform("base_link", "bumper_link", ros::Time(0)) &&
               buffer.canTransform("map", "odom", ros::Time(0));
      },
      20.0))
      << "robot_frames did not publish the mounts on /tf_static";
  const Eigen::Isometry3d camera =
      nodes::toIsometry(buffer.lookupTransform("base_link", "camera_link", ros::Time(0)).transform);
  EXPECT_TRUE(camera.isApprox(robot_.T_base_camera_link(), 1e-9));
  const Eigen::Isometry3d bumper =
      nodes::toIsometry(buffer.lookupTransform("base_link", "bumper_link", ros::Time(0)).transform);
  EXPECT_TRUE(bumper.isApprox(robot_.T_base_bumper(0.0), 1e-9));
  const Eigen::Isometry3d map_odom =
      nodes::toIsometry(buffer.lookupTransform("map", "odom", ros::Time(0)).transform);
  EXPECT_TRUE(map_odom.isApprox(Eigen::Isometry3d::Identity(), 1e-12));
}

TEST_F(RealsenseInputs, AlignedDepthInMillimetresMapsTheFloor) {
  // The floor ahead: 0.4 m to 3.5 m in the 90 deg view is several m^2 of 5 cm cells.
  ASSERT_TRUE(spinFast([&] { return freeCells() > 1000; }, 30.0))
      << "the depth-input mapper's traversability has " << freeCells() << " free cells";
  EXPECT_NEAR(grid_.info.resolution, 0.05, 1e-6);
  ASSERT_TRUE(spinFast(
      [&] {
        const auto* s = status("elevation_mapper: camera");
        return s != nullptr && s->level == diagnostic_msgs::DiagnosticStatus::OK;
      },
      20.0))
      << "no OK camera diagnostics from the depth-input mapper";
  const auto* map = status("elevation_mapper: map");
  ASSERT_NE(map, nullptr);
  EXPECT_EQ(value(*map, "camera frames dropped"), "0");
}

TEST_F(RealsenseInputs, AColourlessCloudMapsGeometryAndIsWarnedAboutOnce) {
  ASSERT_TRUE(spinFast(
      [&] {
        const auto* s = status("cloud_mapper: map");
        return s != nullptr && std::stoi(s->message) > 1000;
      },
      30.0))
      << "the cloud-input mapper mapped nothing from an xyz-only cloud";
  spinFast([] { return false; }, 2.0);  // more clouds: still one warning
  EXPECT_EQ(g_colourless_warnings, 1);
}

TEST_F(RealsenseInputs, StereoMismatchesLeaveNoPhantomObstaclesOnEitherInput) {
  // Both mappers take the mismatches out (DepthEdgeFilter): the aligned depth always, the
  // cloud because it is organised. Left in, each is a point 0.15 m above the floor in every
  // frame, at the same place.
  ASSERT_TRUE(
      spinFast([&] { return freeCells(grid_) > 1000 && freeCells(cloud_grid_) > 1000; }, 30.0))
      << "free cells: depth input " << freeCells(grid_) << ", cloud input "
      << freeCells(cloud_grid_);
  spinFast([] { return false; }, 3.0);  // 15 more frames
  EXPECT_EQ(blockedCells(grid_), 0) << "the depth-input mapper";
  EXPECT_EQ(blockedCells(cloud_grid_), 0) << "the cloud-input mapper";
}

TEST_F(RealsenseInputs, TheBumperServosJointStateGivesTable4Forces) {
  ASSERT_TRUE(spinFast([&] { return last_force_.header.stamp.toSec() > 0.0; }, 20.0));
  EXPECT_NEAR(last_force_.wrench.force.x, 2.02, 1e-6);
  EXPECT_EQ(last_force_.header.frame_id, robot_.bumper_frame);
  ASSERT_TRUE(spinFast(
      [&] {
        const auto* s = status("haptic_fuser: bumper pose");
        return s != nullptr && value(*s, "haptic cells") != "" &&
               std::stoi(value(*s, "haptic cells")) > 0;
      },
      20.0))
      << "the haptic fuser fused nothing at bumper_link";
  const auto* joints = status("haptic_fuser: bumper joint states");
  ASSERT_NE(joints, nullptr);
  EXPECT_EQ(joints->level, diagnostic_msgs::DiagnosticStatus::OK) << joints->message;
}

TEST_F(RealsenseInputs, AStaleCameraShowsInDiagnostics) {
  ASSERT_TRUE(spinFast(
      [&] {
        const auto* s = status("elevation_mapper: camera");
        return s != nullptr && s->level == diagnostic_msgs::DiagnosticStatus::OK;
      },
      30.0));
  camera_timer_.stop();
  EXPECT_TRUE(spinFast(
      [&] {
        const auto* s = status("elevation_mapper: camera");
        return s != nullptr && s->level >= diagnostic_msgs::DiagnosticStatus::WARN;
      },
      20.0))
      << "a silent camera still reads OK in /diagnostics";
}

}  // namespace
}  // namespace haptic_exploration

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "realsense_probe");
  ros::NodeHandle nh;
  const ros::Subscriber log_sub = nh.subscribe("/rosout", 500, &haptic_exploration::onLog);
  const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(20.0);
  while (!haptic_exploration::logConnectedToCloudMapper(log_sub) &&
         ros::WallTime::now() < give_up) {
    ros::spinOnce();
    ros::WallDuration(0.05).sleep();
  }
  return RUN_ALL_TESTS();
}
