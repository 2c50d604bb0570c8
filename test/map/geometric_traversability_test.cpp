#include "haptic_exploration/map/geometric_traversability.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "haptic_exploration/map/elevation_map.hpp"
#include "test_support/synthetic_scene.hpp"

namespace haptic_exploration {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

// A 5x5 layer at height 0 whose right half (x >= 2) is raised by `step`.
GridLayer<float> stepLayer(float step) {
  GridLayer<float> layer({0, 0}, 5, 5, 0.0f);
  for (int y = 0; y < 5; ++y)
    for (int x = 2; x < 5; ++x) layer[(CellIndex{x, y})] = step;
  return layer;
}

TEST(GeometricTraversability, FlatGroundIsTraversableEverywhere) {
  const auto p = geometricTraversability(GridLayer<float>({-3, 4}, 6, 3, 0.3f));
  for (const auto v : p.data()) EXPECT_EQ(v, kGeomTraversable);
  EXPECT_EQ(p.origin(), (CellIndex{-3, 4}));
}

TEST(GeometricTraversability, StepOf10cmIsTraversableAnd14cmIsAnObstacleOnBothSides) {
  const auto low = geometricTraversability(stepLayer(0.10f));
  for (const auto v : low.data()) EXPECT_EQ(v, kGeomTraversable);
  const auto high = geometricTraversability(stepLayer(0.14f));
  for (int y = 0; y < 5; ++y) {
    EXPECT_EQ(high[(CellIndex{0, y})], kGeomTraversable);
    EXPECT_EQ(high[(CellIndex{1, y})], kGeomObstacle);  // eq. (6) is symmetric: |h_a - h_b|
    EXPECT_EQ(high[(CellIndex{2, y})], kGeomObstacle);
    EXPECT_EQ(high[(CellIndex{3, y})], kGeomTraversable);
  }
}

TEST(GeometricTraversability, ThresholdOf12cmIsStrictAsEq5) {
  EXPECT_EQ(geometricTraversability(stepLayer(0.1199f))[(CellIndex{1, 2})], kGeomTraversable);
  EXPECT_EQ(geometricTraversability(stepLayer(0.1201f))[(CellIndex{1, 2})], kGeomObstacle);
  GeometricTraversabilityParams p;
  p.max_step_height_m = 0.25;  // eq. (5) with another robot's t_trav
  EXPECT_EQ(geometricTraversability(stepLayer(0.2f), p)[(CellIndex{1, 2})], kGeomTraversable);
}

TEST(GeometricTraversability, DiagonalNeighboursCount) {
  GridLayer<float> layer({0, 0}, 3, 3, 0.0f);
  layer[(CellIndex{2, 2})] = 0.5f;
  const auto p = geometricTraversability(layer);
  EXPECT_EQ(p[(CellIndex{1, 1})], kGeomObstacle);
  EXPECT_EQ(p[(CellIndex{0, 0})], kGeomTraversable);
  EXPECT_EQ(p[(CellIndex{2, 0})], kGeomTraversable);
}

TEST(GeometricTraversability, UnknownCellsAreUnknownAndUnknownNeighboursFollowThePolicy) {
  GridLayer<float> layer({0, 0}, 3, 3, 0.0f);
  layer[(CellIndex{1, 1})] = kNan;
  const auto ignore = geometricTraversability(layer);
  EXPECT_EQ(ignore[(CellIndex{1, 1})], kGeomUnknown);
  EXPECT_EQ(ignore[(CellIndex{0, 0})], kGeomTraversable);
  GeometricTraversabilityParams conservative;
  conservative.unknown_neighbours = UnknownNeighbourPolicy::kObstacle;
  const auto block = geometricTraversability(layer, conservative);
  EXPECT_EQ(block[(CellIndex{1, 1})], kGeomUnknown);
  EXPECT_EQ(block[(CellIndex{0, 0})], kGeomObstacle);
  // Outside the layer counts as unobserved too.
  const auto lone = geometricTraversability(GridLayer<float>({0, 0}, 1, 1, 0.0f), conservative);
  EXPECT_EQ(lone.data()[0], kGeomObstacle);
  EXPECT_EQ(geometricTraversability(GridLayer<float>({0, 0}, 1, 1, 0.0f)).data()[0],
            kGeomTraversable);
}

TEST(GeometricTraversability, InvalidParametersThrowNamingTheField) {
  GeometricTraversabilityParams p;
  p.max_step_height_m = -0.1;
  EXPECT_NE(p.validate().find("max_step_height_m"), std::string::npos);
  EXPECT_THROW(geometricTraversability(stepLayer(0.1f), p), std::invalid_argument);
  p.max_step_height_m = std::nan("");
  EXPECT_THROW(geometricTraversability(stepLayer(0.1f), p), std::invalid_argument);
}

ElevationMap boxWorldMap() {
  ElevationMapParams params;
  params.carving_enabled = false;
  ElevationMap map(params);
  synthetic::Scene scene;
  scene.boxes.push_back({{1.0125, -0.2125, 0.0}, {1.4125, 0.2125, 0.3}, {139, 90, 43}});
  const auto k = synthetic::intrinsics(320, 240);
  const auto T = synthetic::cameraPose({1.0, 0.0, 2.0}, 0.0, M_PI / 2);
  map.integrate(T, synthetic::render(scene, T, k), 0.0);
  return map;
}

TEST(GeometricTraversability, MapWindowUsesNeighboursBeyondTheWindow) {
  const ElevationMap map = boxWorldMap();
  CellIndex lo, hi;
  ASSERT_TRUE(map.bounds(lo, hi));
  const auto full = geometricTraversability(map, lo, hi);
  // The box edge at x = 1.0125 m falls in cell 20; a window starting at 21 must still see it.
  const CellIndex wlo{21, -10}, whi{30, 10};
  const auto window = geometricTraversability(map, wlo, whi);
  for (int y = wlo.y; y <= whi.y; ++y)
    for (int x = wlo.x; x <= whi.x; ++x)
      EXPECT_EQ(window[(CellIndex{x, y})], full[(CellIndex{x, y})]) << x << ", " << y;
  // The box rim is an obstacle, its top and the floor away from it are traversable.
  EXPECT_EQ(full[map.toIndex({1.2, 0.0})], kGeomTraversable);
  EXPECT_EQ(full[map.toIndex({1.0126, 0.0})], kGeomObstacle);
  EXPECT_EQ(full[map.toIndex({0.5, 0.0})], kGeomTraversable);
  EXPECT_THROW(geometricTraversability(map, hi, lo), std::invalid_argument);
}

TEST(GeometricTraversability, IncrementalUpdateEqualsFullRecompute) {
  ElevationMap map = boxWorldMap();
  CellIndex lo, hi;
  ASSERT_TRUE(map.bounds(lo, hi));
  auto layer = geometricTraversability(map, lo, hi);
  // A 0.2 m box appears on 4x4 cells: enough consistent points per cell to pass the outlier
  // gate; then only the changed box is updated.
  ColoredPointCloud cloud;
  cloud.resize(16 * 10);
  const Eigen::Vector3d origin(0.7, 0.5, 1.0);
  for (int i = 0; i < 16 * 10; ++i) {
    const int c = i / 10;
    const Eigen::Vector3d p(0.6375 + 0.05 * (c % 4), 0.4375 + 0.05 * (c / 4), 0.2);
    cloud.points.col(i) = (p - origin).cast<float>();
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = origin;
  const auto stats = map.integrate(T, cloud, 1.0);
  ASSERT_TRUE(stats.changed());
  const std::size_t n =
      updateGeometricTraversability(map, stats.changed_min, stats.changed_max, layer);
  EXPECT_EQ(n, 36u);  // 4x4 changed cells grown by one ring
  const auto full = geometricTraversability(map, lo, hi);
  EXPECT_EQ(layer.data(), full.data());
  EXPECT_EQ(layer[map.toIndex({0.7, 0.5})], kGeomTraversable);  // the new box's top
  EXPECT_EQ(layer[map.toIndex({0.62, 0.42})], kGeomObstacle);   // its rim
  EXPECT_EQ(updateGeometricTraversability(map, {1000, 1000}, {1001, 1001}, layer), 0u);
}

TEST(GeometricTraversability, FusedStepsOf10And14cmAreClimbableAndBlockingRespectively) {
  ElevationMapParams params;
  params.carving_enabled = false;
  ElevationMap map(params);
  synthetic::Scene scene;  // floor, a 0.10 m step at x >= 1.0125, then 0.14 m more at x >= 1.5125
  scene.boxes.push_back({{1.0125, -2.0, 0.0}, {1.5125, 2.0, 0.10}, {}});
  scene.boxes.push_back({{1.5125, -2.0, 0.0}, {4.0, 2.0, 0.24}, {}});
  const auto k = synthetic::intrinsics(320, 240);
  const auto T = synthetic::cameraPose({1.3, 0.0, 2.0}, 0.0, M_PI / 2);
  map.integrate(T, synthetic::render(scene, T, k), 0.0);
  CellIndex lo, hi;
  ASSERT_TRUE(map.bounds(lo, hi));
  const auto p = geometricTraversability(map, lo, hi);
  for (int y = -10; y <= 10; ++y) {
    for (int x = 16; x <= 24; ++x)  // around the 0.10 m edge (cell 20)
      EXPECT_EQ(p[(CellIndex{x, y})], kGeomTraversable) << x << ", " << y;
    // The 0.14 m edge lies inside cell 30, which takes the top height: the step is between
    // cells 29 and 30, and eq. (6) marks both sides of it.
    for (int x = 29; x <= 30; ++x) EXPECT_EQ(p[(CellIndex{x, y})], kGeomObstacle) << x << ", " << y;
    EXPECT_EQ(p[(CellIndex{31, y})], kGeomTraversable);
    EXPECT_EQ(p[(CellIndex{26, y})], kGeomTraversable);
    EXPECT_EQ(p[(CellIndex{34, y})], kGeomTraversable);
  }
}

}  // namespace
}  // namespace haptic_exploration

namespace haptic_exploration {
namespace {

// Three free regions in a 10 x 4 window, by hand: x 0..2 (12 cells); a lone cell at (5, 0); x 7..9
// less (7, 3) (11 cells) with (6, 3), which touches (7, 2) diagonally (12 cells). Obstacles and
// unknown cells separate them.
TEST(GroundLayer, FreeRegionsOfAtLeastMinCellsAreGround) {
  GridLayer<std::int8_t> geometric({0, 0}, 10, 4, kGeomObstacle);
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x <= 2; ++x) geometric[CellIndex{x, y}] = kGeomTraversable;
    for (int x = 7; x <= 9; ++x) geometric[CellIndex{x, y}] = kGeomTraversable;
    geometric[CellIndex{4, y}] = kGeomUnknown;
  }
  geometric[CellIndex{7, 3}] = kGeomObstacle;
  geometric[CellIndex{6, 3}] = kGeomTraversable;
  geometric[CellIndex{5, 0}] = kGeomTraversable;
  const GridLayer<std::uint8_t> g12 = groundLayer(geometric, 12);
  EXPECT_EQ(g12[(CellIndex{0, 0})], 1);
  EXPECT_EQ(g12[(CellIndex{9, 3})], 1);
  EXPECT_EQ(g12[(CellIndex{6, 3})], 1);  // joined diagonally
  EXPECT_EQ(g12[(CellIndex{5, 0})], 0);  // alone
  EXPECT_EQ(g12[(CellIndex{7, 3})], 0);  // not free
  EXPECT_EQ(g12[(CellIndex{4, 1})], 0);  // unknown
  const GridLayer<std::uint8_t> g13 = groundLayer(geometric, 13);
  EXPECT_EQ(g13[(CellIndex{0, 0})], 0);  // 12 cells
  EXPECT_EQ(g13[(CellIndex{8, 0})], 0);  // 11 + (6, 3)
  const GridLayer<std::uint8_t> g11 = groundLayer(geometric, 11);
  EXPECT_EQ(g11[(CellIndex{6, 3})], 1);
  EXPECT_EQ(groundLayer(geometric, 1)[(CellIndex{5, 0})], 1);
  EXPECT_THROW(groundLayer(geometric, 0), std::invalid_argument);
  EXPECT_EQ(kMinGroundCells, 64);  // the 0.4 m robot's footprint in 5 cm cells
}

// Unobserved regions: a 2 x 2 hole inside seen floor, a 3 x 3 one, and a 1 x 2 strip at the
// window's edge, which counts whatever its size when edge_counts is set.
TEST(LargeRegions, CountsCellsAndTheWindowEdge) {
  GridLayer<std::int8_t> geometric({-3, 5}, 12, 8, kGeomTraversable);
  const auto hole = [&](int x0, int y0, int x1, int y1) {
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) geometric[CellIndex{x, y}] = kGeomUnknown;
    }
  };
  hole(-1, 7, 0, 8);  // 4 cells
  hole(3, 8, 5, 10);  // 9 cells
  hole(8, 6, 8, 7);   // 2 cells, on the last column (x = 8)
  const GridLayer<std::uint8_t> open = largeRegions(geometric, kGeomUnknown, 5, true);
  EXPECT_EQ(open.origin(), geometric.origin());
  EXPECT_EQ(open[(CellIndex{-1, 7})], 0);
  EXPECT_EQ(open[(CellIndex{4, 9})], 1);
  EXPECT_EQ(open[(CellIndex{8, 6})], 1);  // at the edge
  EXPECT_EQ(open[(CellIndex{7, 6})], 0);  // seen floor
  const GridLayer<std::uint8_t> closed = largeRegions(geometric, kGeomUnknown, 5, false);
  EXPECT_EQ(closed[(CellIndex{8, 6})], 0);
  EXPECT_EQ(closed[(CellIndex{5, 10})], 1);
  EXPECT_EQ(largeRegions(geometric, kGeomUnknown, 10, false)[(CellIndex{5, 10})], 0);
  EXPECT_EQ(largeRegions(geometric, kGeomUnknown, 4, false)[(CellIndex{0, 8})], 1);
  // Diagonal neighbours join: the 4-cell hole and one more cell at its corner make 5.
  geometric[CellIndex{1, 9}] = kGeomUnknown;
  EXPECT_EQ(largeRegions(geometric, kGeomUnknown, 5, false)[(CellIndex{-1, 7})], 1);
  EXPECT_THROW(largeRegions(geometric, kGeomUnknown, 0, true), std::invalid_argument);
}

}  // namespace
}  // namespace haptic_exploration
