// Map benchmark (issue 2): one synthetic 640x480 coloured frame (camera 0.3 m above a floor with
// boxes, returns up to 4 m) fused
//   (a) into ElevationMap (the quadtree 2.5D map),
//   (b) into octomap::ColorOcTree at the same 0.05 m with updateNode + integrateNodeColor per
//       point (no ray casting): the anchor for speed and bytes per observed cell,
//   (c) into octomap::ColorOcTree with insertPointCloud (ray casting), what a full 3D map costs.
// Run: ./build/bench/map_bench --benchmark_counters_tabular=true

#include <benchmark/benchmark.h>
#include <octomap/ColorOcTree.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "haptic_exploration/map/elevation_map.hpp"
#include "haptic_exploration/map/geometric_traversability.hpp"
#include "haptic_exploration/map/obstacle_distance.hpp"
#include "test_support/synthetic_scene.hpp"

namespace {

using namespace haptic_exploration;

constexpr double kCellSize = 0.05;
constexpr double kMaxRange = 4.0;

struct Frame {
  ColoredPointCloud cloud;  // optical frame, NaN where the pixel has no return (as a D435 cloud)
  Eigen::Isometry3d T_map_sensor;
  std::size_t valid = 0;
};

const Frame& vgaFrame() {
  static const Frame frame = [] {
    synthetic::Scene scene;
    scene.floor_color = {170, 200, 230};
    const Rgb8 brown{139, 90, 43}, white{235, 235, 235}, purple{120, 60, 150};
    scene.boxes.push_back({{0.8, -0.6, 0.0}, {1.2, -0.2, 0.25}, brown});
    scene.boxes.push_back({{1.5, 0.3, 0.0}, {2.0, 0.8, 0.4}, brown});
    scene.boxes.push_back({{2.2, -0.9, 0.0}, {2.6, -0.5, 0.15}, brown});
    scene.boxes.push_back({{1.0, 0.9, 0.0}, {1.02, 1.8, 1.0}, purple});
    scene.boxes.push_back({{3.2, -3.0, 0.0}, {3.3, 3.0, 1.0}, white});
    Frame f;
    // Camera 0.3 m above the floor, tilted 25 deg down (a hexapod's terrain-facing D435).
    f.T_map_sensor = synthetic::cameraPose({0.0, 0.0, 0.3}, 0.0, 25.0 * M_PI / 180.0);
    synthetic::RenderOptions options;
    options.max_range_m = kMaxRange;
    options.keep_invalid = true;
    f.cloud = synthetic::render(scene, f.T_map_sensor, synthetic::intrinsics(640, 480), options);
    for (Eigen::Index i = 0; i < f.cloud.size(); ++i)
      f.valid += std::isfinite(f.cloud.points(0, i));
    return f;
  }();
  return frame;
}

ElevationMapParams mapParams(bool carving) {
  ElevationMapParams p;
  p.cell_size_m = kCellSize;
  p.max_range_m = kMaxRange + 0.5;  // the frame is cut at 4 m depth; keep every return
  p.carving_enabled = carving;
  return p;
}

void setCommonCounters(benchmark::State& state, const Frame& f) {
  state.counters["points"] = static_cast<double>(f.valid);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(f.valid));
}

// (a) steady state: the map already holds the scene (the common case at 2 Hz mapping).
void BM_ElevationMap_IntegrateVgaFrame(benchmark::State& state) {
  const Frame& f = vgaFrame();
  ElevationMap map(mapParams(false));
  double stamp = 0.0;
  map.integrate(f.T_map_sensor, f.cloud, stamp);
  for (auto _ : state) {
    auto stats = map.integrate(f.T_map_sensor, f.cloud, stamp += 0.5);
    benchmark::DoNotOptimize(stats);
  }
  setCommonCounters(state, f);
  state.counters["cells"] = static_cast<double>(map.observedCells());
  state.counters["bytes_per_cell"] =
      static_cast<double>(map.memoryBytes()) / static_cast<double>(map.observedCells());
}
BENCHMARK(BM_ElevationMap_IntegrateVgaFrame)->Unit(benchmark::kMillisecond);

// (a') first sight: every cell and tile is allocated during the call.
void BM_ElevationMap_IntegrateVgaFrameIntoEmptyMap(benchmark::State& state) {
  const Frame& f = vgaFrame();
  std::size_t cells = 0, bytes = 0;
  for (auto _ : state) {
    ElevationMap map(mapParams(false));
    auto stats = map.integrate(f.T_map_sensor, f.cloud, 0.0);
    benchmark::DoNotOptimize(stats);
    cells = map.observedCells();
    bytes = map.memoryBytes();
  }
  setCommonCounters(state, f);
  state.counters["cells"] = static_cast<double>(cells);
  state.counters["bytes_per_cell"] = static_cast<double>(bytes) / static_cast<double>(cells);
}
BENCHMARK(BM_ElevationMap_IntegrateVgaFrameIntoEmptyMap)->Unit(benchmark::kMillisecond);

// (a'') with free-space carving at the default rate (every 5th cloud, 0.1 m voxels, 1/31 rays):
// the amortised cost per cloud.
void BM_ElevationMap_IntegrateVgaFrameWithCarving(benchmark::State& state) {
  const Frame& f = vgaFrame();
  ElevationMap map(mapParams(true));
  double stamp = 0.0;
  for (int i = 0; i < 5; ++i) map.integrate(f.T_map_sensor, f.cloud, stamp += 0.5);
  for (auto _ : state) {
    auto stats = map.integrate(f.T_map_sensor, f.cloud, stamp += 0.5);
    benchmark::DoNotOptimize(stats);
  }
  setCommonCounters(state, f);
  state.counters["octomap_bytes"] = static_cast<double>(map.carvingMemoryBytes());
}
BENCHMARK(BM_ElevationMap_IntegrateVgaFrameWithCarving)->Unit(benchmark::kMillisecond);

// The carving step alone dominates a carving cloud: every cloud carved (every_n_clouds = 1).
void BM_ElevationMap_IntegrateVgaFrameCarvingEveryCloud(benchmark::State& state) {
  const Frame& f = vgaFrame();
  ElevationMapParams p = mapParams(true);
  p.carving_every_n_clouds = 1;
  ElevationMap map(p);
  double stamp = 0.0;
  map.integrate(f.T_map_sensor, f.cloud, stamp);
  for (auto _ : state) {
    auto stats = map.integrate(f.T_map_sensor, f.cloud, stamp += 0.5);
    benchmark::DoNotOptimize(stats);
  }
  setCommonCounters(state, f);
}
BENCHMARK(BM_ElevationMap_IntegrateVgaFrameCarvingEveryCloud)->Unit(benchmark::kMillisecond);

// Downstream per frame: p_geom (eq. 5-6) and the obstacle distance / c_d (eq. 20) over the map.
void BM_ElevationMap_TraversabilityAndDistanceLayers(benchmark::State& state) {
  const Frame& f = vgaFrame();
  ElevationMap map(mapParams(false));
  map.integrate(f.T_map_sensor, f.cloud, 0.0);
  CellIndex lo, hi;
  map.bounds(lo, hi);
  for (auto _ : state) {
    const auto p = geometricTraversability(map, lo, hi);
    auto d = computeObstacleDistance(p, map.resolution());
    benchmark::DoNotOptimize(d);
  }
  state.counters["window_cells"] = static_cast<double>(hi.x - lo.x + 1) * (hi.y - lo.y + 1);
}
BENCHMARK(BM_ElevationMap_TraversabilityAndDistanceLayers)->Unit(benchmark::kMillisecond);

// (b) the anchor: the same points into a ColorOcTree, one updateNode + integrateNodeColor each.
void BM_OctoMap_ColorOcTreeUpdateNodePerPoint(benchmark::State& state) {
  const Frame& f = vgaFrame();
  octomap::ColorOcTree tree(kCellSize);
  const Eigen::Matrix3f R = f.T_map_sensor.linear().cast<float>();
  const Eigen::Vector3f t = f.T_map_sensor.translation().cast<float>();
  auto fuse = [&] {
    for (Eigen::Index i = 0; i < f.cloud.size(); ++i) {
      const Eigen::Vector3f ps = f.cloud.points.col(i);
      if (!std::isfinite(ps.x()) || ps.squaredNorm() > (kMaxRange + 0.5) * (kMaxRange + 0.5))
        continue;
      const Eigen::Vector3f pm = R * ps + t;
      const Rgb8 c = f.cloud.colors[static_cast<std::size_t>(i)];
      tree.updateNode(pm.x(), pm.y(), pm.z(), true);
      tree.integrateNodeColor(pm.x(), pm.y(), pm.z(), c.r, c.g, c.b);
    }
  };
  fuse();
  for (auto _ : state) fuse();
  setCommonCounters(state, f);
  state.counters["cells"] = static_cast<double>(tree.getNumLeafNodes());
  state.counters["bytes_per_cell"] =
      static_cast<double>(tree.memoryUsage()) / static_cast<double>(tree.getNumLeafNodes());
}
BENCHMARK(BM_OctoMap_ColorOcTreeUpdateNodePerPoint)->Unit(benchmark::kMillisecond);

// (c) a full 3D occupancy update with free-space ray casting (OctoMap's insertPointCloud).
void BM_OctoMap_ColorOcTreeInsertPointCloudRayCasting(benchmark::State& state) {
  const Frame& f = vgaFrame();
  octomap::ColorOcTree tree(kCellSize);
  const Eigen::Matrix3f R = f.T_map_sensor.linear().cast<float>();
  const Eigen::Vector3f t = f.T_map_sensor.translation().cast<float>();
  const octomap::point3d origin(t.x(), t.y(), t.z());
  octomap::Pointcloud scan;
  for (auto _ : state) {
    scan.clear();
    for (Eigen::Index i = 0; i < f.cloud.size(); ++i) {
      const Eigen::Vector3f ps = f.cloud.points.col(i);
      if (!std::isfinite(ps.x())) continue;
      const Eigen::Vector3f pm = R * ps + t;
      scan.push_back(pm.x(), pm.y(), pm.z());
    }
    tree.insertPointCloud(scan, origin, kMaxRange + 0.5);
  }
  setCommonCounters(state, f);
  state.counters["cells"] = static_cast<double>(tree.getNumLeafNodes());
  state.counters["bytes_per_cell"] =
      static_cast<double>(tree.memoryUsage()) / static_cast<double>(tree.getNumLeafNodes());
}
BENCHMARK(BM_OctoMap_ColorOcTreeInsertPointCloudRayCasting)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
