// Map benchmark: a synthetic 640x480 coloured frame (camera 0.3 m above a floor with boxes,
// returns up to 4 m), exact ("clean") or as a D435 returns it ("noisy": axial noise
// a + b r^2 as the map models it, stereo mismatches, holes, flying pixels at depth edges; four
// frames of independent noise, cycled), fused
//   (a) into ElevationMap (the quadtree 2.5D map, top band on); the noisy runs report the share
//       of the used points the outlier gate and the top band reject (gated_share),
//   (b) into octomap::ColorOcTree at the same 0.05 m, no ray casting:
//       PerPoint: updateNode + integrateNodeColor by coordinate (two tree descents a point, the
//       inner nodes updated on every call);
//       Tuned: the way OctoMap's authors recommend: one descent a point (updateNode by key with
//       lazy_eval, the colour integrated on the returned node with integrateNodeColor's own rule)
//       and one updateInnerOccupancy per frame. The speed anchor: ratios are against this one;
//   (c) into octomap::ColorOcTree with insertPointCloud (free-space ray casting), what a full 3D
//       map costs: as is, and tuned (discretize = true, lazy_eval, one updateInnerOccupancy);
//   (d) DepthEdgeFilter on the noisy frames (what the robot's side does before the map), and
//       ElevationMap integrating the filtered frames.
// Run pinned: taskset -c 1 ./build/bench/map_bench --benchmark_counters_tabular=true
//             --benchmark_repetitions=10 --benchmark_enable_random_interleaving=true
// Interleaved repetitions let the map and its anchors sample the same phases of a machine whose
// speed varies over seconds (docs/performance.md, "This machine's two speeds").

#include <benchmark/benchmark.h>
#include <octomap/ColorOcTree.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "haptic_exploration/map/depth_edge_filter.hpp"
#include "haptic_exploration/map/elevation_map.hpp"
#include "haptic_exploration/map/geometric_traversability.hpp"
#include "haptic_exploration/map/obstacle_distance.hpp"
#include "test_support/d435_noise.hpp"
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

synthetic::Scene benchScene() {
  synthetic::Scene scene;
  scene.floor_color = {170, 200, 230};
  const Rgb8 brown{139, 90, 43}, white{235, 235, 235}, purple{120, 60, 150};
  scene.boxes.push_back({{0.8, -0.6, 0.0}, {1.2, -0.2, 0.25}, brown});
  scene.boxes.push_back({{1.5, 0.3, 0.0}, {2.0, 0.8, 0.4}, brown});
  scene.boxes.push_back({{2.2, -0.9, 0.0}, {2.6, -0.5, 0.15}, brown});
  scene.boxes.push_back({{1.0, 0.9, 0.0}, {1.02, 1.8, 1.0}, purple});
  scene.boxes.push_back({{3.2, -3.0, 0.0}, {3.3, 3.0, 1.0}, white});
  return scene;
}

std::size_t countValid(const ColoredPointCloud& cloud) {
  std::size_t valid = 0;
  for (Eigen::Index i = 0; i < cloud.size(); ++i) valid += std::isfinite(cloud.points(0, i));
  return valid;
}

Frame renderFrame() {
  Frame f;
  // Camera 0.3 m above the floor, tilted 25 deg down (a hexapod's terrain-facing D435).
  f.T_map_sensor = synthetic::cameraPose({0.0, 0.0, 0.3}, 0.0, 25.0 * M_PI / 180.0);
  synthetic::RenderOptions options;
  options.max_range_m = kMaxRange;
  options.keep_invalid = true;
  f.cloud =
      synthetic::render(benchScene(), f.T_map_sensor, synthetic::intrinsics(640, 480), options);
  f.valid = countValid(f.cloud);
  return f;
}

const Frame& vgaFrame() {
  static const Frame frame = renderFrame();
  return frame;
}

// Four frames of the same view with independent D435 noise (seeded).
constexpr int kNoisyFrames = 4;
const std::vector<Frame>& noisyVgaFrames() {
  static const std::vector<Frame> frames = [] {
    std::vector<Frame> out;
    std::mt19937 rng(42);
    for (int k = 0; k < kNoisyFrames; ++k) {
      Frame f = vgaFrame();
      f.cloud = synthetic::applyD435Noise(f.cloud, 640, 480, synthetic::D435NoiseOptions{}, rng);
      f.valid = countValid(f.cloud);
      out.push_back(std::move(f));
    }
    return out;
  }();
  return frames;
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

// Steady state on a cycle of frames: the map has seen every frame once.
void integrateCycling(benchmark::State& state, const std::vector<Frame>& frames) {
  ElevationMap map(mapParams(false));
  double stamp = 0.0;
  for (const Frame& f : frames) map.integrate(f.T_map_sensor, f.cloud, stamp += 0.5);
  std::size_t k = 0, used = 0, gated = 0, valid = 0;
  for (auto _ : state) {
    const Frame& f = frames[k++ % frames.size()];
    auto stats = map.integrate(f.T_map_sensor, f.cloud, stamp += 0.5);
    benchmark::DoNotOptimize(stats);
    used += stats.points_used;
    gated += stats.points_gated;
    valid += f.valid;
  }
  state.counters["points"] = static_cast<double>(valid) / static_cast<double>(state.iterations());
  state.SetItemsProcessed(static_cast<std::int64_t>(valid));
  state.counters["gated_share"] = static_cast<double>(gated) / static_cast<double>(used);
  state.counters["cells"] = static_cast<double>(map.observedCells());
}

// (a) on noisy frames.
void BM_ElevationMap_IntegrateVgaFrameNoisy(benchmark::State& state) {
  integrateCycling(state, noisyVgaFrames());
}
BENCHMARK(BM_ElevationMap_IntegrateVgaFrameNoisy)->Unit(benchmark::kMillisecond);

// The robot's side before the map: DepthEdgeFilter on a noisy frame (a fresh copy each
// iteration, outside the timing), and the map integrating the filtered frames.
void BM_DepthEdgeFilter_NoisyVgaFrame(benchmark::State& state) {
  const std::vector<Frame>& frames = noisyVgaFrames();
  DepthEdgeFilter filter(mapParams(false));
  ColoredPointCloud cloud;
  std::size_t k = 0, removed = 0, valid = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const Frame& f = frames[k++ % frames.size()];
    cloud = f.cloud;
    valid += f.valid;
    state.ResumeTiming();
    removed += filter.apply(cloud, 640, 480);
  }
  state.counters["removed_share"] = static_cast<double>(removed) / static_cast<double>(valid);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 640 * 480);
}
BENCHMARK(BM_DepthEdgeFilter_NoisyVgaFrame)->Unit(benchmark::kMillisecond);

void BM_ElevationMap_IntegrateVgaFrameNoisyFiltered(benchmark::State& state) {
  static const std::vector<Frame> frames = [] {
    std::vector<Frame> out = noisyVgaFrames();
    DepthEdgeFilter filter(mapParams(false));
    for (Frame& f : out) {
      filter.apply(f.cloud, 640, 480);
      f.valid = countValid(f.cloud);
    }
    return out;
  }();
  integrateCycling(state, frames);
}
BENCHMARK(BM_ElevationMap_IntegrateVgaFrameNoisyFiltered)->Unit(benchmark::kMillisecond);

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

// (b) per point, by coordinate: updateNode + integrateNodeColor, each its own tree descent.
void octomapPerPoint(benchmark::State& state, const std::vector<const Frame*>& frames) {
  octomap::ColorOcTree tree(kCellSize);
  const auto fuse = [&](const Frame& f) {
    const Eigen::Matrix3f R = f.T_map_sensor.linear().cast<float>();
    const Eigen::Vector3f t = f.T_map_sensor.translation().cast<float>();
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
  for (const Frame* f : frames) fuse(*f);
  std::size_t k = 0, valid = 0;
  for (auto _ : state) {
    const Frame& f = *frames[k++ % frames.size()];
    fuse(f);
    valid += f.valid;
  }
  state.counters["points"] = static_cast<double>(valid) / static_cast<double>(state.iterations());
  state.SetItemsProcessed(static_cast<std::int64_t>(valid));
  state.counters["cells"] = static_cast<double>(tree.getNumLeafNodes());
  state.counters["bytes_per_cell"] =
      static_cast<double>(tree.memoryUsage()) / static_cast<double>(tree.getNumLeafNodes());
}

// (b) tuned: one descent a point (the key is computed once, updateNode by key with lazy_eval
// returns the leaf), the colour integrated on that leaf by ColorOcTree::integrateNodeColor's rule
// (c' = c * p + c_new * (0.99 - p), p the leaf's occupancy), one updateInnerOccupancy a frame.
void octomapTuned(benchmark::State& state, const std::vector<const Frame*>& frames) {
  octomap::ColorOcTree tree(kCellSize);
  const auto fuse = [&](const Frame& f) {
    const Eigen::Matrix3f R = f.T_map_sensor.linear().cast<float>();
    const Eigen::Vector3f t = f.T_map_sensor.translation().cast<float>();
    octomap::OcTreeKey key;
    for (Eigen::Index i = 0; i < f.cloud.size(); ++i) {
      const Eigen::Vector3f ps = f.cloud.points.col(i);
      if (!std::isfinite(ps.x()) || ps.squaredNorm() > (kMaxRange + 0.5) * (kMaxRange + 0.5))
        continue;
      const Eigen::Vector3f pm = R * ps + t;
      if (!tree.coordToKeyChecked(pm.x(), pm.y(), pm.z(), key)) continue;
      octomap::ColorOcTreeNode* n = tree.updateNode(key, true, /*lazy_eval=*/true);
      const Rgb8 c = f.cloud.colors[static_cast<std::size_t>(i)];
      if (n->isColorSet()) {
        const octomap::ColorOcTreeNode::Color prev = n->getColor();
        const double p = n->getOccupancy();
        n->setColor(static_cast<std::uint8_t>(prev.r * p + c.r * (0.99 - p)),
                    static_cast<std::uint8_t>(prev.g * p + c.g * (0.99 - p)),
                    static_cast<std::uint8_t>(prev.b * p + c.b * (0.99 - p)));
      } else {
        n->setColor(c.r, c.g, c.b);
      }
    }
    tree.updateInnerOccupancy();
  };
  for (const Frame* f : frames) fuse(*f);
  std::size_t k = 0, valid = 0;
  for (auto _ : state) {
    const Frame& f = *frames[k++ % frames.size()];
    fuse(f);
    valid += f.valid;
  }
  state.counters["points"] = static_cast<double>(valid) / static_cast<double>(state.iterations());
  state.SetItemsProcessed(static_cast<std::int64_t>(valid));
  state.counters["cells"] = static_cast<double>(tree.getNumLeafNodes());
  state.counters["bytes_per_cell"] =
      static_cast<double>(tree.memoryUsage()) / static_cast<double>(tree.getNumLeafNodes());
}

std::vector<const Frame*> cleanFrames() { return {&vgaFrame()}; }
std::vector<const Frame*> noisyFrames() {
  std::vector<const Frame*> out;
  for (const Frame& f : noisyVgaFrames()) out.push_back(&f);
  return out;
}

void BM_OctoMap_ColorOcTreeUpdateNodePerPoint(benchmark::State& state) {
  octomapPerPoint(state, cleanFrames());
}
BENCHMARK(BM_OctoMap_ColorOcTreeUpdateNodePerPoint)->Unit(benchmark::kMillisecond);
void BM_OctoMap_ColorOcTreeUpdateNodePerPointNoisy(benchmark::State& state) {
  octomapPerPoint(state, noisyFrames());
}
BENCHMARK(BM_OctoMap_ColorOcTreeUpdateNodePerPointNoisy)->Unit(benchmark::kMillisecond);
void BM_OctoMap_ColorOcTreeTuned(benchmark::State& state) { octomapTuned(state, cleanFrames()); }
BENCHMARK(BM_OctoMap_ColorOcTreeTuned)->Unit(benchmark::kMillisecond);
void BM_OctoMap_ColorOcTreeTunedNoisy(benchmark::State& state) {
  octomapTuned(state, noisyFrames());
}
BENCHMARK(BM_OctoMap_ColorOcTreeTunedNoisy)->Unit(benchmark::kMillisecond);

// (c) a full 3D occupancy update with free-space ray casting (OctoMap's insertPointCloud), as is
// and tuned (discretize: one ray per end voxel; lazy_eval and one updateInnerOccupancy).
void octomapRayCasting(benchmark::State& state, bool tuned) {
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
    if (tuned) {
      tree.insertPointCloud(scan, origin, kMaxRange + 0.5, /*lazy_eval=*/true,
                            /*discretize=*/true);
      tree.updateInnerOccupancy();
    } else {
      tree.insertPointCloud(scan, origin, kMaxRange + 0.5);
    }
  }
  setCommonCounters(state, f);
  state.counters["cells"] = static_cast<double>(tree.getNumLeafNodes());
  state.counters["bytes_per_cell"] =
      static_cast<double>(tree.memoryUsage()) / static_cast<double>(tree.getNumLeafNodes());
}
void BM_OctoMap_ColorOcTreeInsertPointCloudRayCasting(benchmark::State& state) {
  octomapRayCasting(state, false);
}
BENCHMARK(BM_OctoMap_ColorOcTreeInsertPointCloudRayCasting)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
void BM_OctoMap_ColorOcTreeInsertPointCloudRayCastingTuned(benchmark::State& state) {
  octomapRayCasting(state, true);
}
BENCHMARK(BM_OctoMap_ColorOcTreeInsertPointCloudRayCastingTuned)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
