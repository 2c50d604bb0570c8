#include "haptic_exploration/map/elevation_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "haptic_exploration/common/atomic_file.hpp"
#include "test_support/synthetic_scene.hpp"

namespace haptic_exploration {
namespace {

using synthetic::Box;
using synthetic::Scene;

constexpr double kPi = 3.14159265358979323846;

ElevationMapParams withoutCarving() {
  ElevationMapParams p;
  p.carving_enabled = false;
  return p;
}

std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + "elevation_map_test_" + name;
}

std::vector<unsigned char> readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeFile(const std::string& path, const std::vector<unsigned char>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

// A cloud of the given map-frame points as seen by a sensor at `origin` with identity rotation.
ColoredPointCloud cloudFrom(const std::vector<Eigen::Vector3d>& points_map,
                            const Eigen::Vector3d& origin, Rgb8 color = {10, 20, 30}) {
  ColoredPointCloud cloud;
  cloud.resize(static_cast<Eigen::Index>(points_map.size()));
  for (std::size_t i = 0; i < points_map.size(); ++i) {
    cloud.points.col(static_cast<Eigen::Index>(i)) = (points_map[i] - origin).cast<float>();
    cloud.colors[i] = color;
  }
  return cloud;
}

Eigen::Isometry3d at(const Eigen::Vector3d& origin) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = origin;
  return T;
}

void integrateViews(ElevationMap& map, const Scene& scene,
                    const std::vector<Eigen::Isometry3d>& poses, int repeat = 1, double t0 = 0.0) {
  const auto k = synthetic::intrinsics(320, 240);
  double t = t0;
  for (int r = 0; r < repeat; ++r)
    for (const auto& T : poses) map.integrate(T, synthetic::render(scene, T, k), t += 0.5);
}

// Heights of the cells lying wholly on one surface of the scene must be within tol of it.
// Returns how many cells were checked.
int expectHeightsMatch(const ElevationMap& map, const Scene& scene, double tol) {
  int checked = 0;
  const double h = 0.5 * map.resolution() - 1e-6;
  map.forEachCell([&](CellIndex c, const ElevationCell& cell) {
    const Eigen::Vector2d m = map.cellCenter(c);
    const double truth = scene.topHeight(m.x(), m.y());
    for (const double dx : {-h, h})
      for (const double dy : {-h, h})
        if (scene.topHeight(m.x() + dx, m.y() + dy) != truth) return;  // straddles an edge
    ++checked;
    EXPECT_NEAR(cell.height_m, truth, tol) << "cell (" << c.x << ", " << c.y << ")";
  });
  return checked;
}

std::vector<Eigen::Isometry3d> topDownViews() {
  return {synthetic::cameraPose({1.5, 0.0, 2.0}, 0.0, kPi / 2),
          synthetic::cameraPose({1.0, 0.5, 2.0}, 0.0, kPi / 2)};
}

TEST(ElevationMap, FlatFloorSeenFromARobotCameraIsWithin1cm) {
  ElevationMap map(withoutCarving());
  Scene scene;
  integrateViews(map, scene, {synthetic::cameraPose({0.0, 0.0, 0.3}, 0.0, 0.5)});
  EXPECT_GT(map.observedCells(), 1000u);
  EXPECT_EQ(expectHeightsMatch(map, scene, 0.01), static_cast<int>(map.observedCells()));
}

TEST(ElevationMap, StepsOf10And14cmAreWithin1cm) {
  ElevationMap map(withoutCarving());
  Scene scene;
  scene.boxes.push_back({{1.0125, -2.0, 0.0}, {1.5125, 2.0, 0.10}, {150, 100, 50}});
  scene.boxes.push_back({{1.5125, -2.0, 0.0}, {4.0, 2.0, 0.14}, {150, 100, 50}});
  integrateViews(map, scene, topDownViews());
  EXPECT_GT(expectHeightsMatch(map, scene, 0.01), 1500);
  const ElevationCell* low = map.find(Eigen::Vector2d(1.26, 0.1));
  const ElevationCell* high = map.find(Eigen::Vector2d(2.0, 0.1));
  ASSERT_NE(low, nullptr);
  ASSERT_NE(high, nullptr);
  EXPECT_NEAR(low->height_m, 0.10, 0.01);
  EXPECT_NEAR(high->height_m, 0.14, 0.01);
}

TEST(ElevationMap, BoxTopAndItsColourAreRecovered) {
  ElevationMap map(withoutCarving());
  Scene scene;
  const Rgb8 brown{139, 90, 43};
  scene.boxes.push_back({{1.2125, -0.3125, 0.0}, {1.7125, 0.3125, 0.3}, brown});
  integrateViews(map, scene, topDownViews());
  EXPECT_GT(expectHeightsMatch(map, scene, 0.01), 1500);
  const ElevationCell* top = map.find(Eigen::Vector2d(1.45, 0.0));
  ASSERT_NE(top, nullptr);
  EXPECT_NEAR(top->height_m, 0.3, 0.01);
  EXPECT_EQ(top->color, brown);
  const ElevationCell* floor = map.find(Eigen::Vector2d(0.8, 0.0));
  ASSERT_NE(floor, nullptr);
  EXPECT_EQ(floor->color, scene.floor_color);
}

TEST(ElevationMap, RampHeightsAreWithin1cm) {
  ElevationMap map(withoutCarving());
  const double slope = 0.25;  // 14 deg
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 200; ++i) {
    for (int j = 0; j < 200; ++j) {
      const double x = 1.0 + 0.01 * i + 0.005, y = -1.0 + 0.01 * j + 0.005;
      points.emplace_back(x, y, slope * (x - 1.0));
    }
  }
  const Eigen::Vector3d origin(2.0, 0.0, 2.0);
  const auto stats = map.integrate(at(origin), cloudFrom(points, origin), 1.0);
  EXPECT_EQ(stats.points_used, points.size());
  int checked = 0;
  map.forEachCell([&](CellIndex c, const ElevationCell& cell) {
    const Eigen::Vector2d m = map.cellCenter(c);
    EXPECT_NEAR(cell.height_m, slope * (m.x() - 1.0), 0.01);
    ++checked;
  });
  EXPECT_EQ(checked, 40 * 40);
}

TEST(ElevationMap, NoisyFloorConvergesWithin1cmNearTheRobot) {
  ElevationMap map(withoutCarving());
  Scene scene;
  std::mt19937 rng(42);
  synthetic::RenderOptions noisy;
  noisy.noise_sigma_base_m = map.params().noise_sigma_base_m;
  noisy.noise_sigma_range2_per_m = map.params().noise_sigma_range2_per_m;
  const auto k = synthetic::intrinsics(320, 240);
  const auto T = synthetic::cameraPose({0.0, 0.0, 0.3}, 0.0, 0.5);
  for (int i = 0; i < 10; ++i) map.integrate(T, synthetic::render(scene, T, k, noisy, &rng), i);
  int checked = 0;
  map.forEachCell([&](CellIndex c, const ElevationCell& cell) {
    if (map.cellCenter(c).norm() > 1.5) return;
    EXPECT_NEAR(cell.height_m, 0.0, 0.01);
    ++checked;
  });
  EXPECT_GT(checked, 200);
}

TEST(ElevationMap, FirstMeasurementVarianceFollowsTheRangeNoiseModel) {
  ElevationMap map(withoutCarving());
  const Eigen::Vector3d origin(0.0, 0.0, 2.0);
  map.integrate(at(origin), cloudFrom({{0.025, 0.025, 0.0}, {3.025, 0.025, 0.0}}, origin), 0.0);
  const auto& p = map.params();
  const double r_near2 = 2 * 0.025 * 0.025 + 4.0, r_far2 = 3.025 * 3.025 + 0.025 * 0.025 + 4.0;
  const double s_near = p.noise_sigma_base_m + p.noise_sigma_range2_per_m * r_near2;
  const double s_far = p.noise_sigma_base_m + p.noise_sigma_range2_per_m * r_far2;
  ASSERT_NE(map.find(CellIndex{0, 0}), nullptr);
  ASSERT_NE(map.find(CellIndex{60, 0}), nullptr);
  EXPECT_NEAR(map.find(CellIndex{0, 0})->variance_m2, s_near * s_near, 1e-9);
  EXPECT_NEAR(map.find(CellIndex{60, 0})->variance_m2, s_far * s_far, 1e-8);
}

TEST(ElevationMap, EqualMeasurementsHalveTheVarianceLikeAKalmanUpdate) {
  ElevationMap map(withoutCarving());
  const Eigen::Vector3d origin(0.0, 0.0, 1.0);
  const auto cloud = cloudFrom({{0.025, 0.025, 0.0}}, origin);
  map.integrate(at(origin), cloud, 0.0);
  const float v1 = map.find(CellIndex{0, 0})->variance_m2;
  map.integrate(at(origin), cloud, 1.0);
  EXPECT_NEAR(map.find(CellIndex{0, 0})->variance_m2, v1 / 2, 1e-9);
  EXPECT_EQ(map.find(CellIndex{0, 0})->observations, 2);
  EXPECT_DOUBLE_EQ(map.lastUpdateStamp(*map.find(CellIndex{0, 0})), 1.0);
}

TEST(ElevationMap, ASingleSpikeDoesNotRaiseACellButANewTallerObjectDoes) {
  ElevationMap map(withoutCarving());
  const Eigen::Vector3d origin(0.0, 0.0, 1.0);
  std::vector<Eigen::Vector3d> floor(50, Eigen::Vector3d(0.02, 0.02, 0.0));
  map.integrate(at(origin), cloudFrom(floor, origin), 0.0);
  const auto spike = map.integrate(at(origin), cloudFrom({{0.02, 0.02, 0.3}}, origin), 1.0);
  EXPECT_EQ(spike.points_gated, 1u);
  EXPECT_NEAR(map.find(CellIndex{0, 0})->height_m, 0.0, 1e-3);
  // Good floor measurements after the spike: still the floor.
  map.integrate(at(origin), cloudFrom(floor, origin), 2.0);
  EXPECT_NEAR(map.find(CellIndex{0, 0})->height_m, 0.0, 1e-3);
  // A box put on the cell: a run of consistent taller measurements opens the gate.
  std::vector<Eigen::Vector3d> box(10, Eigen::Vector3d(0.02, 0.02, 0.3));
  const auto stats = map.integrate(at(origin), cloudFrom(box, origin), 3.0);
  EXPECT_GE(stats.points_gated, 1u);
  EXPECT_NEAR(map.find(CellIndex{0, 0})->height_m, 0.3, 0.01);
}

TEST(ElevationMap, RemovedBoxIsCarvedDownToTheFloor) {
  ElevationMapParams params;
  params.carving_every_n_clouds = 1;
  params.carving_ray_stride = 2;
  ElevationMap carving(params);
  ElevationMap phantom(withoutCarving());
  Scene with_box;
  with_box.boxes.push_back({{1.0125, -0.2125, 0.0}, {1.4125, 0.2125, 0.3}, {139, 90, 43}});
  const Scene without_box;
  const std::vector<Eigen::Isometry3d> poses = {synthetic::cameraPose({0.0, 0.0, 0.5}, 0.0, 0.35),
                                                synthetic::cameraPose({0.0, 0.3, 0.5}, -0.2, 0.35)};
  for (ElevationMap* map : {&carving, &phantom}) {
    integrateViews(*map, with_box, poses, 2);
    const ElevationCell* top = map->find(Eigen::Vector2d(1.2, 0.0));
    ASSERT_NE(top, nullptr);
    EXPECT_NEAR(top->height_m, 0.3, 0.01);
    integrateViews(*map, without_box, poses, 5, 100.0);
  }
  int checked = 0;
  for (double x = 1.1; x < 1.35; x += 0.05) {
    for (double y = -0.15; y < 0.16; y += 0.05) {
      const ElevationCell* c = carving.find(Eigen::Vector2d(x, y));
      const ElevationCell* p = phantom.find(Eigen::Vector2d(x, y));
      ASSERT_NE(c, nullptr);
      ASSERT_NE(p, nullptr);
      EXPECT_NEAR(c->height_m, 0.0, 0.01) << x << ", " << y;
      EXPECT_NEAR(p->height_m, 0.3, 0.01);  // without carving the box stays as a phantom
      ++checked;
    }
  }
  EXPECT_GE(checked, 30);
  EXPECT_GT(carving.carvingMemoryBytes(), 0u);
  EXPECT_EQ(phantom.carvingMemoryBytes(), 0u);
}

TEST(ElevationMap, CarvingRunsOnEveryNthNonEmptyCloud) {
  ElevationMapParams params;
  params.carving_every_n_clouds = 3;
  ElevationMap map(params);
  const Eigen::Vector3d origin(0, 0, 1);
  const auto cloud = cloudFrom({{0.5, 0.0, 0.0}, {0.6, 0.1, 0.0}}, origin);
  std::vector<bool> ran;
  for (int i = 0; i < 7; ++i) {
    ran.push_back(map.integrate(at(origin), cloud, i).carving_ran);
    map.integrate(at(origin), ColoredPointCloud{}, i);  // empty clouds do not count
  }
  EXPECT_EQ(ran, (std::vector<bool>{true, false, false, true, false, false, true}));
  EXPECT_EQ(map.cloudsIntegrated(), 7u);
}

TEST(ElevationMap, ColourIsTheRunningMeanOfTheTopSurface) {
  ElevationMap map(withoutCarving());
  const Eigen::Vector3d origin(0, 0, 1);
  map.integrate(at(origin), cloudFrom({{0.02, 0.02, 0.0}}, origin, {100, 0, 40}), 0.0);
  map.integrate(at(origin), cloudFrom({{0.02, 0.02, 0.0}}, origin, {200, 90, 40}), 1.0);
  EXPECT_EQ(map.find(CellIndex{0, 0})->color, (Rgb8{150, 45, 40}));
  map.integrate(at(origin), cloudFrom({{0.02, 0.02, 0.0}}, origin, {0, 0, 100}), 2.0);
  EXPECT_EQ(map.find(CellIndex{0, 0})->color, (Rgb8{100, 30, 60}));
  // A gated (below-surface) point does not change the top colour.
  map.integrate(at(origin), cloudFrom({{0.02, 0.02, -0.5}}, origin, {255, 255, 255}), 3.0);
  EXPECT_EQ(map.find(CellIndex{0, 0})->color, (Rgb8{100, 30, 60}));
}

TEST(ElevationMap, CopiesAreIndependent) {
  ElevationMap map;
  const Eigen::Vector3d origin(0, 0, 1);
  map.integrate(at(origin), cloudFrom({{0.02, 0.02, 0.0}}, origin), 0.0);
  ElevationMap copy = map;
  copy.integrate(at(origin), cloudFrom({{1.02, 0.02, 0.0}}, origin), 1.0);
  EXPECT_EQ(map.observedCells(), 1u);
  EXPECT_EQ(copy.observedCells(), 2u);
  EXPECT_GT(copy.carvingMemoryBytes(), 0u);
  map = copy;
  EXPECT_EQ(map.observedCells(), 2u);
}

TEST(ElevationMap, NanAndInfPointsAreSkippedAndCounted) {
  ElevationMap map(withoutCarving());
  ColoredPointCloud cloud;
  cloud.resize(5);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  cloud.points << 0.1f, nan, 0.0f, inf, 0.2f,  //
      0.1f, 0.0f, nan, 0.0f, 0.2f,             //
      -1.0f, 0.0f, 0.0f, 0.0f, -inf;
  const auto stats = map.integrate(at({0, 0, 1}), cloud, 0.0);
  EXPECT_EQ(stats.points_invalid, 4u);
  EXPECT_EQ(stats.points_used, 1u);
  EXPECT_EQ(map.observedCells(), 1u);
}

TEST(ElevationMap, PointsBeyondMaxRangeOrInsideMinRangeAreIgnored) {
  ElevationMap map(withoutCarving());
  const Eigen::Vector3d origin(0, 0, 1);
  const auto stats = map.integrate(
      at(origin), cloudFrom({{5.0, 0.0, 0.0}, {0.0, 0.0, 0.95}, {1.0, 0.0, 0.0}}, origin), 0.0);
  EXPECT_EQ(stats.points_out_of_range, 2u);
  EXPECT_EQ(stats.points_used, 1u);
  EXPECT_EQ(map.observedCells(), 1u);
  EXPECT_EQ(map.find(Eigen::Vector2d(5.0, 0.0)), nullptr);
}

TEST(ElevationMap, EmptyCloudIsANoOp) {
  ElevationMap map;
  const auto stats = map.integrate(Eigen::Isometry3d::Identity(), ColoredPointCloud{}, 5.0);
  EXPECT_FALSE(stats.changed());
  EXPECT_FALSE(stats.carving_ran);
  EXPECT_EQ(map.observedCells(), 0u);
  EXPECT_EQ(map.cloudsIntegrated(), 0u);
  CellIndex lo, hi;
  EXPECT_FALSE(map.bounds(lo, hi));
}

TEST(ElevationMap, InvalidParametersThrowNamingTheField) {
  const std::vector<std::pair<std::string, std::function<void(ElevationMapParams&)>>> cases = {
      {"cell_size_m", [](ElevationMapParams& p) { p.cell_size_m = 0.0; }},
      {"cell_size_m", [](ElevationMapParams& p) { p.cell_size_m = -0.05; }},
      {"cell_size_m", [](ElevationMapParams& p) { p.cell_size_m = std::nan(""); }},
      {"min_range_m", [](ElevationMapParams& p) { p.min_range_m = -1.0; }},
      {"max_range_m", [](ElevationMapParams& p) { p.max_range_m = 0.1; }},
      {"noise_sigma_base_m", [](ElevationMapParams& p) { p.noise_sigma_base_m = -0.1; }},
      {"noise_sigma_range2_per_m", [](ElevationMapParams& p) { p.noise_sigma_range2_per_m = -1; }},
      {"min_variance_m2", [](ElevationMapParams& p) { p.min_variance_m2 = 0.0; }},
      {"outlier_gate_sigmas", [](ElevationMapParams& p) { p.outlier_gate_sigmas = 0.0; }},
      {"rejection_variance_growth",
       [](ElevationMapParams& p) { p.rejection_variance_growth = 0.5; }},
      {"color_min_weight", [](ElevationMapParams& p) { p.color_min_weight = 1.5; }},
      {"carving_every_n_clouds", [](ElevationMapParams& p) { p.carving_every_n_clouds = 0; }},
      {"carving_resolution_m", [](ElevationMapParams& p) { p.carving_resolution_m = 0.0; }},
      {"carving_ray_stride", [](ElevationMapParams& p) { p.carving_ray_stride = 0; }},
      {"carving_margin_m", [](ElevationMapParams& p) { p.carving_margin_m = -0.01; }},
  };
  for (const auto& [field, mutate] : cases) {
    ElevationMapParams p;
    mutate(p);
    EXPECT_NE(p.validate().find(field), std::string::npos) << p.validate();
    try {
      ElevationMap map(p);
      ADD_FAILURE() << "no throw for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(ElevationMapParams{}.validate(), "");
}

TEST(ElevationMap, BadIntegrateArgumentsThrow) {
  ElevationMap map;
  ColoredPointCloud cloud;
  cloud.resize(2);
  cloud.points.setZero();
  cloud.colors.pop_back();
  EXPECT_THROW(map.integrate(Eigen::Isometry3d::Identity(), cloud, 0.0), std::invalid_argument);
  cloud.colors.push_back({});
  Eigen::Isometry3d bad = Eigen::Isometry3d::Identity();
  bad.translation().x() = std::nan("");
  EXPECT_THROW(map.integrate(bad, cloud, 0.0), std::invalid_argument);
  EXPECT_THROW(map.integrate(Eigen::Isometry3d::Identity(), cloud, std::nan("")),
               std::invalid_argument);
  EXPECT_EQ(map.observedCells(), 0u);
}

TEST(ElevationMap, CoordinatesBeyondTheIndexRangeAreRejected) {
  ElevationMap map(withoutCarving());
  const double edge = ElevationMap::kIndexLimit * map.resolution();
  EXPECT_THROW(map.toIndex({edge + 1.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(map.toIndex({0.0, -edge - 1.0}), std::invalid_argument);
  EXPECT_THROW(map.toIndex({std::nan(""), 0.0}), std::invalid_argument);
  EXPECT_THROW(map.toIndex({1e300, 0.0}), std::invalid_argument);
  EXPECT_EQ(map.find(Eigen::Vector2d(1e300, 0.0)), nullptr);
  CellIndex c;
  EXPECT_FALSE(map.tryToIndex({edge + 1.0, 0.0}, c));
  EXPECT_EQ(map.toIndex({edge - 1.0, -0.01}).y, -1);
  // A sensor placed beyond the range: its points are counted out of range, nothing overflows.
  ElevationMapParams far_params = withoutCarving();
  far_params.max_range_m = 10.0;
  ElevationMap far_map(far_params);
  const Eigen::Vector3d origin(edge - 0.5, 0.0, 1.0);
  const auto stats = far_map.integrate(
      at(origin), cloudFrom({{edge + 1.0, 0.0, 0.0}, {edge - 1.0, 0.0, 0.0}}, origin), 0.0);
  EXPECT_EQ(stats.points_out_of_range, 1u);
  EXPECT_EQ(stats.points_used, 1u);
  EXPECT_THROW(far_map.elevationLayer({0, 0}, {ElevationMap::kIndexLimit, 0}),
               std::invalid_argument);
}

TEST(ElevationMap, TheMapStaysWithinMaxExtent) {
  const ElevationMapParams p = withoutCarving();
  ASSERT_DOUBLE_EQ(p.max_extent_m, 100.0);
  ElevationMap map(p);
  map.integrate(at({0, 0, 1}), cloudFrom({{0.5, 0.5, 0.2}}, {0, 0, 1}), 0.0);
  // Within the bound: a cloud 40 m away is fused.
  map.integrate(at({40, 0, 1}), cloudFrom({{40.5, 0.0, 0.2}}, {40, 0, 1}), 1.0);
  CellIndex lo, hi;
  ASSERT_TRUE(map.bounds(lo, hi));
  const CellIndex lo_before = lo, hi_before = hi;
  // An odometry jump of 300 m: refused, naming the bound, and the map keeps what it had.
  try {
    map.integrate(at({300, 0, 1}), cloudFrom({{300.5, 0.0, 0.2}}, {300, 0, 1}), 2.0);
    ADD_FAILURE() << "a cloud 300 m away was fused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_extent_m = 100"), std::string::npos) << e.what();
  }
  // The box then runs from the first cell (x = 0.475 m) to the sensor's reach (x + 4 m range
  // + a cell): a sensor at x = 97 m would make it 100.6 m wide.
  EXPECT_THROW(map.integrate(at({97.0, 0, 1}), cloudFrom({{97.5, 0.0, 0.2}}, {97, 0, 1}), 3.0),
               std::invalid_argument);
  ASSERT_TRUE(map.bounds(lo, hi));
  EXPECT_EQ(lo, lo_before);
  EXPECT_EQ(hi, hi_before);

  // A valid file whose two cells lie 500 m apart is refused by a map with the default bound.
  ElevationMapParams wide = p;
  wide.max_extent_m = 1000.0;
  ElevationMap distant(wide);
  distant.integrate(at({0, 0, 1}), cloudFrom({{0.5, 0.5, 0.2}}, {0, 0, 1}), 0.0);
  distant.integrate(at({500, 0, 1}), cloudFrom({{500.5, 0.5, 0.2}}, {500, 0, 1}), 1.0);
  const std::string path = tempPath("distant_cells");
  distant.save(path);
  try {
    map.load(path);
    ADD_FAILURE() << "a map spanning 500 m loaded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("max_extent_m"), std::string::npos) << e.what();
  }
  ASSERT_TRUE(map.bounds(lo, hi));
  EXPECT_EQ(hi, hi_before);
  ElevationMap loads(wide);
  EXPECT_NO_THROW(loads.load(path));
  std::remove(path.c_str());
  ElevationMapParams tight = p;
  tight.max_extent_m = 5.0;  // below one cloud's reach
  EXPECT_THROW(ElevationMap{tight}, std::invalid_argument);
}

TEST(ElevationMap, IndexAndCellCentreAreConsistent) {
  ElevationMap map;
  EXPECT_EQ(map.toIndex({0.0, 0.0}), (CellIndex{0, 0}));
  EXPECT_EQ(map.toIndex({-0.001, 0.049}), (CellIndex{-1, 0}));
  EXPECT_EQ(map.toIndex({0.05, -0.05}), (CellIndex{1, -1}));
  const Eigen::Vector2d c = map.cellCenter({-1, 2});
  EXPECT_DOUBLE_EQ(c.x(), -0.025);
  EXPECT_DOUBLE_EQ(c.y(), 0.125);
  EXPECT_EQ(map.toIndex(c), (CellIndex{-1, 2}));
  EXPECT_DOUBLE_EQ(map.resolution(), 0.05);
}

TEST(ElevationMap, StatsBoxBoundsAndLayersDescribeTheChange) {
  ElevationMap map(withoutCarving());
  const Eigen::Vector3d origin(0, 0, 1);
  const auto stats =
      map.integrate(at(origin), cloudFrom({{0.01, 0.01, 0.1}, {0.31, -0.19, 0.2}}, origin), 0.0);
  ASSERT_TRUE(stats.changed());
  EXPECT_EQ(stats.changed_min, (CellIndex{0, -4}));
  EXPECT_EQ(stats.changed_max, (CellIndex{6, 0}));
  EXPECT_EQ(stats.cells_created, 2u);
  EXPECT_EQ(stats.cells_updated, 2u);
  CellIndex lo, hi;
  ASSERT_TRUE(map.bounds(lo, hi));
  EXPECT_EQ(lo, (CellIndex{0, -4}));
  EXPECT_EQ(hi, (CellIndex{6, 0}));
  const auto elevation = map.elevationLayer(lo, hi);
  EXPECT_EQ(elevation.width(), 7);
  EXPECT_EQ(elevation.height(), 5);
  EXPECT_NEAR(elevation[(CellIndex{0, 0})], 0.1f, 1e-6);
  EXPECT_NEAR(elevation[(CellIndex{6, -4})], 0.2f, 1e-6);
  EXPECT_TRUE(std::isnan(elevation[(CellIndex{3, -2})]));
  const auto observed = map.observedLayer(lo, hi);
  EXPECT_EQ(observed[(CellIndex{0, 0})], 1);
  EXPECT_EQ(observed[(CellIndex{3, -2})], 0);
  EXPECT_EQ(map.colorLayer(lo, hi)[(CellIndex{6, -4})], (Rgb8{10, 20, 30}));
  EXPECT_FALSE(std::isnan(map.varianceLayer(lo, hi)[(CellIndex{0, 0})]));
  EXPECT_THROW(map.elevationLayer(hi, lo), std::invalid_argument);
  // Same points again at the same stamp: cells were already updated at this time.
  EXPECT_EQ(map.integrate(at(origin), cloudFrom({{0.01, 0.01, 0.1}}, origin), 0.0).cells_updated,
            0u);
  map.clear();
  EXPECT_EQ(map.observedCells(), 0u);
  EXPECT_FALSE(map.bounds(lo, hi));
}

TEST(ElevationMap, MemoryPerObservedCellStaysSmallOnADenseArea) {
  ElevationMap map(withoutCarving());
  std::vector<Eigen::Vector3d> points;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) points.emplace_back(0.05 * x + 0.02, 0.05 * y + 0.02, 0.0);
  const Eigen::Vector3d origin(1.6, 1.6, 1.0);
  map.integrate(at(origin), cloudFrom(points, origin), 0.0);
  EXPECT_EQ(map.observedCells(), 4096u);
  EXPECT_LE(static_cast<double>(map.memoryBytes()) / map.observedCells(), 24.0);
}

// The analytic box world at several cell sizes (d_nu is a parameter, Table 3 uses 0.05 m).
class ElevationMapCellSize : public ::testing::TestWithParam<double> {};

TEST_P(ElevationMapCellSize, BoxWorldHeightsAreWithin1cm) {
  ElevationMapParams params = withoutCarving();
  params.cell_size_m = GetParam();
  ElevationMap map(params);
  Scene scene;
  scene.boxes.push_back({{1.2013, -0.3013, 0.0}, {1.7013, 0.3013, 0.2}, {139, 90, 43}});
  integrateViews(map, scene, topDownViews());
  EXPECT_GT(expectHeightsMatch(map, scene, 0.01), 100);
  const ElevationCell* top = map.find(Eigen::Vector2d(1.45, 0.0));
  ASSERT_NE(top, nullptr);
  EXPECT_NEAR(top->height_m, 0.2, 0.01);
  EXPECT_EQ(map.toIndex({1.45, 0.0}).x, static_cast<int>(std::floor(1.45 / GetParam())));
}

INSTANTIATE_TEST_SUITE_P(CellSizes, ElevationMapCellSize, ::testing::Values(0.025, 0.05, 0.1));

class ElevationMapFile : public ::testing::Test {
 protected:
  void SetUp() override {
    Scene scene;
    scene.boxes.push_back({{1.2125, -0.3125, 0.0}, {1.7125, 0.3125, 0.3}, {139, 90, 43}});
    integrateViews(map_, scene, topDownViews(), 1, 1.7e9);  // ROS-like absolute stamps
    ASSERT_GT(map_.observedCells(), 1000u);
    path_ = tempPath(::testing::UnitTest::GetInstance()->current_test_info()->name());
    map_.save(path_);
  }
  void TearDown() override { std::remove(path_.c_str()); }

  static std::vector<std::pair<CellIndex, ElevationCell>> cells(const ElevationMap& map) {
    std::vector<std::pair<CellIndex, ElevationCell>> out;
    map.forEachCell([&](CellIndex c, const ElevationCell& e) { out.emplace_back(c, e); });
    return out;
  }
  static void expectSame(const ElevationMap& a, const ElevationMap& b) {
    const auto ca = cells(a), cb = cells(b);
    ASSERT_EQ(ca.size(), cb.size());
    for (std::size_t i = 0; i < ca.size(); ++i) {
      EXPECT_EQ(ca[i].first, cb[i].first);
      EXPECT_EQ(std::memcmp(&ca[i].second, &cb[i].second, sizeof(ElevationCell)), 0);
    }
  }
  void expectLoadFails(const std::vector<unsigned char>& bytes, const std::string& what) {
    writeFile(path_, bytes);
    ElevationMap target(withoutCarving());
    target.integrate(at({0, 0, 1}), cloudFrom({{0.5, 0.5, 0.2}}, {0, 0, 1}), 3.0);
    const ElevationMap before = target;
    try {
      target.load(path_);
      ADD_FAILURE() << "load did not throw, expected: " << what;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
    expectSame(target, before);
    EXPECT_DOUBLE_EQ(target.epochStamp(), before.epochStamp());
  }

  ElevationMap map_{withoutCarving()};
  std::string path_;
};

TEST_F(ElevationMapFile, SaveLoadRoundTripIsBitExact) {
  ElevationMap loaded(withoutCarving());
  loaded.load(path_);
  expectSame(loaded, map_);
  EXPECT_DOUBLE_EQ(loaded.epochStamp(), map_.epochStamp());
  CellIndex lo1, hi1, lo2, hi2;
  ASSERT_TRUE(map_.bounds(lo1, hi1));
  ASSERT_TRUE(loaded.bounds(lo2, hi2));
  EXPECT_EQ(lo1, lo2);
  EXPECT_EQ(hi1, hi2);
  const std::string again = path_ + ".again";
  loaded.save(again);
  EXPECT_EQ(readFile(again), readFile(path_));
  std::remove(again.c_str());
}

TEST_F(ElevationMapFile, SaveReplacesAtomicallyAndLeavesNoTemporary) {
  ElevationMap empty(withoutCarving());
  empty.save(path_);  // overwrite the existing file
  ElevationMap loaded(withoutCarving());
  loaded.load(path_);
  EXPECT_EQ(loaded.observedCells(), 0u);
  const std::string dir = ::testing::TempDir();
  EXPECT_FALSE(std::ifstream(partialFilePath(path_)).good());
  EXPECT_THROW(map_.save("/nonexistent_dir_for_test/map.bin"), std::runtime_error);
}

TEST_F(ElevationMapFile, CorruptFileIsRejectedByTheChecksum) {
  auto bytes = readFile(path_);
  bytes[bytes.size() / 2] ^= 0x10;
  expectLoadFails(bytes, "checksum");
}

TEST_F(ElevationMapFile, TruncatedFileIsRejected) {
  auto bytes = readFile(path_);
  bytes.resize(bytes.size() - 30);
  expectLoadFails(bytes, "truncated");
  bytes.resize(20);
  expectLoadFails(bytes, "truncated");
}

TEST_F(ElevationMapFile, WrongVersionIsRejected) {
  auto bytes = readFile(path_);
  bytes[8] = 7;  // version field follows the 8-byte magic
  expectLoadFails(bytes, "version 7");
}

TEST_F(ElevationMapFile, ForeignFileIsRejectedByItsMagic) {
  std::vector<unsigned char> bytes(100, 'x');
  expectLoadFails(bytes, "magic");
}

TEST_F(ElevationMapFile, MissingFileOrOtherCellSizeIsRejected) {
  std::remove(path_.c_str());
  ElevationMap target(withoutCarving());
  EXPECT_THROW(target.load(path_), std::runtime_error);
  map_.save(path_);
  ElevationMapParams coarse = withoutCarving();
  coarse.cell_size_m = 0.1;
  ElevationMap other(coarse);
  try {
    other.load(path_);
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cell size"), std::string::npos) << e.what();
  }
  EXPECT_EQ(other.observedCells(), 0u);
}

}  // namespace
}  // namespace haptic_exploration

namespace haptic_exploration {
namespace {

// ---- what is saved always loads: values beyond the file's float fields are refused at input --

TEST(ElevationMapFileRange, WhatIntegrateAcceptsSavesAndLoads) {
  struct Case {
    const char* name;
    Eigen::Vector3d origin;
    double first_stamp_s, second_stamp_s;
  };
  const Case cases[] = {
      {"stamp 1e39 s after the epoch", {0, 0, 1}, 0.0, 1e39},
      {"stamp 1e39 s before the epoch", {0, 0, 1}, 0.0, -1e39},
      {"ROS-like stamps", {0, 0, 1}, 1.7e9, 1.7e9 + 5.0},
      {"epoch at 1e300 s", {0, 0, 1}, 1e300, 1e300},
      {"sensor 3e38 m up", {0, 0, 3e38}, 0.0, 1.0},
      {"sensor 1e39 m up", {0, 0, 1e39}, 0.0, 1.0},
      {"sensor 1e39 m away", {1e39, 0, 1}, 0.0, 1.0},
  };
  for (const Case& c : cases) {
    ElevationMap map(withoutCarving());
    const std::string path = tempPath(std::string("range_") + std::to_string(&c - cases));
    try {
      map.integrate(at({0, 0, 1}), cloudFrom({{0.5, 0.5, 0.0}}, {0, 0, 1}), c.first_stamp_s);
      map.integrate(at(c.origin), cloudFrom({{0.6, 0.5, 0.0}}, {0, 0, 1}), c.second_stamp_s);
    } catch (const std::invalid_argument& e) {
      // Refused at input, naming what is out of range.
      EXPECT_NE(std::string(e.what()).find("ElevationMap::integrate"), std::string::npos)
          << c.name << ": " << e.what();
      continue;
    }
    ASSERT_NO_THROW(map.save(path)) << c.name;
    ElevationMap loaded(withoutCarving());
    EXPECT_NO_THROW(loaded.load(path)) << c.name;
    EXPECT_EQ(loaded.observedCells(), map.observedCells()) << c.name;
    std::remove(path.c_str());
  }
}

TEST(ElevationMapFileRange, AStampBeyondFloatRangeOfTheEpochIsRefusedNamingIt) {
  ElevationMap map(withoutCarving());
  map.integrate(at({0, 0, 1}), cloudFrom({{0.5, 0.5, 0.0}}, {0, 0, 1}), 0.0);
  try {
    map.integrate(at({0, 0, 1}), cloudFrom({{0.5, 0.5, 0.0}}, {0, 0, 1}), 1e39);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stamp_s"), std::string::npos) << e.what();
  }
  EXPECT_EQ(map.observedCells(), 1u);
}

}  // namespace
}  // namespace haptic_exploration
