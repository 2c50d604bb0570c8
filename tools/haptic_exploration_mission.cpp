// haptic_exploration_mission: the whole escape mission headless, in one process, no roscore.
//   haptic_exploration_mission --world <name|file.yaml> --mode proposed|baseline|frontier
//       --seed N [--descriptor ab|hist] [--config PATH] [--max-sim-time S] --out DIR
// Simulator, camera, robot and explorer come from the nodes' config files (--config, default
// the package's config/), as escape_mission.launch loads them. Writes DIR/report.json and PNG
// figures, prints progress while it runs. The flags: common/mission_cli.hpp.

#include <cstdio>
#include <exception>
#include <iostream>
#include <memory>

#include "common/mission_cli.hpp"
#include "common/tool_common.hpp"
#include "haptic_exploration/common/yaml_config.hpp"
#include "haptic_exploration/evaluation/output_files.hpp"

int main(int argc, char** argv) {
  using namespace haptic_exploration;
  using namespace haptic_exploration::tools;
  MissionCommand command;
  try {
    command = parseMissionCommand(argc, argv, [](const std::string& warning) {
      std::cerr << "haptic_exploration_mission: warning: " << warning << "\n";
    });
  } catch (const UsageError& e) {
    std::cerr << "haptic_exploration_mission: " << e.what() << "\n" << kMissionUsage;
    return 2;
  } catch (const ConfigError& e) {
    std::cerr << "haptic_exploration_mission: " << e.what() << "\n";
    return 2;
  }
  if (command.help) {
    std::cout << kMissionUsage;
    return 0;
  }
  const MissionParams& params = command.params;
  const std::string& out = command.out;
  const double progress_period = command.progress_period_s;
  std::unique_ptr<MissionRunner> runner_ptr;
  try {
    // The world file (its budgets included) and the parameters are input: refusing them is a
    // usage error, exit 2, naming the key.
    runner_ptr = std::make_unique<MissionRunner>(params);
  } catch (const std::invalid_argument& e) {
    std::cerr << "haptic_exploration_mission: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "haptic_exploration_mission: " << e.what() << "\n";
    return 1;
  }
  MissionRunner& runner = *runner_ptr;
  try {
    evaluation::makeOutputDirectory(out);
    const ForcePredictorParams& predictor = params.explorer.terrain.predictor;
    std::printf(
        "mission: world %s, mode %s, descriptor %s (l_exp %.2f), seed %u, max sim time %.0f s, "
        "reachable floor %.1f m^2\n",
        runner.world().name.c_str(), toString(params.mode), descriptorName(predictor.descriptor),
        predictor.gp.lengthscale, params.seed, params.max_sim_time_s,
        runner.world().reachableFloorArea_m2(0.02));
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
    std::printf("unresolved apparent-obstacle cells above I_thr: %zu",
                result.unresolved_obstacle_cells);
    if (result.unresolved_obstacle_cells > 0) {
      std::printf(" (mean %.2f nat)", result.unresolved_mean_entropy_nat);
    }
    std::printf("\n");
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
          "%.2f nat), %3zu haptic cells %6.2f N, %4zu unresolved\n",
          o.name.c_str(), o.kind.c_str(), o.push_force_N, o.predicted_cells,
          o.mean_predicted_force_N, 100.0 * o.traversable_fraction, o.mean_entropy_nat,
          o.haptic_cells, o.mean_haptic_force_N, o.unresolved_cells);
    }
    if (result.unresolved_obstacle_cells > 0) {
      std::printf(
          "unresolved cells on walls %zu, outside every object %zu (%zu of them outside "
          "every section)\n",
          result.unresolved_on_walls, result.unresolved_elsewhere,
          result.unresolved_outside_sections);
    }
    std::printf("wrote %zu files to %s/\n", files.size(), out.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "haptic_exploration_mission: " << e.what() << "\n";
    return 1;
  }
}
