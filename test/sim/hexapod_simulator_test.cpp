#include <gtest/gtest.h>

#include <cmath>

#include "sim_test_util.hpp"

namespace hs = haptic_exploration::sim;
namespace hw = haptic_exploration::world;
using sim_test::worldWith;

namespace {

// Mean body-frame velocity over `duration_s` after a spin-up, from ground truth.
Eigen::Vector3d measuredVelocity(const hs::BaseVelocity& cmd, double duration_s,
                                 hs::RobotModel model = hs::RobotModel::kFast) {
  hs::SimulatorParams params;
  params.robot_model = model;
  hs::Simulator sim(worldWith("  []\n"), params);
  sim.setCommand(cmd);
  sim.advance(1.0);
  const Eigen::Isometry3d T0 = sim.T_world_base();
  const double yaw0 = std::atan2(T0.linear()(1, 0), T0.linear()(0, 0));
  double yaw_total = 0.0, yaw_prev = yaw0;
  Eigen::Vector2d body_dist = Eigen::Vector2d::Zero();
  const int n = static_cast<int>(duration_s / 0.01);
  for (int i = 0; i < n; ++i) {
    const Eigen::Isometry3d Ta = sim.T_world_base();
    sim.advance(0.01);
    const Eigen::Isometry3d Tb = sim.T_world_base();
    const Eigen::Vector3d d = Ta.linear().transpose() * (Tb.translation() - Ta.translation());
    body_dist += d.head<2>();
    const double yaw = std::atan2(Tb.linear()(1, 0), Tb.linear()(0, 0));
    yaw_total += std::remainder(yaw - yaw_prev, 2.0 * M_PI);
    yaw_prev = yaw;
  }
  return Eigen::Vector3d(body_dist.x() / duration_s, body_dist.y() / duration_s,
                         yaw_total / duration_s);
}

}  // namespace

class HexapodModels : public ::testing::TestWithParam<hs::RobotModel> {};

// Whole gait cycles (0.8 s) so the tripod's within-cycle speed ripple averages out.
TEST_P(HexapodModels, FollowsForwardCommandWithin10Percent) {
  const Eigen::Vector3d v = measuredVelocity({0.2, 0.0, 0.0}, 2.4, GetParam());
  EXPECT_NEAR(v.x(), 0.2, 0.02);
  EXPECT_NEAR(v.y(), 0.0, 0.02);
}

TEST_P(HexapodModels, FollowsSidewaysAndTurningCommandsWithin10Percent) {
  const Eigen::Vector3d side = measuredVelocity({0.0, -0.15, 0.0}, 2.4, GetParam());
  EXPECT_NEAR(side.y(), -0.15, 0.015);
  const Eigen::Vector3d turn = measuredVelocity({0.1, 0.0, 0.5}, 2.4, GetParam());
  EXPECT_NEAR(turn.z(), 0.5, 0.05);
  EXPECT_NEAR(turn.x(), 0.1, 0.01);
}

TEST_P(HexapodModels, StandsStillAtItsWalkingHeightWithoutCommand) {
  hs::SimulatorParams params;
  params.robot_model = GetParam();
  hs::Simulator sim(worldWith("  []\n"), params);
  sim.advance(1.5);
  const Eigen::Isometry3d T = sim.T_world_base();
  EXPECT_NEAR(T.translation().head<2>().norm(), 0.0, 0.01);
  EXPECT_NEAR(T.translation().z(), params.robot.base_height_m, 0.015);
  EXPECT_GT(T.linear()(2, 2), std::cos(3.0 * M_PI / 180.0));  // level within 3 deg
}

INSTANTIATE_TEST_SUITE_P(FastAndMultibody, HexapodModels,
                         ::testing::Values(hs::RobotModel::kFast, hs::RobotModel::kMultibody),
                         [](const auto& info) {
                           return info.param == hs::RobotModel::kFast ? "fast" : "multibody";
                         });

TEST(HexapodSimulator, RobotModelParsesFromItsParameterName) {
  EXPECT_EQ(hs::robotModelFromString("fast"), hs::RobotModel::kFast);
  EXPECT_EQ(hs::robotModelFromString("multibody"), hs::RobotModel::kMultibody);
  EXPECT_THROW(hs::robotModelFromString("wheeled"), std::invalid_argument);
}

TEST(HexapodSimulator, CommandsBeyondTheLimitsAreClampedAndNanThrows) {
  hs::Simulator sim(worldWith("  []\n"));
  sim.setCommand({3.0, 0.0, 9.0});
  EXPECT_DOUBLE_EQ(sim.command().vx_mps, sim.params().max_speed_mps);
  EXPECT_DOUBLE_EQ(sim.command().yaw_rate_rps, sim.params().max_yaw_rate_radps);
  EXPECT_THROW(sim.setCommand({std::nan(""), 0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(sim.advance(-1.0), std::invalid_argument);
}

TEST(HexapodSimulator, InvalidParamsThrowNamingTheField) {
  hs::SimulatorParams params;
  params.bumper_rate_Hz = 1000.0;  // above 1 / physics_step_s
  try {
    hs::Simulator sim(worldWith("  []\n"), params);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bumper_rate_Hz"), std::string::npos) << e.what();
  }
  params = {};
  params.traction_coefficient = -1.0;
  EXPECT_NE(params.validate().find("traction_coefficient"), std::string::npos);
}

TEST(HexapodSimulator, StartsAtTheWorldStartPose) {
  const hw::WorldDescription world = hw::loadWorld("arena_indoor");
  hs::Simulator sim(world);
  const Eigen::Isometry3d T = sim.T_world_base();
  EXPECT_NEAR(T.translation().x(), world.robot_start_position_m.x(), 1e-6);
  EXPECT_NEAR(T.translation().y(), world.robot_start_position_m.y(), 1e-6);
  EXPECT_NEAR(T.translation().z(), sim.params().robot.base_height_m, 1e-6);
  EXPECT_EQ(world.sectionAt(T.translation().head<2>()), 0);
  EXPECT_TRUE(sim.T_odom_base().isApprox(Eigen::Isometry3d::Identity()));
}

TEST_P(HexapodModels, SameSeedGivesSameTrajectoryAndReadings) {
  auto run = [](std::uint32_t seed, std::vector<hs::BumperSample>& samples) {
    hs::SimulatorParams params;
    params.robot_model = GetParam();
    params.seed = seed;
    params.odom_noise_m = 0.001;
    hs::Simulator sim(hw::loadWorld("arena_indoor"), params);
    // Walk into the first curtain's doorway region and turn a little on the way.
    sim.setCommand({0.3, 0.0, 0.0});
    sim.advance(1.5);
    sim.setCommand({0.25, 0.05, 0.2});
    sim.advance(1.5);
    samples = sim.takeBumperSamples();
    return std::make_pair(sim.T_world_base(), sim.T_odom_base());
  };
  std::vector<hs::BumperSample> a, b, c;
  const auto pa = run(7, a);
  const auto pb = run(7, b);
  const auto pc = run(8, c);
  EXPECT_TRUE(pa.first.isApprox(pb.first, 0.0));
  EXPECT_TRUE(pa.second.isApprox(pb.second, 0.0));
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i].torque_Nm, b[i].torque_Nm) << i;
  // A different seed changes the sensor noise.
  ASSERT_EQ(a.size(), c.size());
  int different = 0;
  for (std::size_t i = 0; i < a.size(); ++i) different += (a[i].torque_Nm != c[i].torque_Nm);
  EXPECT_GT(different, static_cast<int>(a.size()) / 2);
  EXPECT_FALSE(pa.second.isApprox(pc.second, 1e-12));
}

TEST(HexapodSimulator, OdometryAt200HzMatchesGroundTruthWithoutDrift) {
  hs::Simulator sim(worldWith("  []\n"));
  sim.setCommand({0.2, 0.0, 0.3});
  sim.advance(2.0);
  const auto odom = sim.takeOdometrySamples();
  EXPECT_EQ(odom.size(), 400u);
  const Eigen::Isometry3d truth = sim.T_world_odom().inverse() * sim.T_world_base();
  EXPECT_TRUE(sim.T_odom_base().isApprox(truth, 1e-6));
  EXPECT_TRUE(odom.back().T_odom_base.isApprox(sim.T_odom_base(), 1e-12));
  EXPECT_NEAR(odom.back().linear_velocity_base_mps.x(), 0.2, 0.01);
  EXPECT_NEAR(odom.back().yaw_rate_rps, 0.3, 0.02);
}

// A caller that never takes a kind of sample (the headless mission reads the odometry pose from
// T_odom_base()) must not make its queue grow without limit: each keeps the newest
// kMaxQueuedSamples and counts what it drops.
TEST(HexapodSimulator, SampleQueuesAreBoundedAndKeepTheNewest) {
  hs::SimulatorParams params;
  params.odometry_rate_Hz = 300.0;  // one sample a physics step, as the bumper
  hs::Simulator sim(worldWith("  []\n"), params);
  sim.advance(8.0);  // 2400 samples of each kind
  constexpr std::size_t kMax = hs::Simulator::kMaxQueuedSamples;
  EXPECT_EQ(sim.droppedSamples(), 2 * (2400 - kMax));
  const auto odom = sim.takeOdometrySamples();
  const auto bumper = sim.takeBumperSamples();
  ASSERT_EQ(odom.size(), kMax);
  ASSERT_EQ(bumper.size(), kMax);
  EXPECT_NEAR(odom.back().stamp_s, sim.time(), 1e-9);
  EXPECT_NEAR(odom.front().stamp_s, sim.time() - (kMax - 1) / 300.0, 1e-9);
  EXPECT_NEAR(bumper.back().stamp_s, sim.time(), 1e-9);
  EXPECT_TRUE(odom.back().T_odom_base.isApprox(sim.T_odom_base(), 1e-12));
  // Taken queues start again from empty; nothing more is dropped below the bound.
  sim.advance(1.0);
  EXPECT_EQ(sim.takeOdometrySamples().size(), 300u);
  EXPECT_EQ(sim.takeBumperSamples().size(), 300u);
  EXPECT_EQ(sim.droppedSamples(), 2 * (2400 - kMax));
}

TEST(HexapodSimulator, OdometryScaleDriftStretchesTheTravelledDistance) {
  hs::SimulatorParams params;
  params.odom_scale_drift = 0.05;
  hs::Simulator sim(worldWith("  []\n"), params);
  sim.setCommand({0.2, 0.0, 0.0});
  sim.advance(3.0);
  const double truth = (sim.T_world_odom().inverse() * sim.T_world_base()).translation().x();
  EXPECT_GT(truth, 0.4);
  EXPECT_NEAR(sim.T_odom_base().translation().x(), 1.05 * truth, 1e-4);
}

TEST(HexapodSimulator, CameraLooksForwardAndSlightlyDownFrom25cm) {
  hs::Simulator sim(worldWith("  []\n"));
  const Eigen::Isometry3d T = sim.T_base_camera_optical();
  const Eigen::Vector3d optical_z_in_base = T.linear().col(2);
  EXPECT_GT(optical_z_in_base.x(), 0.9);                                      // forward
  EXPECT_NEAR(std::asin(-optical_z_in_base.z()), 15.0 * M_PI / 180.0, 1e-9);  // 15 deg down
  EXPECT_NEAR(T.linear().col(0).y(), -1.0, 1e-9);                             // x right
  EXPECT_LT(T.linear().col(1).z(), -0.9);                                     // y down
  EXPECT_NEAR(sim.cameraPose().translation().z(), 0.25, 1e-6);
}

TEST(HexapodSimulator, SceneMeshesCarryColoursAndTheCurtainDeforms) {
  hs::SimulatorParams params;
  params.include_robot_in_scene = true;
  hs::Simulator sim(
      worldWith("  - {name: box, kind: rigid, position_m: [0, 2, 0.2], size_m: [0.4, 0.4, 0.4], "
                "color_rgb: [140, 95, 55]}\n"
                "  - {name: curtain, kind: cloth, position_m: [1.0, 0, 0.33], yaw_deg: 90, "
                "size_m: [0.76, 0, 0.6], color_rgb: [110, 40, 140], mass_kg: 0.75}\n"),
      params);
  std::vector<hs::ColoredMesh> before;
  sim.collectSceneMeshes(before);
  ASSERT_EQ(before.size(), 4u);  // floor, box, curtain, robot
  for (const auto& m : before) {
    EXPECT_EQ(m.triangles.size(), 3 * m.triangle_colors.size());
    for (int i : m.triangles) ASSERT_LT(i, m.vertices_world.cols());
  }
  EXPECT_EQ(before[1].triangles.size(), 36u);
  EXPECT_EQ(before[1].triangle_colors[0], (haptic_exploration::Rgb8{140, 95, 55}));
  EXPECT_EQ(before[2].triangle_colors[0], (haptic_exploration::Rgb8{110, 40, 140}));
  EXPECT_NEAR(before[1].vertices_world.row(2).maxCoeff(), 0.4f, 1e-5f);
  sim.setCommand({0.2, 0.0, 0.0});
  sim.advance(5.5);
  std::vector<hs::ColoredMesh> after;
  sim.collectSceneMeshes(after);
  ASSERT_EQ(after.size(), 4u);
  // The curtain's bottom has been pushed beyond its rest plane x = 1.
  EXPECT_GT(after[2].vertices_world.row(0).maxCoeff(), 1.1f);
  EXPECT_NEAR(before[2].vertices_world.row(0).maxCoeff(), 1.0f, 0.01f);
}

TEST(HexapodSimulator, WalksFromTheOfficeThroughTheCurtainIntoSection2) {
  const hw::WorldDescription world = hw::loadWorld("arena_indoor");
  hs::Simulator sim(world);
  double peak = 0.0;
  std::vector<hs::BumperSample> all;
  while (sim.time() < 14.0) {
    const Eigen::Isometry3d T = sim.T_world_base();
    const double yaw = std::atan2(T.linear()(1, 0), T.linear()(0, 0));
    sim.setCommand({0.3, 0.0, -2.0 * yaw - 3.0 * T.translation().y()});
    sim.advance(0.1);
    for (const auto& s : sim.takeBumperSamples()) all.push_back(s);
  }
  peak = sim_test::maxMovingMean(all, 30);
  EXPECT_EQ(world.sectionAt(sim.T_world_base().translation().head<2>()), 1);
  EXPECT_GT(peak, 0.08);                          // the curtain was felt
  EXPECT_LT(sim_test::table4Force_N(peak), 2.0);  // and read as traversable
  EXPECT_GT(sim.clothMaxDisplacement_m("curtain_room_exit"), 0.0);
}
