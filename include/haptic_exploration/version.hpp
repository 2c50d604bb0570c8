#pragma once

namespace haptic_exploration {

/// Version of the library this program was linked against, "MAJOR.MINOR.PATCH".
const char* versionString();

}  // namespace haptic_exploration
