// Haptic fusion cost: the bumper runs at 300 Hz (3.3 ms budget per reading), so one reading
// (calibration + eq. (9) into every cell under the front edge) must cost microseconds.
// Anchor, same run: the same fusion into an ordered std::map (what a naive map would do).

#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <map>
#include <random>
#include <vector>

#include "haptic_exploration/haptic/bumper_calibration.hpp"
#include "haptic_exploration/haptic/haptic_map.hpp"
#include "haptic_exploration/haptic/kalman_force_fuser.hpp"

namespace he = haptic_exploration;

namespace {

std::vector<Eigen::Isometry3d> poses(std::size_t count) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-5.0, 5.0), yaw(-3.14159, 3.14159);
  std::vector<Eigen::Isometry3d> out;
  for (std::size_t i = 0; i < count; ++i) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() << u(rng), u(rng), 0.1;
    T.linear() = Eigen::AngleAxisd(yaw(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    out.push_back(T);
  }
  return out;
}

// A reading at a random pose in a map that already holds ~25k touched cells.
void BM_HapticMapAddReading(benchmark::State& state) {
  const auto T = poses(4096);
  const he::BumperCalibration cal = he::BumperCalibration::table4();
  he::HapticMap map;
  for (const auto& p : T) map.addReading(p, 3.0, 0.0);
  std::size_t i = 0, cells = 0;
  double stamp = 0.0;
  for (auto _ : state) {
    cells += map.addReading(T[i++ & 4095], cal.force(0.4), stamp);
    stamp += 1.0 / 300.0;
  }
  state.counters["cells_per_reading"] =
      benchmark::Counter(static_cast<double>(cells) / static_cast<double>(state.iterations()));
  state.counters["map_cells"] = static_cast<double>(map.size());
}

// The anchor: identical traversal and eq. (9), cells in a std::map.
void BM_StdMapFusionAnchor(benchmark::State& state) {
  const auto T = poses(4096);
  const he::BumperCalibration cal = he::BumperCalibration::table4();
  const he::HapticMap geometry;
  const he::KalmanForceFuser fuser;
  std::map<he::CellIndex, he::FusedForce> cells;
  for (const auto& p : T)
    for (const auto c : geometry.bumperCells(p)) fuser.fuse(cells[c], 3.0);
  std::size_t i = 0;
  for (auto _ : state) {
    for (const auto c : geometry.bumperCells(T[i++ & 4095])) fuser.fuse(cells[c], cal.force(0.4));
  }
}

void BM_BumperCalibrationTable4(benchmark::State& state) {
  const he::BumperCalibration cal = he::BumperCalibration::table4();
  double t = 0.0, sum = 0.0;
  for (auto _ : state) {
    sum += cal.force(t);
    t = t > 0.9 ? 0.0 : t + 0.001;
  }
  benchmark::DoNotOptimize(sum);
}

BENCHMARK(BM_HapticMapAddReading);
BENCHMARK(BM_StdMapFusionAnchor);
BENCHMARK(BM_BumperCalibrationTable4);

}  // namespace

BENCHMARK_MAIN();
