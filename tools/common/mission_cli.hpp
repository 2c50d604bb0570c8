#pragma once
// The command line of haptic_exploration_mission (DESIGN.md, "Command-line programs"):
//   haptic_exploration_mission --world <name|file.yaml> --mode proposed|baseline|frontier
//       --seed N [--descriptor ab|hist] [--config PATH] [--max-sim-time S] --out DIR
// parsed into the mission it runs, so the tests check the flags and their errors without
// starting a mission. Bad usage and a bad config both exit 2.

#include <functional>
#include <optional>
#include <string>

#include "common/mission_runner.hpp"
#include "haptic_exploration/learning/force_predictor.hpp"

namespace haptic_exploration::tools {

/// --help text (also printed after a usage error).
extern const char* const kMissionUsage;

struct MissionCommand {
  bool help = false;  ///< --help: print kMissionUsage, run nothing
  MissionParams params;
  std::string out;
  double progress_period_s = 30.0;
};

/// l_exp of Table 3 for a descriptor: 1 for A^AB, 0.4 for A^hist.
double table3Lengthscale(DescriptorKind descriptor);

/// The world's default descriptor: A^hist for `outdoor_terrains` (by name or file stem; the
/// paper's outdoor experiment, Sec. 5.3), A^AB elsewhere.
DescriptorKind defaultDescriptor(const std::string& world);

/// Sets the descriptor of `predictor` and its l_exp. The descriptor is `flag` when given, else
/// A^hist when the config chose it, else defaultDescriptor(world). l_exp is the config's when it
/// set one other than Table 3's value for the config's own descriptor (an explicit choice),
/// else Table 3's for the descriptor chosen.
void chooseDescriptor(ForcePredictorParams& predictor, std::optional<DescriptorKind> flag,
                      const std::string& world);

/// The world's own settings file, empty for none: for `outdoor_terrains` (by name or file stem)
/// config/calibration/outdoor_terrains.yaml of `package_config_dir`, the bumper calibration of the
/// paper's outdoor experiment (Fig. 13's cubic, of the simulated bumper) and the training-force
/// clamp that goes with it.
std::string defaultCalibrationFile(const std::string& world, const std::string& package_config_dir);

/// Lays the world's settings file (defaultCalibrationFile) over `config` when the config keeps
/// Table 4; a config that sets a calibration of its own keeps it and its clamp.
/// @throw ConfigError naming the file for a settings file that cannot be read.
void chooseCalibration(MissionConfig& config, const std::string& world,
                       const std::string& package_config_dir,
                       const std::function<void(const std::string&)>& warn = {});

/// "ab" or "hist".
const char* descriptorName(DescriptorKind descriptor);

/// Parses the command line and loads the config it names (--config, default the package's).
/// @throw UsageError naming the flag for bad usage, ConfigError naming file and key for a bad
///        config (both: exit 2).
MissionCommand parseMissionCommand(int argc, const char* const* argv,
                                   const std::function<void(const std::string&)>& warn = {});

}  // namespace haptic_exploration::tools
