#include "common/mission_cli.hpp"

#include <filesystem>

#include "common/mission_config.hpp"
#include "common/tool_common.hpp"

namespace haptic_exploration::tools {

const char* const kMissionUsage =
    "usage: haptic_exploration_mission --world <name|file.yaml> --mode proposed|baseline|frontier\n"
    "                                  --seed N [--descriptor ab|hist] [--config PATH]\n"
    "                                  [--max-sim-time S] --out DIR\n"
    "  --world         world name in worlds/ (arena_indoor, outdoor_terrains) or a YAML file\n"
    "                  (default arena_indoor)\n"
    "  --mode          proposed (Algorithm 2, learns by touch), baseline (the paper's baseline:\n"
    "                  apparent obstacles untraversable) or frontier (explore_lite's frontier\n"
    "                  exploration, apparent obstacles are walls) (default proposed)\n"
    "  --seed          seed of every random source (default 1)\n"
    "  --descriptor    appearance descriptor of the GP: ab (A^AB, l_exp 1) or hist (A^hist,\n"
    "                  l_exp 0.4), Table 3 (default ab; hist in outdoor_terrains, Sec. 5.3, or\n"
    "                  when the config chooses hist); a config lengthscale other than Table 3's\n"
    "                  for the config's descriptor is kept\n"
    "  --config        the nodes' config: a directory with robot.yaml, hexapod_sim.yaml,\n"
    "                  explorer.yaml, mission_thresholds.yaml and haptic_fuser.yaml (its bumper\n"
    "                  calibration), or one YAML file with them under their names (default: the\n"
    "                  package's config/); an invalid value exits 2. A config that keeps Table 4\n"
    "                  runs outdoor_terrains with config/calibration/outdoor_terrains.yaml laid\n"
    "                  over it (Fig. 13's cubic, as the paper calibrated its outdoor experiment,\n"
    "                  and the GP's training-force clamp at the cubic's last pair, 18.31 N)\n"
    "  --max-sim-time  stop after this much simulated time [s] (default 1800)\n"
    "  --out           output folder for report.json and the figures\n"
    "  --progress      progress line period in sim time [s] (default 30)\n"
    "report.json's finished_reason: finished (Algorithm 2's condition holds everywhere),\n"
    "finished_unprobeable (obstacle cells above I_thr left that could not be probed),\n"
    "all_goals_tried, max_sim_time or stopped; unresolved_obstacle_cells counts the cells left.\n"
    "Exit status: 0 done, 1 runtime error, 2 bad usage or bad config.\n";

double table3Lengthscale(DescriptorKind descriptor) {
  return descriptor == DescriptorKind::kAb ? 1.0 : 0.4;
}

const char* descriptorName(DescriptorKind descriptor) {
  return descriptor == DescriptorKind::kAb ? "ab" : "hist";
}

namespace {
// The paper's outdoor experiment (Sec. 5.3), named or given as a file.
bool isOutdoorTerrains(const std::string& world) {
  return world == "outdoor_terrains" ||
         std::filesystem::path(world).stem().string() == "outdoor_terrains";
}
}  // namespace

DescriptorKind defaultDescriptor(const std::string& world) {
  return isOutdoorTerrains(world) ? DescriptorKind::kHistogram : DescriptorKind::kAb;
}

std::string defaultCalibrationFile(const std::string& world,
                                   const std::string& package_config_dir) {
  if (!isOutdoorTerrains(world)) return {};
  return (std::filesystem::path(package_config_dir) / "calibration" / "outdoor_terrains.yaml")
      .string();
}

void chooseCalibration(MissionConfig& config, const std::string& world,
                       const std::string& package_config_dir,
                       const std::function<void(const std::string&)>& warn) {
  if (config.calibration != BumperCalibrationParams{}) return;
  const std::string file = defaultCalibrationFile(world, package_config_dir);
  if (!file.empty()) sim::overlayMissionConfig(file, config, warn);
}

void chooseDescriptor(ForcePredictorParams& predictor, std::optional<DescriptorKind> flag,
                      const std::string& world) {
  const DescriptorKind configured = predictor.descriptor;
  const bool explicit_lengthscale = predictor.gp.lengthscale != table3Lengthscale(configured);
  DescriptorKind chosen = defaultDescriptor(world);
  if (configured == DescriptorKind::kHistogram) chosen = DescriptorKind::kHistogram;
  if (flag) chosen = *flag;
  predictor.descriptor = chosen;
  if (!explicit_lengthscale) predictor.gp.lengthscale = table3Lengthscale(chosen);
}

MissionCommand parseMissionCommand(int argc, const char* const* argv,
                                   const std::function<void(const std::string&)>& warn) {
  MissionCommand command;
  const CommandLine cl(
      argc, argv,
      {"world", "mode", "seed", "descriptor", "config", "max-sim-time", "out", "progress"});
  if (cl.flag("help")) {
    command.help = true;
    return command;
  }
  // The flags first: a bad flag is reported before the config is read.
  const std::string world = cl.value("world", "arena_indoor");
  if (world.empty()) throw UsageError("--world must name a world or a YAML file");
  const std::string mode = cl.value("mode", "proposed");
  ExplorationMode exploration_mode = ExplorationMode::kProposed;
  if (mode == "baseline") {
    exploration_mode = ExplorationMode::kBaseline;
  } else if (mode == "frontier") {
    exploration_mode = ExplorationMode::kFrontier;
  } else if (mode != "proposed") {
    throw UsageError("--mode must be 'proposed', 'baseline' or 'frontier', got '" + mode + "'");
  }
  std::optional<DescriptorKind> descriptor;
  if (cl.has("descriptor")) {
    const std::string name = cl.value("descriptor", "");
    if (name == "ab") {
      descriptor = DescriptorKind::kAb;
    } else if (name == "hist") {
      descriptor = DescriptorKind::kHistogram;
    } else {
      throw UsageError("--descriptor must be 'ab' or 'hist', got '" + name + "'");
    }
  }
  const long seed = cl.integer("seed", 1);
  if (seed < 0 || seed > 0xffffffffL) throw UsageError("--seed must be in [0, 2^32)");
  double max_sim_time_s = cl.number("max-sim-time", MissionParams{}.max_sim_time_s);
  if (!(max_sim_time_s > 0.0)) throw UsageError("--max-sim-time must be > 0");
  command.progress_period_s = cl.number("progress", command.progress_period_s);
  if (!(command.progress_period_s > 0.0)) throw UsageError("--progress must be > 0");
  command.out = cl.required("out");
  if (command.out.empty()) throw UsageError("--out must name a folder");

  MissionConfig config = loadMissionConfig(cl.value("config", defaultConfigPath()), warn);
  chooseCalibration(config, world, defaultConfigPath(), warn);
  command.params = missionParams(config);
  command.params.world = world;
  command.params.mode = exploration_mode;
  command.params.seed = static_cast<std::uint32_t>(seed);
  command.params.max_sim_time_s = max_sim_time_s;
  chooseDescriptor(command.params.explorer.terrain.predictor, descriptor, world);
  return command;
}

}  // namespace haptic_exploration::tools
