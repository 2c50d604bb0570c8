#include "conversions.hpp"

#include <gtest/gtest.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "command_gate.hpp"
#include "haptic_exploration/exploration/explorer.hpp"

namespace haptic_exploration::nodes {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

ColoredPointCloud randomCloud(int n, std::mt19937& rng) {
  std::uniform_real_distribution<float> coord(-5.0f, 5.0f);
  std::uniform_int_distribution<int> byte(0, 255);
  ColoredPointCloud cloud;
  cloud.resize(n);
  for (int i = 0; i < n; ++i) {
    cloud.points.col(i) << coord(rng), coord(rng), coord(rng);
    cloud.colors[static_cast<std::size_t>(i)] =
        Rgb8{static_cast<std::uint8_t>(byte(rng)), static_cast<std::uint8_t>(byte(rng)),
             static_cast<std::uint8_t>(byte(rng))};
  }
  return cloud;
}

void expectSameCloud(const ColoredPointCloud& a, const ColoredPointCloud& b) {
  ASSERT_EQ(a.size(), b.size());
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (std::isnan(a.points(k, i))) {
        EXPECT_TRUE(std::isnan(b.points(k, i))) << "point " << i;
      } else {
        EXPECT_EQ(a.points(k, i), b.points(k, i)) << "point " << i;
      }
    }
    EXPECT_EQ(a.colors[static_cast<std::size_t>(i)], b.colors[static_cast<std::size_t>(i)]);
  }
}

sensor_msgs::PointField field(const std::string& name, std::uint32_t offset,
                              std::uint8_t datatype = sensor_msgs::PointField::FLOAT32) {
  sensor_msgs::PointField f;
  f.name = name;
  f.offset = offset;
  f.datatype = datatype;
  f.count = 1;
  return f;
}

TEST(PointCloud2Conversion, RoundTripKeepsPointsColoursAndNaNs) {
  std::mt19937 rng(42);
  ColoredPointCloud cloud = randomCloud(100, rng);
  cloud.points.col(7).setConstant(kNaN);
  cloud.points(2, 11) = kNaN;
  std_msgs::Header header;
  header.frame_id = "camera_color_optical_frame";
  const auto msg = toPointCloud2(cloud, header);
  EXPECT_EQ(msg.header.frame_id, "camera_color_optical_frame");
  EXPECT_EQ(msg.width, 100u);
  EXPECT_EQ(msg.height, 1u);
  EXPECT_FALSE(msg.is_dense);
  expectSameCloud(cloud, fromPointCloud2(msg));
}

TEST(PointCloud2Conversion, OrganizedCloudKeepsRowMajorOrder) {
  std::mt19937 rng(42);
  const ColoredPointCloud cloud = randomCloud(12, rng);
  const auto msg = toPointCloud2(cloud, std_msgs::Header(), 4, 3);
  EXPECT_EQ(msg.width, 4u);
  EXPECT_EQ(msg.height, 3u);
  EXPECT_EQ(msg.row_step, 4 * msg.point_step);
  EXPECT_TRUE(msg.is_dense);
  expectSameCloud(cloud, fromPointCloud2(msg));
  EXPECT_THROW(toPointCloud2(cloud, std_msgs::Header(), 5, 3), std::invalid_argument);
}

TEST(PointCloud2Conversion, ColourIsPackedAsPclRgb) {
  ColoredPointCloud cloud;
  cloud.resize(1);
  cloud.points.col(0) << 1.0f, 2.0f, 3.0f;
  cloud.colors[0] = Rgb8{0x12, 0x34, 0x56};
  const auto msg = toPointCloud2(cloud, std_msgs::Header());
  sensor_msgs::PointCloud2ConstIterator<float> rgb(msg, "rgb");
  std::uint32_t packed = 0;
  std::memcpy(&packed, &*rgb, 4);
  EXPECT_EQ(packed, 0x123456u);
}

TEST(PointCloud2Conversion, ReadsAnyFieldOrderAndUint32Rgba) {
  // A hand-built layout: rgba (uint32) first, then a padding float, then z, x, y.
  sensor_msgs::PointCloud2 msg;
  msg.fields = {field("rgba", 0, sensor_msgs::PointField::UINT32), field("intensity", 4),
                field("z", 8), field("x", 12), field("y", 16)};
  msg.point_step = 20;
  msg.width = 2;
  msg.height = 1;
  msg.row_step = 40;
  msg.data.resize(40);
  const float points[2][3] = {{1.5f, -2.0f, 0.25f}, {kNaN, kNaN, kNaN}};
  const std::uint32_t colours[2] = {0xFF102030u, 0x00ABCDEFu};
  for (int i = 0; i < 2; ++i) {
    std::uint8_t* p = msg.data.data() + 20 * i;
    std::memcpy(p, &colours[i], 4);
    std::memcpy(p + 8, &points[i][2], 4);
    std::memcpy(p + 12, &points[i][0], 4);
    std::memcpy(p + 16, &points[i][1], 4);
  }
  const ColoredPointCloud cloud = fromPointCloud2(msg);
  ASSERT_EQ(cloud.size(), 2);
  EXPECT_EQ(cloud.points.col(0), Eigen::Vector3f(1.5f, -2.0f, 0.25f));
  EXPECT_TRUE(cloud.points.col(1).array().isNaN().all());
  EXPECT_EQ(cloud.colors[0], (Rgb8{0x10, 0x20, 0x30}));
  EXPECT_EQ(cloud.colors[1], (Rgb8{0xAB, 0xCD, 0xEF}));
}

TEST(PointCloud2Conversion, CloudWithoutColourIsBlack) {
  sensor_msgs::PointCloud2 msg;
  sensor_msgs::PointCloud2Modifier modifier(msg);
  modifier.setPointCloud2FieldsByString(1, "xyz");
  modifier.resize(3);
  sensor_msgs::PointCloud2Iterator<float> x(msg, "x");
  for (int i = 0; i < 3; ++i, ++x) x[0] = x[1] = x[2] = static_cast<float>(i);
  const ColoredPointCloud cloud = fromPointCloud2(msg);
  ASSERT_EQ(cloud.size(), 3);
  EXPECT_EQ(cloud.points.col(2), Eigen::Vector3f::Constant(2.0f));
  EXPECT_EQ(cloud.colors[1], Rgb8{});
}

TEST(PointCloud2Conversion, EmptyCloudGivesEmptyCloud) {
  const auto msg = toPointCloud2(ColoredPointCloud{}, std_msgs::Header());
  EXPECT_EQ(msg.width * msg.height, 0u);
  EXPECT_EQ(fromPointCloud2(msg).size(), 0);
  sensor_msgs::PointCloud2 bare;  // no fields at all, as a silent driver may send
  EXPECT_THROW(fromPointCloud2(bare), std::invalid_argument);
}

TEST(PointCloud2Conversion, MalformedMessagesThrowInsteadOfReadingOutOfBounds) {
  std::mt19937 rng(42);
  const auto good = toPointCloud2(randomCloud(10, rng), std_msgs::Header());
  auto truncated = good;
  truncated.data.resize(good.data.size() - 1);
  EXPECT_THROW(fromPointCloud2(truncated), std::invalid_argument);
  auto no_z = good;
  no_z.fields.erase(no_z.fields.begin() + 2);
  EXPECT_THROW(fromPointCloud2(no_z), std::invalid_argument);
  auto doubles = good;
  doubles.fields[0].datatype = sensor_msgs::PointField::FLOAT64;
  EXPECT_THROW(fromPointCloud2(doubles), std::invalid_argument);
  auto outside = good;
  outside.fields[1].offset = outside.point_step - 2;
  EXPECT_THROW(fromPointCloud2(outside), std::invalid_argument);
  auto padded = good;
  padded.row_step += 4;
  EXPECT_THROW(fromPointCloud2(padded), std::invalid_argument);
  auto big_endian = good;
  big_endian.is_bigendian = true;
  EXPECT_THROW(fromPointCloud2(big_endian), std::invalid_argument);
}

TEST(GeometryConversion, IsometryRoundTripsThroughTransformAndPose) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translate(Eigen::Vector3d(u(rng), u(rng), u(rng)) * 10.0);
    T.rotate(Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized());
    EXPECT_TRUE(toIsometry(toTransformMsg(T)).isApprox(T, 1e-12));
    EXPECT_TRUE(toIsometry(toPoseMsg(T)).isApprox(T, 1e-12));
  }
}

TEST(GeometryConversion, TransformMsgHasTranslationAndHamiltonQuaternion) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(Eigen::Vector3d(1.0, 2.0, 3.0));
  T.rotate(Eigen::AngleAxisd(M_PI / 2.0, Eigen::Vector3d::UnitZ()));
  const auto msg = toTransformMsg(T);
  EXPECT_DOUBLE_EQ(msg.translation.x, 1.0);
  EXPECT_DOUBLE_EQ(msg.translation.z, 3.0);
  EXPECT_NEAR(msg.rotation.z, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(msg.rotation.w, std::sqrt(0.5), 1e-12);
}

TEST(GeometryConversion, UnnormalisedQuaternionIsNormalised) {
  geometry_msgs::Pose pose;
  pose.orientation.w = 2.0;  // a lazily written identity
  EXPECT_TRUE(toIsometry(pose).isApprox(Eigen::Isometry3d::Identity(), 1e-12));
}

TEST(OccupancyGridConversion, TraversabilityMapsToOccupancyAndBack) {
  GridLayer<float> layer(CellIndex{-3, 5}, 4, 2, 1.0f);
  layer[CellIndex{-3, 5}] = 0.0f;   // untraversable -> 100
  layer[CellIndex{-2, 5}] = kNaN;   // unknown -> -1
  layer[CellIndex{-1, 6}] = 0.25f;  // -> 75
  std_msgs::Header header;
  header.frame_id = "map";
  const auto msg = toOccupancyGrid(layer, 0.05, header);
  EXPECT_EQ(msg.info.width, 4u);
  EXPECT_EQ(msg.info.height, 2u);
  EXPECT_NEAR(msg.info.origin.position.x, -0.15, 1e-12);
  EXPECT_NEAR(msg.info.origin.position.y, 0.25, 1e-12);
  EXPECT_EQ(msg.data[0], 100);
  EXPECT_EQ(msg.data[1], -1);
  EXPECT_EQ(msg.data[2], 0);
  EXPECT_EQ(msg.data[4 + 2], 75);

  const GridLayer<float> back = fromOccupancyGrid(msg);
  EXPECT_EQ(back.origin(), layer.origin());
  ASSERT_EQ(back.width(), 4);
  ASSERT_EQ(back.height(), 2);
  for (std::size_t i = 0; i < layer.size(); ++i) {
    if (std::isnan(layer.data()[i])) {
      EXPECT_TRUE(std::isnan(back.data()[i]));
    } else {
      EXPECT_NEAR(back.data()[i], layer.data()[i], 0.005f);
    }
  }
}

TEST(OccupancyGridConversion, RejectsBadResolutionAndRotatedGrids) {
  const GridLayer<float> layer(CellIndex{0, 0}, 2, 2, 0.5f);
  EXPECT_THROW(toOccupancyGrid(layer, 0.0, std_msgs::Header()), std::invalid_argument);
  auto msg = toOccupancyGrid(layer, 0.1, std_msgs::Header());
  msg.info.origin.orientation.z = 0.3;
  EXPECT_THROW(fromOccupancyGrid(msg), std::invalid_argument);
  msg = toOccupancyGrid(layer, 0.1, std_msgs::Header());
  msg.data.pop_back();
  EXPECT_THROW(fromOccupancyGrid(msg), std::invalid_argument);
}

std_msgs::Header mapHeader() {
  std_msgs::Header header;
  header.stamp = ros::Time(12.5);
  header.frame_id = "map";
  return header;
}

TEST(PathMsg, RoundTripsWaypointsWithTheHeaderOnEveryPose) {
  const std::vector<Eigen::Vector2d> path{{0.0, 0.0}, {0.05, -1.25}, {3.5, 2.0}};
  const nav_msgs::Path msg = toPathMsg(path, mapHeader());
  ASSERT_EQ(msg.poses.size(), 3u);
  for (const auto& pose : msg.poses) {
    EXPECT_EQ(pose.header.frame_id, "map");
    EXPECT_EQ(pose.header.stamp, ros::Time(12.5));
    EXPECT_EQ(pose.pose.position.z, 0.0);
    EXPECT_EQ(pose.pose.orientation.w, 1.0);
  }
  const std::vector<Eigen::Vector2d> back = fromPathMsg(msg);
  ASSERT_EQ(back.size(), path.size());
  for (std::size_t i = 0; i < path.size(); ++i) EXPECT_EQ(back[i], path[i]);
  EXPECT_TRUE(fromPathMsg(toPathMsg({}, mapHeader())).empty());
}

TEST(CandidateMarkers, RoundTripCellsAndBlacklistThroughCellCentres) {
  std::vector<GoalCandidate> candidates(3);
  candidates[0].cell = {0, 0};
  candidates[1].cell = {-3, 7};
  candidates[1].blacklisted = true;
  candidates[2].cell = {120, -45};
  const auto msg = toCandidateMarkers(candidates, 0.05, "explore", mapHeader());
  ASSERT_EQ(msg.markers.size(), 2u);
  EXPECT_EQ(msg.markers[0].action, visualization_msgs::Marker::DELETEALL);
  EXPECT_EQ(msg.markers[1].ns, "explore");
  // Cell (-3, 7) of 5 cm cells has its centre at (-0.125, 0.375).
  EXPECT_NEAR(msg.markers[1].points[1].x, -0.125, 1e-12);
  EXPECT_NEAR(msg.markers[1].points[1].y, 0.375, 1e-12);
  const std::vector<GoalCandidate> back = fromCandidateMarkers(msg, 0.05);
  ASSERT_EQ(back.size(), 3u);
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].cell, candidates[i].cell) << i;
    EXPECT_EQ(back[i].blacklisted, candidates[i].blacklisted) << i;
  }
  EXPECT_THROW(toCandidateMarkers(candidates, 0.0, "x", mapHeader()), std::invalid_argument);
  visualization_msgs::MarkerArray wrong;
  EXPECT_THROW(fromCandidateMarkers(wrong, 0.05), std::invalid_argument);
}

TEST(MissionStatusMsg, CarriesEveryStatusFieldAndTheNodesContext) {
  ExplorerStatus s;
  s.state = ExplorerState::kFinished;
  s.reason = DecisionReason::kFinished;
  s.detail = "nothing left";
  s.has_goal = false;
  s.observed_area_m2 = 42.5;
  s.haptic_readings = 7;
  s.haptic_cells = 3;
  s.training_samples = 2;
  s.decisions = 11;
  s.samplings = 1;
  s.camera_alive = true;
  s.bumper_alive = false;
  StatusContext context;
  context.mission_time_s = 100.0;
  context.candidate_goals = 5;
  context.camera_silent_s = 0.2;
  context.bumper_silent_s = 6.0;
  const MissionStatus msg = toMissionStatus(s, context, mapHeader());
  EXPECT_EQ(msg.header.frame_id, "map");
  EXPECT_EQ(msg.state, toString(ExplorerState::kFinished));
  EXPECT_EQ(msg.reason, toString(DecisionReason::kFinished));
  EXPECT_EQ(msg.reflex, toString(ReflexMode::kFollowPath));
  EXPECT_EQ(msg.detail, "nothing left");
  EXPECT_FALSE(msg.running);
  EXPECT_TRUE(msg.finished);
  EXPECT_FALSE(msg.has_goal);
  EXPECT_EQ(msg.mission_time_s, 100.0);
  EXPECT_EQ(msg.explored_area_m2, 42.5);
  EXPECT_EQ(msg.haptic_samples, 7u);
  EXPECT_EQ(msg.haptic_cells, 3u);
  EXPECT_EQ(msg.training_samples, 2u);
  EXPECT_EQ(msg.decisions, 11u);
  EXPECT_EQ(msg.samplings, 1u);
  EXPECT_EQ(msg.candidate_goals, 5u);
  EXPECT_TRUE(msg.camera_alive);
  EXPECT_FALSE(msg.bumper_alive);
  EXPECT_EQ(msg.camera_silent_s, 0.2);
  EXPECT_EQ(msg.bumper_silent_s, 6.0);
}

TEST(CommandGate, DrivesWhileRunningThenOneZeroThenSilence) {
  CommandGate gate;
  geometry_msgs::Twist forward;
  forward.linear.x = 0.1;
  forward.angular.z = -0.3;
  ASSERT_TRUE(gate.next(true, forward));
  EXPECT_EQ(gate.next(true, forward)->linear.x, 0.1);
  const auto stop = gate.next(false, forward);  // paused: the command is ignored
  ASSERT_TRUE(stop);
  EXPECT_EQ(stop->linear.x, 0.0);
  EXPECT_EQ(stop->angular.z, 0.0);
  EXPECT_FALSE(gate.next(false, forward));  // then silent, tick after tick
  EXPECT_FALSE(gate.next(false, forward));
  EXPECT_EQ(gate.next(true, forward)->angular.z, -0.3);  // resumed
  geometry_msgs::Twist nan;
  nan.linear.x = std::numeric_limits<double>::quiet_NaN();
  const auto safe = gate.next(true, nan);
  ASSERT_TRUE(safe);
  EXPECT_EQ(safe->linear.x, 0.0);
}

}  // namespace
}  // namespace haptic_exploration::nodes
