// Real-time factor of the headless simulator (issue 5): the robot walks through arena_indoor
// from the office room through both purple curtains into section 3 and ends against the far
// wall, the bumper sampled at 300 Hz and odometry at 200 Hz; with or without the RGB-D camera
// rendered at 320 x 240 / 5 Hz (scene meshes collected from the simulator, including the
// deforming cloth). A steering loop on the ground-truth pose keeps the robot on the corridor
// axis (y = 0), standing in for the mission's path follower.
// Anchor, in the same run: the same walk with the curtains removed from the world (what the
// cloth costs).
//
//   ./build/bench/sim_bench --benchmark_counters_tabular=true

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>

#include "haptic_exploration/sim/rgbd_camera.hpp"
#include "haptic_exploration/sim/simulator.hpp"
#include "haptic_exploration/world/world_loader.hpp"

namespace hs = haptic_exploration::sim;
namespace hw = haptic_exploration::world;

namespace {

constexpr double kWalkSim_s = 45.0;  // 0.3 m/s from x = -6 to the end wall at x = 7
constexpr double kControl_s = 0.1;

void runWalk(benchmark::State& state, bool with_curtains, bool with_camera, hs::RobotModel model) {
  hw::WorldDescription world = hw::loadWorld("arena_indoor");
  if (!with_curtains) {
    world.objects.erase(
        std::remove_if(world.objects.begin(), world.objects.end(),
                       [](const hw::WorldObject& o) { return o.kind == hw::ObjectKind::kCloth; }),
        world.objects.end());
  }
  hs::SimulatorParams params;
  params.robot_model = model;
  double sim_seconds = 0.0;
  std::size_t bumper_samples = 0, frames = 0, valid_pixels = 0;
  double x_end = 0.0;
  const std::clock_t cpu_start = std::clock();
  const auto wall_start = std::chrono::steady_clock::now();
  for (auto _ : state) {
    hs::Simulator sim(world, params);
    hs::RgbdCamera camera;
    haptic_exploration::RgbdFrame frame;
    std::vector<hs::ColoredMesh> scene;
    double next_frame_s = 0.0;
    for (double t = 0.0; t < kWalkSim_s; t += kControl_s) {
      const Eigen::Isometry3d T = sim.T_world_base();
      const double yaw = std::atan2(T.linear()(1, 0), T.linear()(0, 0));
      sim.setCommand({0.3, 0.0, -2.0 * yaw - 3.0 * T.translation().y()});
      sim.advance(kControl_s);
      bumper_samples += sim.takeBumperSamples().size();
      sim.takeOdometrySamples();
      if (with_camera && sim.time() + 1e-9 >= next_frame_s) {
        next_frame_s += camera.period_s();
        scene.clear();
        sim.collectSceneMeshes(scene);
        camera.render(scene, sim.cameraPose(), sim.time(), frame);
        ++frames;
        valid_pixels += static_cast<std::size_t>(frame.cloud_optical.size());
      }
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
  state.counters["camera_hz"] = static_cast<double>(frames) / sim_seconds;
  state.counters["through_both"] = x_end > 2.3 ? 1.0 : 0.0;  // past the second curtain
  if (frames > 0) state.counters["valid_px"] = static_cast<double>(valid_pixels) / frames;
}

void BM_FastBothCurtains(benchmark::State& s) { runWalk(s, true, false, hs::RobotModel::kFast); }
void BM_FastBothCurtainsCamera(benchmark::State& s) {
  runWalk(s, true, true, hs::RobotModel::kFast);
}
void BM_FastNoCurtainsAnchor(benchmark::State& s) {
  runWalk(s, false, false, hs::RobotModel::kFast);
}
void BM_MultibodyBothCurtains(benchmark::State& s) {
  runWalk(s, true, false, hs::RobotModel::kMultibody);
}
void BM_MultibodyBothCurtainsCamera(benchmark::State& s) {
  runWalk(s, true, true, hs::RobotModel::kMultibody);
}

}  // namespace

BENCHMARK(BM_FastBothCurtains)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_FastBothCurtainsCamera)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_FastNoCurtainsAnchor)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_MultibodyBothCurtains)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_MultibodyBothCurtainsCamera)->Unit(benchmark::kMillisecond)->Iterations(1);

BENCHMARK_MAIN();
