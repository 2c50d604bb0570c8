// Information-gain field, eq. (7)-(8), for every traversable cell:
//  - a 35 m^2 arena (7 m x 5 m) at 5 cm, half explored, with walls, boxes and a noisy floor;
//    anchor: the straightforward implementation (an independent digital ray per source/target
//    pair), measured in the same run;
//  - the same arena after a 1 m x 1 m map update (incremental);
//  - a 100 m x 100 m map at 5 cm with a sparse explored region (a 12 m x 8 m room and a corridor),
//    full and after a 1 m x 1 m map update.
//
//   ./build/bench/information_gain_bench --benchmark_min_time=1

#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <random>

#include "haptic_exploration/exploration/information_gain.hpp"
#include "test_support/information_gain_scenes.hpp"

namespace {

using haptic_exploration::CellBox;
using haptic_exploration::CellIndex;
using haptic_exploration::GridLayer;
using haptic_exploration::InformationGainField;
using haptic_exploration::InformationGainParams;

using haptic_exploration::synthetic::informationGainArena;
using haptic_exploration::synthetic::informationGainBigMap;
using haptic_exploration::synthetic::naiveInformationGain;

void BM_InformationGain_Arena(benchmark::State& state) {
  const auto s = informationGainArena();
  InformationGainField field{InformationGainParams{}};
  for (auto _ : state) benchmark::DoNotOptimize(field.compute(s.elevation, s.traversable).data());
  state.counters["traversals"] = static_cast<double>(field.lastTraversals());
}
BENCHMARK(BM_InformationGain_Arena)->Unit(benchmark::kMillisecond);

void BM_InformationGain_Arena_Naive(benchmark::State& state) {
  const auto s = informationGainArena();
  const InformationGainParams p{};
  InformationGainField field{p};
  const GridLayer<float>& fast = field.compute(s.elevation, s.traversable);
  GridLayer<float> naive;
  for (auto _ : state) {
    naive = naiveInformationGain(s, p);
    benchmark::DoNotOptimize(naive.data());
  }
  // Agreement of the shared ray tree with independent rays (they differ where two digital lines
  // to the same cell pass different cells next to a blocker).
  double total = 0.0, diff = 0.0;
  for (std::size_t i = 0; i < naive.size(); ++i) {
    total += naive.data()[i];
    diff += std::abs(naive.data()[i] - fast.data()[i]);
  }
  state.counters["relative_l1_difference"] = total > 0 ? diff / total : 0.0;
}
BENCHMARK(BM_InformationGain_Arena_Naive)->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_InformationGain_Arena_Update1m2(benchmark::State& state) {
  auto s = informationGainArena();
  InformationGainField field{InformationGainParams{}};
  field.compute(s.elevation, s.traversable);
  const CellBox box{{80, 40}, {99, 59}};  // 1 m x 1 m newly seen floor at the frontier
  bool flip = false;
  for (auto _ : state) {
    flip = !flip;
    for (int y = box.min.y; y <= box.max.y; ++y) {
      for (int x = box.min.x; x <= box.max.x; ++x) {
        s.elevation[CellIndex{x, y}] =
            flip ? 0.f : haptic_exploration::synthetic::kUnknownElevation;
        s.traversable[CellIndex{x, y}] = flip ? 1 : 0;
      }
    }
    benchmark::DoNotOptimize(field.update(s.elevation, s.traversable, box).data());
  }
}
BENCHMARK(BM_InformationGain_Arena_Update1m2)->Unit(benchmark::kMillisecond);

void BM_InformationGain_100x100m_Sparse(benchmark::State& state) {
  const auto s = informationGainBigMap();
  InformationGainField field{InformationGainParams{}};
  for (auto _ : state) benchmark::DoNotOptimize(field.compute(s.elevation, s.traversable).data());
  state.counters["traversals"] = static_cast<double>(field.lastTraversals());
}
BENCHMARK(BM_InformationGain_100x100m_Sparse)->Unit(benchmark::kMillisecond);

void BM_InformationGain_100x100m_Update1m2(benchmark::State& state) {
  auto s = informationGainBigMap();
  InformationGainField field{InformationGainParams{}};
  field.compute(s.elevation, s.traversable);
  const CellBox box{{120, 20}, {139, 39}};  // 1 m x 1 m seen next to the room's right wall
  bool flip = false;
  for (auto _ : state) {
    flip = !flip;
    for (int y = box.min.y; y <= box.max.y; ++y) {
      for (int x = box.min.x; x <= box.max.x; ++x) {
        s.elevation[CellIndex{x, y}] =
            flip ? 0.f : haptic_exploration::synthetic::kUnknownElevation;
        s.traversable[CellIndex{x, y}] = flip ? 1 : 0;
      }
    }
    benchmark::DoNotOptimize(field.update(s.elevation, s.traversable, box).data());
  }
  state.counters["traversals"] = static_cast<double>(field.lastTraversals());
}
BENCHMARK(BM_InformationGain_100x100m_Update1m2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
