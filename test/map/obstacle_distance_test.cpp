#include "haptic_exploration/map/obstacle_distance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "haptic_exploration/map/geometric_traversability.hpp"

namespace haptic_exploration {
namespace {

GridLayer<std::int8_t> randomLayer(std::mt19937& rng, int w, int h, double p_obstacle,
                                   double p_unknown) {
  GridLayer<std::int8_t> layer({-7, 3}, w, h, kGeomTraversable);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (auto& v : layer.data()) {
    const double r = u(rng);
    v = r < p_obstacle ? kGeomObstacle
                       : (r < p_obstacle + p_unknown ? kGeomUnknown : kGeomTraversable);
  }
  return layer;
}

// Brute force: min over obstacle cells of the Euclidean distance between cell centres [m].
float bruteForceDistance(const GridLayer<std::int8_t>& layer, CellIndex c, double cell,
                         bool unknown_is_obstacle) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < layer.size(); ++i) {
    const std::int8_t v = layer.data()[i];
    if (v != kGeomObstacle && !(unknown_is_obstacle && v == kGeomUnknown)) continue;
    const CellIndex o = layer.cellAt(i);
    best = std::min(best, std::hypot(o.x - c.x, o.y - c.y) * cell);
  }
  return static_cast<float>(best);
}

TEST(ObstacleDistance, DistanceEqualsBruteForceOnRandomMaps) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 12; ++trial) {
    const int w = 5 + trial * 3, h = 4 + trial * 2;
    ObstacleDistanceParams params;
    params.unknown_is_obstacle = trial % 2 == 1;
    const auto layer = randomLayer(rng, w, h, 0.05 + 0.02 * trial, 0.1);
    const auto out = computeObstacleDistance(layer, 0.05, params);
    ASSERT_EQ(out.distance_m.width(), w);
    for (std::size_t i = 0; i < layer.size(); ++i) {
      const CellIndex c = layer.cellAt(i);
      const float expected = bruteForceDistance(layer, c, 0.05, params.unknown_is_obstacle);
      EXPECT_NEAR(out.distance_m.data()[i], expected, 1e-4) << "trial " << trial;
      EXPECT_EQ(out.too_close.data()[i], expected > 0.0f && expected <= 0.2f + 1e-6f ? 1 : 0);
      EXPECT_FLOAT_EQ(out.penalty.data()[i], obstaclePenalty(out.distance_m.data()[i], params));
    }
  }
}

TEST(ObstacleDistance, TooCloseRingMatchesTheRobotRadius) {
  GridLayer<std::int8_t> layer({0, 0}, 21, 21, kGeomTraversable);
  layer[(CellIndex{10, 10})] = kGeomObstacle;
  ObstacleDistanceParams params;
  params.robot_radius_m = 0.2;  // 4 cells of 5 cm
  const auto out = computeObstacleDistance(layer, 0.05, params);
  EXPECT_EQ(out.too_close[(CellIndex{10, 10})], 0);  // the obstacle itself is not "too close"
  EXPECT_EQ(out.too_close[(CellIndex{14, 10})], 1);
  EXPECT_EQ(out.too_close[(CellIndex{15, 10})], 0);
  EXPECT_EQ(out.too_close[(CellIndex{13, 13})], 0);  // sqrt(18) * 0.05 = 0.212 m
  EXPECT_EQ(out.too_close[(CellIndex{12, 13})], 1);  // sqrt(13) * 0.05 = 0.180 m
  EXPECT_NEAR(out.distance_m[(CellIndex{13, 14})], 0.25, 1e-5);
}

TEST(ObstacleDistance, PenaltyIsNonNegativeDecreasingAndZeroBeyondItsRange) {
  ObstacleDistanceParams p;
  p.penalty_weight = 2.0;
  p.penalty_range_m = 0.5;
  EXPECT_FLOAT_EQ(obstaclePenalty(0.0, p), 2.0f);
  EXPECT_FLOAT_EQ(obstaclePenalty(0.25, p), 0.5f);  // 2 * (1 - 0.5)^2
  EXPECT_FLOAT_EQ(obstaclePenalty(0.5, p), 0.0f);
  EXPECT_FLOAT_EQ(obstaclePenalty(3.0, p), 0.0f);
  EXPECT_FLOAT_EQ(obstaclePenalty(std::numeric_limits<double>::infinity(), p), 0.0f);
  float previous = obstaclePenalty(0.0, p);
  for (double d = 0.01; d < 1.0; d += 0.01) {
    const float c = obstaclePenalty(d, p);
    EXPECT_GE(c, 0.0f);
    EXPECT_LE(c, previous);
    previous = c;
  }
}

TEST(ObstacleDistance, WindowWithoutObstaclesIsInfinitelyFarAndFree) {
  GridLayer<std::int8_t> layer({0, 0}, 4, 3, kGeomTraversable);
  layer[(CellIndex{1, 1})] = kGeomUnknown;
  const auto out = computeObstacleDistance(layer, 0.05);
  for (std::size_t i = 0; i < layer.size(); ++i) {
    EXPECT_TRUE(std::isinf(out.distance_m.data()[i]));
    EXPECT_EQ(out.too_close.data()[i], 0);
    EXPECT_EQ(out.penalty.data()[i], 0.0f);
  }
  const auto empty = computeObstacleDistance(GridLayer<std::int8_t>(), 0.05);
  EXPECT_TRUE(empty.distance_m.empty());
}

TEST(ObstacleDistance, InvalidArgumentsThrowNamingTheField) {
  const GridLayer<std::int8_t> layer({0, 0}, 2, 2, kGeomTraversable);
  EXPECT_THROW(computeObstacleDistance(layer, 0.0), std::invalid_argument);
  EXPECT_THROW(computeObstacleDistance(layer, std::nan("")), std::invalid_argument);
  for (const auto& [field, mutate] :
       std::vector<std::pair<std::string, void (*)(ObstacleDistanceParams&)>>{
           {"robot_radius_m", [](ObstacleDistanceParams& p) { p.robot_radius_m = -1; }},
           {"penalty_weight", [](ObstacleDistanceParams& p) { p.penalty_weight = -1; }},
           {"penalty_range_m", [](ObstacleDistanceParams& p) { p.penalty_range_m = 0; }}}) {
    ObstacleDistanceParams p;
    mutate(p);
    try {
      computeObstacleDistance(layer, 0.05, p);
      ADD_FAILURE() << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace haptic_exploration
