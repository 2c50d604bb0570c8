#include "haptic_exploration/version.hpp"

namespace haptic_exploration {

// HAPTIC_EXPLORATION_VERSION comes from package.xml through CMake.
const char* versionString() { return HAPTIC_EXPLORATION_VERSION; }

}  // namespace haptic_exploration
