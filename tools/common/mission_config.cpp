#include "common/mission_config.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace haptic_exploration::tools {

namespace fs = std::filesystem;

std::string defaultConfigPath() {
  std::vector<std::string> dirs;
#ifdef HAPTIC_EXPLORATION_SOURCE_DIR
  dirs.push_back(std::string(HAPTIC_EXPLORATION_SOURCE_DIR) + "/config");
#endif
#ifdef HAPTIC_EXPLORATION_SHARE_DIR
  dirs.push_back(std::string(HAPTIC_EXPLORATION_SHARE_DIR) + "/config");
#endif
  std::error_code ec;
  for (const std::string& dir : dirs) {
    if (fs::exists(fs::path(dir) / "explorer.yaml", ec)) return dir;
  }
  return "config";
}

}  // namespace haptic_exploration::tools
