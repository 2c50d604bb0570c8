// Real-time factor of the headless simulator: the robot walks through arena_indoor from the
// office room through both purple curtains into section 3 (and ends against the far wall), with
// the bumper sampled at 300 Hz and odometry at 200 Hz. The camera is not rendered here (the
// renderer has its own benchmark). Anchor, in the same run: the same walk with the curtains
// removed from the world, i.e. what the cloth costs.
//
//   ./build/bench/sim_bench --benchmark_counters_tabular=true

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>

#include "haptic_exploration/sim/simulator.hpp"
#include "haptic_exploration/sim/world_loader.hpp"

namespace hs = haptic_exploration::sim;

namespace {

constexpr double kWalkSim_s = 45.0;  // 0.3 m/s from x = -6 to the end wall at x = 7

void runWalk(benchmark::State& state, bool with_curtains) {
  hs::WorldDescription world = hs::loadWorld("arena_indoor");
  if (!with_curtains) {
    world.objects.erase(std::remove_if(world.objects.begin(), world.objects.end(),
                                       [](const hs::WorldObject& o) {
                                         return o.kind == hs::ObjectKind::kCloth;
                                       }),
                        world.objects.end());
  }
  double sim_seconds = 0.0;
  std::size_t bumper_samples = 0;
  double x_end = 0.0;
  const std::clock_t cpu_start = std::clock();
  const auto wall_start = std::chrono::steady_clock::now();
  for (auto _ : state) {
    hs::Simulator sim(world);
    sim.setCommand({0.3, 0.0, 0.0});
    for (double t = 0.0; t < kWalkSim_s; t += 0.1) {
      sim.advance(0.1);
      bumper_samples += sim.takeBumperSamples().size();
      sim.takeOdometrySamples();
    }
    sim_seconds += sim.time();
    x_end = sim.T_world_base().translation().x();
  }
  const double cpu_s = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  // Sim seconds per CPU second of this (single-threaded) process: the one-core figure, robust
  // to the other jobs sharing the machine; the wall-clock factor is reported next to it.
  state.counters["rtf_cpu"] = sim_seconds / cpu_s;
  state.counters["rtf_wall"] = sim_seconds / wall_s;
  state.counters["bumper_hz"] = static_cast<double>(bumper_samples) / sim_seconds;
  state.counters["through_both"] = x_end > 2.3 ? 1.0 : 0.0;  // past the second curtain
}

void BM_ArenaWalkBothCurtains(benchmark::State& state) { runWalk(state, true); }
void BM_ArenaWalkNoCurtainsAnchor(benchmark::State& state) { runWalk(state, false); }

}  // namespace

BENCHMARK(BM_ArenaWalkBothCurtains)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_ArenaWalkNoCurtainsAnchor)->Unit(benchmark::kMillisecond)->Iterations(3);

BENCHMARK_MAIN();
