// The haptic bumper against the two obstacle classes of the indoor arena: a rigid wall and a
// fabric curtain (Section 5.2). Readings go through Table 4's calibration and are compared with
// F_trav = 2 N, as the reflexes of Section 5.1 do.

#include <gtest/gtest.h>

#include "sim_test_util.hpp"

namespace hs = haptic_exploration::sim;
using sim_test::maxMovingMean;
using sim_test::table4Force_N;
using sim_test::worldWith;

namespace {
constexpr double kFTrav_N = 2.0;
}  // namespace

TEST(Bumper, RestsAtZeroTorqueInFreeSpace) {
  hs::SimulatorParams params;
  params.bumper_torque_noise_Nm = 0.0;
  hs::Simulator sim(worldWith("  []\n"), params);
  sim.setCommand({0.2, 0.0, 0.0});
  sim.advance(2.0);
  EXPECT_NEAR(sim.bumperTorqueNow(), 0.0, 0.01);
  EXPECT_NEAR(sim.bumperDeflectionRad(), 0.0, 1e-3);
}

TEST(Bumper, WallReadsAboveFtravAndTheRobotStalls) {
  // Fast model: the wall takes the whole traction force.
  hs::Simulator sim(
      worldWith("  - {name: wall, kind: rigid, position_m: [1.0, 0, 0.5], "
                "size_m: [0.1, 3, 1], color_rgb: [235, 235, 230]}\n"));
  sim.setCommand({0.2, 0.0, 0.0});
  sim.advance(5.0);  // reaches the wall after ~3.9 s
  sim.takeBumperSamples();
  const double x_before = sim.T_world_base().translation().x();
  sim.advance(2.0);  // the reflex samples for 2 s
  const auto samples = sim.takeBumperSamples();
  ASSERT_EQ(samples.size(), 600u);
  double mean = 0.0;
  for (const auto& s : samples) mean += s.torque_Nm;
  mean /= samples.size();
  EXPECT_GT(table4Force_N(mean), kFTrav_N);
  // Table 4 saturates: the wall takes the full traction push (mu m g = 14.4 N at the lever arm
  // 0.165 m is 2.4 N m), far past the last finite calibration point 0.79 N m.
  EXPECT_GT(mean, 0.79);
  EXPECT_NEAR(mean, sim.params().traction_coefficient * 2.1 * 9.81 * 0.165, 0.25);
  // Stalled: the trunk does not move although walking forward is still commanded.
  EXPECT_NEAR(sim.T_world_base().translation().x(), x_before, 0.005);
  EXPECT_LT(sim.T_world_base().translation().x() + 0.15, 0.95);  // trunk front short of the wall
}

TEST(Bumper, CurtainReadsBelowFtravAndTheRobotPassesThrough) {
  hs::Simulator sim(
      worldWith("  - {name: curtain, kind: cloth, position_m: [1.0, 0, 0.33], yaw_deg: 90, "
                "size_m: [0.76, 0, 0.6], color_rgb: [110, 40, 140], mass_kg: 0.75}\n"));
  sim.setCommand({0.2, 0.0, 0.0});
  sim.advance(3.5);  // just before contact
  sim.takeBumperSamples();
  sim.advance(3.0);  // pushing through
  const auto samples = sim.takeBumperSamples();
  double mean = 0.0, peak_force = 0.0;
  for (const auto& s : samples) {
    mean += s.torque_Nm;
    peak_force = std::max(peak_force, table4Force_N(s.torque_Nm));
  }
  mean /= samples.size();
  // The curtain is felt (it is no free space) ...
  EXPECT_GT(maxMovingMean(samples, 30), 0.08);
  EXPECT_GT(sim.clothMaxDisplacement_m("curtain"), 0.1);
  // ... but even its strongest 0.1 s stays below F_trav, and on average well below.
  EXPECT_LT(table4Force_N(maxMovingMean(samples, 30)), kFTrav_N);
  EXPECT_LT(table4Force_N(mean), 0.6 * kFTrav_N);
  sim.advance(3.0);
  // Through: the trunk's rear is past the curtain line.
  EXPECT_GT(sim.T_world_base().translation().x() - 0.15, 1.2);
  EXPECT_GT(sim.baseVelocityWorld().x(), 0.15);
}

TEST(Bumper, SamplesArriveAt300HzWithNoiseOfTheConfiguredSpread) {
  hs::SimulatorParams params;
  params.bumper_torque_noise_Nm = 0.01;
  hs::Simulator sim(worldWith("  []\n"), params);
  sim.advance(1.0);
  const auto samples = sim.takeBumperSamples();
  ASSERT_EQ(samples.size(), 300u);
  EXPECT_NEAR(samples[1].stamp_s - samples[0].stamp_s, 1.0 / 300.0, 1e-9);
  EXPECT_NEAR(samples.back().stamp_s, 1.0, 1e-9);
  double sum = 0.0, sum_sq = 0.0;
  for (const auto& s : samples) {
    sum += s.torque_Nm;
    sum_sq += s.torque_Nm * s.torque_Nm;
  }
  const double mean = sum / samples.size();
  const double stddev = std::sqrt(sum_sq / samples.size() - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.003);
  EXPECT_NEAR(stddev, 0.01, 0.002);
  EXPECT_TRUE(sim.takeBumperSamples().empty());
}

TEST(Bumper, BumperFrameIsAtThePlateFrontAheadOfTheTrunk) {
  hs::Simulator sim(worldWith("  []\n"));
  const Eigen::Isometry3d T = sim.T_base_bumper();
  EXPECT_NEAR(T.translation().x(), 0.15 + 0.035 + 0.005, 1e-6);
  EXPECT_NEAR(T.translation().y(), 0.0, 1e-6);
  EXPECT_NEAR(T.translation().z() + sim.params().robot.base_height_m, 0.09, 1e-6);  // above floor
  EXPECT_TRUE(T.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-6));
}

class BumperModels : public ::testing::TestWithParam<hs::RobotModel> {};

// The same two obstacles with either robot model; the multibody's push comes from its legs
// (motor torque and foot friction), so only the side of F_trav is asserted.
TEST_P(BumperModels, WallReadsAboveFtravAndTheRobotStalls) {
  hs::SimulatorParams params;
  params.robot_model = GetParam();
  hs::Simulator sim(worldWith("  - {name: wall, kind: rigid, position_m: [1.0, 0, 0.5], "
                              "size_m: [0.1, 3, 1], color_rgb: [235, 235, 230]}\n"),
                    params);
  sim.setCommand({0.2, 0.0, 0.0});
  sim.advance(5.0);
  sim.takeBumperSamples();
  const double x_before = sim.T_world_base().translation().x();
  sim.advance(2.0);
  const auto samples = sim.takeBumperSamples();
  double mean = 0.0;
  for (const auto& s : samples) mean += s.torque_Nm;
  mean /= samples.size();
  EXPECT_GT(table4Force_N(mean), 1.5 * kFTrav_N);
  EXPECT_NEAR(sim.T_world_base().translation().x(), x_before, 0.01);
  // The back-off reflex (Section 5.1) frees the robot and the plate returns to its preset.
  sim.setCommand({-0.1, 0.0, 0.0});
  sim.advance(2.0);
  EXPECT_LT(sim.T_world_base().translation().x(), x_before - 0.12);
  EXPECT_NEAR(sim.bumperTorqueNow(), 0.0, 0.05);
}

TEST_P(BumperModels, CurtainReadsBelowFtravAndTheRobotPassesThrough) {
  hs::SimulatorParams params;
  params.robot_model = GetParam();
  hs::Simulator sim(
      worldWith("  - {name: curtain, kind: cloth, position_m: [1.0, 0, 0.33], yaw_deg: 90, "
                "size_m: [0.76, 0, 0.6], color_rgb: [110, 40, 140], mass_kg: 0.75}\n"),
      params);
  sim.setCommand({0.2, 0.0, 0.0});
  sim.advance(3.5);
  sim.takeBumperSamples();
  sim.advance(3.0);
  const auto samples = sim.takeBumperSamples();
  double mean = 0.0;
  int in_contact = 0;
  for (const auto& s : samples) {
    if (s.torque_Nm > 0.03) {
      mean += s.torque_Nm;
      ++in_contact;
    }
  }
  mean /= std::max(1, in_contact);
  EXPECT_GT(in_contact, 150);  // felt for > 0.5 s
  EXPECT_LT(table4Force_N(mean), 0.6 * kFTrav_N);
  // The strongest 0.1 s (fast) / 0.2 s (multibody: the tripod's touchdowns shake the plate, the
  // "outlier caused by bumper motion" of Section 5.1) stays below F_trav.
  const std::size_t window = GetParam() == hs::RobotModel::kFast ? 30 : 60;
  EXPECT_GT(maxMovingMean(samples, window), 0.08);
  EXPECT_LT(table4Force_N(maxMovingMean(samples, window)), kFTrav_N);
  sim.advance(2.0);
  EXPECT_GT(sim.T_world_base().translation().x() - 0.15, 1.2);
}

INSTANTIATE_TEST_SUITE_P(FastAndMultibody, BumperModels,
                         ::testing::Values(hs::RobotModel::kFast, hs::RobotModel::kMultibody),
                         [](const auto& info) {
                           return info.param == hs::RobotModel::kFast ? "fast" : "multibody";
                         });
