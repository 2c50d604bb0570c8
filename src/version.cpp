#include "haptic_exploration/version.hpp"

namespace haptic_exploration {

const char* versionString() { return "0.1.0"; }

}  // namespace haptic_exploration
