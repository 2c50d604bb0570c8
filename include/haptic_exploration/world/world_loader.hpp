#pragma once
// Loads a world description from YAML (yaml-cpp). File format: see worlds/arena_indoor.yaml,
// whose header documents every key. Units are part of the key names (size_m, position_m,
// yaw_deg, color_rgb, push_force_N, mass_kg).

#include <string>

#include "haptic_exploration/world/world_description.hpp"

namespace haptic_exploration::world {

/// Turns a world name or path into a file path.
/// - A value ending in ".yaml" or containing '/' is taken as a path as it is.
/// - A bare name ("arena_indoor") is looked up as <dir>/<name>.yaml in, in this order:
///   $HAPTIC_EXPLORATION_WORLDS_DIR, $HAPTIC_EXPLORATION_DATA_DIR/worlds, the source tree's
///   worlds/ (compiled in), the installed share/haptic_exploration/worlds (compiled in) and
///   ./worlds.
/// Throws std::runtime_error listing the directories tried when a bare name is not found.
std::string resolveWorldPath(const std::string& path_or_name);

/// Reads and validates a world file.
/// Throws std::runtime_error for a missing file, a YAML syntax error, a missing, unknown or
/// malformed key, or a bad value; the message names the file, the key (as a path such as
/// `objects[3].size_m`) and the 1-based line number. Throws std::invalid_argument naming the
/// file, the key and the limit for a world beyond the budgets of world_limits.hpp (a ground,
/// cloth or stalk patch too large or too fine to build).
WorldDescription loadWorld(const std::string& path_or_name);

/// Same as loadWorld but from YAML text; `source_name` is used in error messages.
WorldDescription loadWorldFromString(const std::string& yaml_text,
                                     const std::string& source_name = "<string>");

}  // namespace haptic_exploration::world
