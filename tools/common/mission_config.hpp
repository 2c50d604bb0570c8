#pragma once
// The tools' view of the mission settings: sim::loadMissionConfig (the simulator library reads
// the package's config/ the way the nodes do, sim/mission_config.hpp) and where the tools find
// that config/.

#include <string>

#include "haptic_exploration/sim/mission_config.hpp"

namespace haptic_exploration::tools {

using sim::loadMissionConfig;
using sim::MissionConfig;

/// The package's own config/: the source tree's, else the installed share directory's, else
/// ./config.
std::string defaultConfigPath();

}  // namespace haptic_exploration::tools
