// Between the Explorer's path and its reflexes: the apparent obstacle ahead on the path that
// starts the push reflex, and which bumper readings are haptic ground truth.
#include "haptic_exploration/exploration/detail/reflex_handoff.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace haptic_exploration::detail {
namespace {

/// p_geom over x in [0, 2) m, y in [-0.5, 0.5) m at 5 cm: free, with apparent obstacle cells
/// at x in [1.5, 1.6) m.
GridLayer<std::int8_t> wallAt1p5() {
  GridLayer<std::int8_t> g({0, -10}, 40, 20, kGeomTraversable);
  for (int y = -10; y < 10; ++y) {
    g[{30, y}] = kGeomObstacle;
    g[{31, y}] = kGeomObstacle;
  }
  return g;
}

/// A straight path along y = 0 from x = 0 to 1.9 m, a point every 10 cm.
std::vector<Eigen::Vector2d> straightPath() {
  std::vector<Eigen::Vector2d> path;
  for (int i = 0; i < 20; ++i) path.emplace_back(0.025 + 0.1 * i, 0.025);
  return path;
}

TEST(ApparentObstacleAhead, IsTheDistanceToTheFirstObstaclePointWithinTheLookAhead) {
  const ElevationMap map;  // 5 cm cells
  const GridLayer<std::int8_t> g = wallAt1p5();
  const std::vector<Eigen::Vector2d> path = straightPath();
  // Robot at x = 0.9 (nearest point 0.925): the first path point in the wall is x = 1.525,
  // 0.6 m along the path and 0.625 m from the robot.
  const Eigen::Vector2d robot(0.9, 0.025);
  EXPECT_NEAR(apparentObstacleAhead(path, robot, 1.0, g, map), 0.625, 1e-12);
  // A look-ahead of 0.5 m ends before it.
  EXPECT_TRUE(std::isinf(apparentObstacleAhead(path, robot, 0.5, g, map)));
  // Past the wall nothing is ahead (points behind the nearest one do not count).
  EXPECT_TRUE(std::isinf(apparentObstacleAhead(path, Eigen::Vector2d(1.7, 0.025), 1.0, g, map)));
}

TEST(ApparentObstacleAhead, NoPathOrNoLayerIsNothingAhead) {
  const ElevationMap map;
  EXPECT_TRUE(
      std::isinf(apparentObstacleAhead({}, Eigen::Vector2d::Zero(), 1.0, wallAt1p5(), map)));
  EXPECT_TRUE(
      std::isinf(apparentObstacleAhead(straightPath(), Eigen::Vector2d::Zero(), 1.0, {}, map)));
}

TEST(HapticGroundTruth, OnlyWhilePushingOrSamplingAndInContact) {
  EXPECT_TRUE(isHapticGroundTruth(ReflexMode::kPushThrough, 0.2, 0.2));
  EXPECT_TRUE(isHapticGroundTruth(ReflexMode::kSampling, 3.0, 0.2));
  EXPECT_FALSE(isHapticGroundTruth(ReflexMode::kPushThrough, 0.19, 0.2));  // plate free
  EXPECT_FALSE(isHapticGroundTruth(ReflexMode::kFollowPath, 3.0, 0.2));
  EXPECT_FALSE(isHapticGroundTruth(ReflexMode::kBackingOff, 3.0, 0.2));
  EXPECT_TRUE(isProbing(ReflexMode::kSampling));
  EXPECT_FALSE(isProbing(ReflexMode::kBackingOff));
}

// The path to a passage (the second curtain) may cross another apparent obstacle (the first):
// the push-through reflex there is no visit of the passage.
TEST(ReflexHandoff, APassageIsVisitedWhereItIsPushedOrReached) {
  const Eigen::Vector2d goal(7.93, 0.03);
  EXPECT_TRUE(passageVisited({7.70, 0.0}, goal, 0.5, true, false));    // pushed at the passage
  EXPECT_FALSE(passageVisited({3.0, 0.0}, goal, 0.5, true, false));    // at another curtain
  EXPECT_TRUE(passageVisited({3.0, 0.0}, goal, 0.5, false, true));     // reached (the path ended)
  EXPECT_FALSE(passageVisited({7.70, 0.0}, goal, 0.5, false, false));  // still on the way
  EXPECT_TRUE(passageVisited({7.45, 0.03}, goal, 0.5, true, false));   // just within reach
}

}  // namespace
}  // namespace haptic_exploration::detail
