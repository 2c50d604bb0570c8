#include "haptic_exploration/exploration/reflexes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace haptic_exploration {
namespace {

constexpr double kNone = std::numeric_limits<double>::infinity();

ReflexOutput step(Reflexes& r, double t, double distance = kNone, double force = 0.0) {
  ReflexInputs in;
  in.now_s = t;
  in.obstacle_distance_m = distance;
  in.bumper_force_N = force;
  return r.update(in);
}

TEST(Reflexes, WalksForwardWithinQuarterMetreOfAnObstacleAsSection51) {
  Reflexes r;
  EXPECT_EQ(step(r, 0.0, 0.30).mode, ReflexMode::kFollowPath);
  EXPECT_FALSE(step(r, 0.1, 0.30).override_velocity);
  const ReflexOutput push = step(r, 0.2, 0.25);
  EXPECT_EQ(push.mode, ReflexMode::kPushThrough);
  EXPECT_TRUE(push.override_velocity);
  EXPECT_GT(push.command.vx_mps, 0.0);
  EXPECT_DOUBLE_EQ(push.command.yaw_rate_rps, 0.0);
}

TEST(Reflexes, PushStopsTenSecondsAfterLeavingTheVicinity) {
  Reflexes r;
  step(r, 0.0, 0.1);
  step(r, 4.0, 0.0);  // inside the obstacle
  step(r, 5.0, 0.2);  // last time in the vicinity
  EXPECT_EQ(step(r, 6.0, 0.5).mode, ReflexMode::kPushThrough);
  EXPECT_EQ(step(r, 14.9, 0.8).mode, ReflexMode::kPushThrough);
  const ReflexOutput end = step(r, 15.0, 0.9);
  EXPECT_EQ(end.mode, ReflexMode::kFollowPath);
  EXPECT_TRUE(end.request_replan);
  EXPECT_FALSE(end.override_velocity);
  EXPECT_FALSE(step(r, 15.1).request_replan);  // one-shot
}

TEST(Reflexes, ForceAboveFtravSamplesTwoSecondsThenBacksOffEight) {
  Reflexes r;
  step(r, 0.0, 0.2);
  EXPECT_EQ(step(r, 1.0, 0.1, 2.0).mode, ReflexMode::kPushThrough);  // 2 N does not exceed F_trav
  const ReflexOutput trigger = step(r, 2.0, 0.1, 2.5);
  EXPECT_EQ(trigger.mode, ReflexMode::kSampling);
  EXPECT_TRUE(trigger.sampling);  // the triggering reading is a sample too
  EXPECT_TRUE(step(r, 3.9, 0.1, 0.0).sampling);
  const ReflexOutput back = step(r, 4.0, 0.1, 3.0);
  EXPECT_EQ(back.mode, ReflexMode::kBackingOff);
  EXPECT_FALSE(back.sampling);
  EXPECT_LT(back.command.vx_mps, 0.0);
  EXPECT_EQ(step(r, 11.9, 0.1, 5.0).mode, ReflexMode::kBackingOff);  // force ignored meanwhile
  const ReflexOutput done = step(r, 12.0, 0.1);
  EXPECT_EQ(done.mode, ReflexMode::kFollowPath);
  EXPECT_TRUE(done.request_replan);
}

ReflexOutput stepTravelled(Reflexes& r, double t, double distance, double travelled_m) {
  ReflexInputs in;
  in.now_s = t;
  in.obstacle_distance_m = distance;
  in.bumper_force_N = 0.5;  // in contact, below F_trav
  in.travelled_m = travelled_m;
  return r.update(in);
}

// A push that moves the robot less than 0.1 m in 20 s (no force above F_trav: the body stalled
// beside the plate) backs off as after sampling and says so once; a push that moves goes on.
TEST(Reflexes, APushWithoutHeadwayForTwentySecondsBacksOffAndReportsTheStall) {
  Reflexes r;
  EXPECT_EQ(stepTravelled(r, 0.0, 0.2, 5.0).mode, ReflexMode::kPushThrough);
  for (double t = 1.0; t < 20.0; t += 1.0) {
    const ReflexOutput o = stepTravelled(r, t, 0.1, 5.0 + 0.004 * t);
    EXPECT_EQ(o.mode, ReflexMode::kPushThrough) << t;
    EXPECT_FALSE(o.push_stalled) << t;
  }
  const ReflexOutput stall = stepTravelled(r, 20.0, 0.1, 5.08);  // 0.08 m in 20 s
  EXPECT_EQ(stall.mode, ReflexMode::kBackingOff);
  EXPECT_TRUE(stall.push_stalled);
  EXPECT_LT(stall.command.vx_mps, 0.0);
  EXPECT_FALSE(stepTravelled(r, 20.1, 0.1, 5.08).push_stalled);  // one-shot
  EXPECT_EQ(stepTravelled(r, 28.0, 0.1, 5.5).mode, ReflexMode::kFollowPath);

  Reflexes moving;  // 0.05 m/s: 1 m per 20 s, no stall in 60 s
  for (double t = 0.0; t <= 60.0; t += 1.0) {
    const ReflexOutput o = stepTravelled(moving, t, 0.1, 0.05 * t);
    EXPECT_EQ(o.mode, ReflexMode::kPushThrough) << t;
  }
  Reflexes unknown;  // no odometry: no stall check (the Section 5.1 reflex alone)
  for (double t = 0.0; t <= 60.0; t += 1.0) {
    EXPECT_EQ(step(unknown, t, 0.1, 0.5).mode, ReflexMode::kPushThrough) << t;
  }
}

TEST(Reflexes, AHoldResumesTheBackOffWhereItStopped) {
  Reflexes r;
  step(r, 0.0, 0.1, 3.0);                                      // sampling from t = 0
  ASSERT_EQ(step(r, 2.0, 0.1).mode, ReflexMode::kBackingOff);  // backing off from t = 2
  step(r, 5.0, 0.1);  // 3 s of the 8 s done, then the robot is held for 100 s
  r.holdTimers(100.0);
  EXPECT_EQ(step(r, 105.0, 0.1).mode, ReflexMode::kBackingOff);
  EXPECT_EQ(step(r, 109.9, 0.1).mode, ReflexMode::kBackingOff);
  EXPECT_EQ(step(r, 110.0, 0.1).mode, ReflexMode::kFollowPath);
  r.holdTimers(std::nan(""));  // ignored, like a negative hold
  r.holdTimers(-5.0);
  EXPECT_EQ(r.mode(), ReflexMode::kFollowPath);
}

TEST(Reflexes, ForceTriggersSamplingEvenWithoutAnObstacleOnThePath) {
  Reflexes r;
  EXPECT_EQ(step(r, 0.0, kNone, 2.1).mode, ReflexMode::kSampling);
}

TEST(Reflexes, ClockGoingBackwardsResetsCleanly) {
  Reflexes r;
  step(r, 100.0, 0.1, 3.0);
  ASSERT_EQ(r.mode(), ReflexMode::kSampling);
  const ReflexOutput out = step(r, 5.0);
  EXPECT_TRUE(out.clock_reset);
  EXPECT_TRUE(out.request_replan);
  EXPECT_EQ(out.mode, ReflexMode::kFollowPath);
  // Timers restart from the new clock: a push at t = 6 lasts until 10 s after leaving.
  step(r, 6.0, 0.1);
  EXPECT_EQ(step(r, 15.9, kNone).mode, ReflexMode::kPushThrough);
  EXPECT_EQ(step(r, 16.0, kNone).mode, ReflexMode::kFollowPath);
}

TEST(Reflexes, MissingReadingsAreIgnoredAndBadClockThrows) {
  Reflexes r;
  EXPECT_EQ(step(r, 0.0, std::nan(""), std::nan("")).mode, ReflexMode::kFollowPath);
  EXPECT_THROW(step(r, std::nan("")), std::invalid_argument);
  EXPECT_THROW(step(r, std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_STREQ(toString(ReflexMode::kBackingOff), "backing_off");
}

TEST(ApparentObstacleDistanceOnPath, NearestObstacleCellCentreOnThePath) {
  GridLayer<std::int8_t> geometric({0, 0}, 20, 3, 1);
  geometric[CellIndex{10, 1}] = 0;
  geometric[CellIndex{15, 1}] = 0;
  geometric[CellIndex{3, 0}] = 0;  // not on the path
  std::vector<CellIndex> path;
  for (int x = 0; x < 20; ++x) path.push_back({x, 1});
  // Robot at the centre of cell (6, 1): 4 cells = 0.2 m from the centre of (10, 1).
  EXPECT_NEAR(apparentObstacleDistanceOnPath(path, geometric, 0.325, 0.075, 0.05), 0.2, 1e-12);
  EXPECT_TRUE(std::isinf(apparentObstacleDistanceOnPath({{0, 1}, {1, 1}}, geometric, 0, 0, 0.05)));
}

TEST(ReflexParams, ValidationNamesTheField) {
  ReflexParams p;
  p.traversable_force_N = 0.0;
  EXPECT_NE(p.validate().find("traversable_force_N"), std::string::npos);
  EXPECT_THROW(Reflexes{p}, std::invalid_argument);
  p = ReflexParams{};
  p.backoff_duration_s = -1.0;
  EXPECT_NE(p.validate().find("backoff_duration_s"), std::string::npos);
  p = ReflexParams{};
  p.push_stall_timeout_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(p.validate().find("push_stall_timeout_s"), std::string::npos);
  p = ReflexParams{};
  p.push_stall_distance_m = -0.1;
  EXPECT_NE(p.validate().find("push_stall_distance_m"), std::string::npos);
}

TEST(Reflexes, RaisingFtravAtRunTimeMovesTheSamplingTrigger) {
  Reflexes r;
  r.setTraversableForce(3.0);
  EXPECT_EQ(step(r, 0.0, kNone, 2.5).mode, ReflexMode::kFollowPath);  // 2.5 N no longer > F_trav
  EXPECT_EQ(step(r, 0.1, kNone, 3.1).mode, ReflexMode::kSampling);
  EXPECT_THROW(r.setTraversableForce(0.0), std::invalid_argument);
  EXPECT_EQ(r.params().traversable_force_N, 3.0);
}

}  // namespace
}  // namespace haptic_exploration
