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

namespace {

using haptic_exploration::CellBox;
using haptic_exploration::CellIndex;
using haptic_exploration::GridLayer;
using haptic_exploration::InformationGainField;
using haptic_exploration::InformationGainParams;

constexpr float kUnknown = std::numeric_limits<float>::quiet_NaN();

struct Scene {
  GridLayer<float> elevation;
  GridLayer<std::uint8_t> traversable;
};

// Known floor (noisy by +-5 mm) where `known`, walls 0.5 m on the arena border, boxes 0.3 m.
Scene arena() {
  const int w = 140, h = 100;  // 7 m x 5 m = 35 m^2
  Scene s{GridLayer<float>({0, 0}, w, h, kUnknown), GridLayer<std::uint8_t>({0, 0}, w, h, 0)};
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> noise(-0.005f, 0.005f);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const bool seen = x < 80 || (x < 100 && y < 40);  // about 60 % explored
      if (!seen) continue;
      const bool wall = x == 0 || y == 0 || y == h - 1 || (x == 70 && y > 30);  // + inner wall
      const bool box =
          (x >= 30 && x < 40 && y >= 40 && y < 52) || (x >= 55 && x < 62 && y >= 10 && y < 20);
      float e = noise(rng);
      if (wall) e = 0.5f;
      if (box) e = 0.3f;
      s.elevation[CellIndex{x, y}] = e;
      s.traversable[CellIndex{x, y}] = (wall || box) ? 0 : 1;
    }
  }
  return s;
}

// 2000 x 2000 cells; explored: a 12 m x 8 m room at the centre and a 20 m corridor, 1 m wide.
Scene bigMap() {
  const int n = 2000;
  Scene s{GridLayer<float>({-1000, -1000}, n, n, kUnknown),
          GridLayer<std::uint8_t>({-1000, -1000}, n, n, 0)};
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> noise(-0.005f, 0.005f);
  const auto reveal = [&](int x0, int y0, int x1, int y1) {
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const bool box = ((x / 40) % 3 == 0) && ((y / 40) % 3 == 0) && (x % 40 < 8) && (y % 40 < 8);
        s.elevation[CellIndex{x, y}] = box ? 0.4f : noise(rng);
        s.traversable[CellIndex{x, y}] = box ? 0 : 1;
      }
    }
  };
  reveal(-120, -80, 119, 79);  // 12 m x 8 m room
  reveal(120, -10, 519, 9);    // corridor 20 m x 1 m
  return s;
}

// The anchor: eq. (8) by casting one digital ray per (source, target) pair, with the same
// line-of-sight rule, no sharing of work.
GridLayer<float> naiveField(const Scene& s, const InformationGainParams& p) {
  const GridLayer<float> info = haptic_exploration::cellInformationLayer(s.elevation);
  GridLayer<float> out(s.elevation.origin(), s.elevation.width(), s.elevation.height(), 0.f);
  const double rc = p.sensor_range_m / p.resolution_m;
  const int r = static_cast<int>(std::floor(rc + 1e-9));
  for (std::size_t i = 0; i < out.size(); ++i) {
    const CellIndex src = out.cellAt(i);
    const float ground = s.elevation.data()[i];
    if (!s.traversable.data()[i] || std::isnan(ground)) continue;
    const double z = ground + p.camera_height_m;
    double sum = 0.0;
    for (int ty = -r; ty <= r; ++ty) {
      for (int tx = -r; tx <= r; ++tx) {
        if (tx * tx + ty * ty > rc * rc || (tx == 0 && ty == 0)) continue;
        const CellIndex t{src.x + tx, src.y + ty};
        if (!s.elevation.contains(t) || !std::isnan(s.elevation[t])) continue;
        const double visible = -p.camera_height_m / (std::hypot(tx, ty) * p.resolution_m);
        // Bresenham from the source to the target.
        const int adx = std::abs(tx), ady = std::abs(ty), sx = tx > 0 ? 1 : -1,
                  sy = ty > 0 ? 1 : -1;
        int err = adx - ady, x = 0, y = 0;
        bool seen = true;
        while (true) {
          const int e2 = 2 * err;
          if (e2 > -ady) {
            err -= ady;
            x += sx;
          }
          if (e2 < adx) {
            err += adx;
            y += sy;
          }
          if (x == tx && y == ty) break;
          const float e = s.elevation[CellIndex{src.x + x, src.y + y}];
          if (!std::isnan(e) && (e - z) / (std::hypot(x, y) * p.resolution_m) > visible) {
            seen = false;
            break;
          }
        }
        if (seen) sum += info[t];
      }
    }
    out.data()[i] = static_cast<float>(sum);
  }
  return out;
}

void BM_InformationGain_Arena(benchmark::State& state) {
  const Scene s = arena();
  InformationGainField field{InformationGainParams{}};
  for (auto _ : state) benchmark::DoNotOptimize(field.compute(s.elevation, s.traversable).data());
  state.counters["traversals"] = static_cast<double>(field.lastTraversals());
}
BENCHMARK(BM_InformationGain_Arena)->Unit(benchmark::kMillisecond);

void BM_InformationGain_Arena_Naive(benchmark::State& state) {
  const Scene s = arena();
  const InformationGainParams p{};
  InformationGainField field{p};
  const GridLayer<float>& fast = field.compute(s.elevation, s.traversable);
  GridLayer<float> naive;
  for (auto _ : state) {
    naive = naiveField(s, p);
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
  Scene s = arena();
  InformationGainField field{InformationGainParams{}};
  field.compute(s.elevation, s.traversable);
  const CellBox box{{80, 40}, {99, 59}};  // 1 m x 1 m newly seen floor at the frontier
  bool flip = false;
  for (auto _ : state) {
    flip = !flip;
    for (int y = box.min.y; y <= box.max.y; ++y) {
      for (int x = box.min.x; x <= box.max.x; ++x) {
        s.elevation[CellIndex{x, y}] = flip ? 0.f : kUnknown;
        s.traversable[CellIndex{x, y}] = flip ? 1 : 0;
      }
    }
    benchmark::DoNotOptimize(field.update(s.elevation, s.traversable, box).data());
  }
}
BENCHMARK(BM_InformationGain_Arena_Update1m2)->Unit(benchmark::kMillisecond);

void BM_InformationGain_100x100m_Sparse(benchmark::State& state) {
  const Scene s = bigMap();
  InformationGainField field{InformationGainParams{}};
  for (auto _ : state) benchmark::DoNotOptimize(field.compute(s.elevation, s.traversable).data());
  state.counters["traversals"] = static_cast<double>(field.lastTraversals());
}
BENCHMARK(BM_InformationGain_100x100m_Sparse)->Unit(benchmark::kMillisecond);

void BM_InformationGain_100x100m_Update1m2(benchmark::State& state) {
  Scene s = bigMap();
  InformationGainField field{InformationGainParams{}};
  field.compute(s.elevation, s.traversable);
  const CellBox box{{120, 20}, {139, 39}};  // 1 m x 1 m seen next to the room's right wall
  bool flip = false;
  for (auto _ : state) {
    flip = !flip;
    for (int y = box.min.y; y <= box.max.y; ++y) {
      for (int x = box.min.x; x <= box.max.x; ++x) {
        s.elevation[CellIndex{x, y}] = flip ? 0.f : kUnknown;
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
