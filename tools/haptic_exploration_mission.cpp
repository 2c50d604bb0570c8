// haptic_exploration_mission: the whole escape mission headless, in one process, no roscore.
//   haptic_exploration_mission --world <name|file.yaml> --mode proposed|baseline --seed N
//                              [--config PATH] [--max-sim-time S] --out DIR
// Simulator, camera, robot and explorer come from the nodes' config files (--config, default
// the package's config/), as escape_mission.launch loads them. Writes DIR/report.json and PNG
// figures, prints progress while it runs.

#include <cstdio>
#include <exception>
#include <iostream>

#include "common/mission_runner.hpp"
#include "common/tool_common.hpp"
#include "haptic_exploration/common/yaml_config.hpp"
#include "haptic_exploration/evaluation/output_files.hpp"

namespace {

constexpr const char* kUsage =
    "usage: haptic_exploration_mission --world <name|file.yaml> --mode proposed|baseline\n"
    "                                  --seed N [--config PATH] [--max-sim-time S] --out DIR\n"
    "  --world         world name in worlds/ (arena_indoor, outdoor_terrains) or a YAML file\n"
    "  --mode          proposed (learn by touch) or baseline (apparent obstacles untraversable)\n"
    "  --seed          seed of every random source (default 1)\n"
    "  --config        the nodes' config: a directory with hexapod_sim.yaml, explorer.yaml and\n"
    "                  mission_thresholds.yaml, or one YAML file with them under their names\n"
    "                  (default: the package's config/)\n"
    "  --max-sim-time  stop after this much simulated time [s] (default 1800)\n"
    "  --out           output folder for report.json and the figures\n"
    "  --progress      progress line period in sim time [s] (default 30)\n";

}  // namespace

int main(int argc, char** argv) {
  using namespace haptic_exploration;
  using namespace haptic_exploration::tools;
  tools::MissionParams params;
  std::string out;
  double progress_period = 30.0;
  try {
    const CommandLine cl(argc, argv,
                         {"world", "mode", "seed", "config", "max-sim-time", "out", "progress"});
    if (cl.flag("help")) {
      std::cout << kUsage;
      return 0;
    }
    const std::string config_path = cl.value("config", defaultConfigPath());
    try {
      params = missionParams(loadMissionConfig(config_path, [](const std::string& warning) {
        std::cerr << "haptic_exploration_mission: warning: " << warning << "\n";
      }));
    } catch (const ConfigError& e) {
      std::cerr << "haptic_exploration_mission: " << e.what() << "\n";
      return 2;
    }
    params.world = cl.value("world", "arena_indoor");
    const std::string mode = cl.value("mode", "proposed");
    if (mode != "proposed" && mode != "baseline") {
      throw UsageError("--mode must be 'proposed' or 'baseline', got '" + mode + "'");
    }
    params.learning = mode == "proposed";
    const long seed = cl.integer("seed", 1);
    if (seed < 0 || seed > 0xffffffffL) throw UsageError("--seed must be in [0, 2^32)");
    params.seed = static_cast<std::uint32_t>(seed);
    params.max_sim_time_s = cl.number("max-sim-time", params.max_sim_time_s);
    if (!(params.max_sim_time_s > 0.0)) throw UsageError("--max-sim-time must be > 0");
    progress_period = cl.number("progress", progress_period);
    if (!(progress_period > 0.0)) throw UsageError("--progress must be > 0");
    out = cl.required("out");
  } catch (const UsageError& e) {
    std::cerr << "haptic_exploration_mission: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    evaluation::makeOutputDirectory(out);
    MissionRunner runner(params);
    std::printf(
        "mission: world %s, mode %s, seed %u, max sim time %.0f s, reachable floor %.1f m^2\n",
        runner.world().name.c_str(), params.learning ? "proposed" : "baseline", params.seed,
        params.max_sim_time_s, runner.world().reachableFloorArea_m2(0.02));
    std::fflush(stdout);
    const evaluation::MissionResult result = runner.run(
        [](const evaluation::MissionSample& s) {
          std::printf(
              "  t=%6.0f s  explored %5.1f m^2  mode %-13s reflex %-12s haptic %5zu  "
              "obstacles %5zu (sure %5zu, passable %5zu)%s%s\n",
              s.sim_time_s, s.explored_area_m2, s.reason.c_str(), s.reflex.c_str(),
              s.haptic_readings, s.predictions.obstacle_cells, s.predictions.sure,
              s.predictions.traversable, s.detail.empty() ? "" : "  ", s.detail.c_str());
          std::fflush(stdout);
        },
        progress_period);
    const auto files = writeMissionReport(runner, result, out);
    std::printf("finished: %s (%s) after %.0f s sim (%.1f s wall, %.1fx real time)\n",
                result.finished_reason.c_str(), runner.explorer().status().detail.c_str(),
                result.sim_time_s, result.wall_time_s,
                result.wall_time_s > 0 ? result.sim_time_s / result.wall_time_s : 0.0);
    std::printf("explored %.1f of %.1f m^2 reachable (%.0f %%); sections:", result.explored_area_m2,
                result.reachable_area_m2, 100.0 * result.explored_fraction);
    for (const evaluation::SectionResult& s : result.sections) {
      std::printf(" %s %.0f%%%s", s.name.c_str(),
                  s.reachable_area_m2 > 0 ? 100.0 * s.explored_area_m2 / s.reachable_area_m2 : 0.0,
                  s.explored ? " (explored)" : "");
    }
    std::printf("\nhaptic: %zu readings in %zu cells, %zu sampling reflexes, %zu decisions\n",
                result.haptic_samples, result.haptic_cells, result.samplings, result.decisions);
    for (const evaluation::ObjectResult& o : result.objects) {
      if (o.predicted_cells == 0 && o.haptic_cells == 0) continue;
      std::printf(
          "object %-22s %-6s truth %5.1f N: %4zu cells predicted %5.2f N (%3.0f %% passable, "
          "%.2f nat), %3zu haptic cells %6.2f N\n",
          o.name.c_str(), o.kind.c_str(), o.push_force_N, o.predicted_cells,
          o.mean_predicted_force_N, 100.0 * o.traversable_fraction, o.mean_entropy_nat,
          o.haptic_cells, o.mean_haptic_force_N);
    }
    std::printf("wrote %zu files to %s/\n", files.size(), out.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "haptic_exploration_mission: " << e.what() << "\n";
    return 1;
  }
}
