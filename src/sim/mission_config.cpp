#include "haptic_exploration/sim/mission_config.hpp"

#include <filesystem>
#include <optional>
#include <stdexcept>

#include "haptic_exploration/common/yaml_config.hpp"

namespace haptic_exploration::sim {
namespace {

namespace fs = std::filesystem;

using Warn = std::function<void(const std::string&)>;

void warnUnknown(const YamlConfig& config, const std::string& below, const Warn& warn) {
  if (!warn) return;
  for (const std::string& key : config.unknownKeys(below)) {
    warn(config.message(key, "unknown key, ignored"));
  }
}

std::string below(const std::string& scope, const std::string& key) {
  return scope.empty() ? key : scope + "/" + key;
}

// Reads below `scope` ("" for a node's own file, "hexapod_sim" in one file).
class Scope {
 public:
  Scope(YamlConfig& config, const std::string& scope) : config_(config), active_(!scope.empty()) {
    if (active_) config_.push(scope);
  }
  ~Scope() {
    if (active_) config_.pop();
  }
  Scope(const Scope&) = delete;
  Scope& operator=(const Scope&) = delete;

 private:
  YamlConfig& config_;
  bool active_;
};

template <class Params>
void requireValid(const YamlConfig& config, const std::string& key, const Params& params) {
  if (const std::string m = params.validate(); !m.empty()) {
    throw ConfigError(config.message(key, m));
  }
}

// robot.yaml, as every node reads it into ~robot: the simulator's mounts, and the camera height
// of the explorer's information gain (the node takes it from the same description).
void readRobot(YamlConfig& config, const std::string& scope, MissionConfig& out, const Warn& warn) {
  {
    Scope s(config, scope);
    visitFields(config, out.simulator.robot);
  }
  warnUnknown(config, scope, warn);
  if (const std::string m = out.simulator.robot.validate(); !m.empty()) {
    throw ConfigError(config.message(below(scope, m.substr(0, m.find(' '))), m));
  }
  out.explorer.terrain.information_gain.camera_height_m =
      out.simulator.robot.cameraHeightAboveFloor();
}

// hexapod_sim.yaml: sim: and camera:, as the hexapod_sim node reads them.
void readSimulator(YamlConfig& config, const std::string& scope, MissionConfig& out,
                   const Warn& warn) {
  {
    Scope s(config, scope);
    visitNamespace(config, "sim", out.simulator);
    visitNamespace(config, "camera", out.camera);
  }
  warnUnknown(config, below(scope, "sim"), warn);
  warnUnknown(config, below(scope, "camera"), warn);
  requireValid(config, below(scope, "sim"), out.simulator);
  requireValid(config, below(scope, "camera"), out.camera);
}

// mission_thresholds.yaml, as every node reads it into ~thresholds.
void readThresholds(YamlConfig& config, const std::string& scope, MissionConfig& out,
                    const Warn& warn) {
  {
    Scope s(config, scope);
    visitFields(config, out.explorer.thresholds);
  }
  warnUnknown(config, scope, warn);
  if (const std::string m = out.explorer.thresholds.validate(); !m.empty()) {
    throw ConfigError(config.message(below(scope, m.substr(0, m.find(' '))), m));
  }
}

// explorer.yaml, as the explorer node reads it (nodes/node_settings.hpp, ExplorerSettings): its
// thresholds come from mission_thresholds.yaml, its learning switch and its mode from --mode.
void readExplorer(YamlConfig& config, const std::string& scope, MissionConfig& out,
                  const Warn& warn) {
  {
    Scope s(config, scope);
    SkippingVisitor<YamlConfig> explorer(
        config, {"explorer/thresholds", "explorer/terrain/learning_enabled", "explorer/mode",
                 "explorer/terrain/information_gain/camera_height_m"});
    visitNamespace(explorer, "explorer", out.explorer);
    // dynamic_reconfigure's parameters of the explorer node, honoured over the thresholds file.
    config("t_trav_m", out.explorer.thresholds.t_trav_m);
    config("f_trav_N", out.explorer.thresholds.f_trav_N);
    config("i_thr_nat", out.explorer.thresholds.i_thr_nat);
  }
  warnUnknown(config, below(scope, "explorer"), warn);
  // The explorer as it will run: thresholds handed to its components.
  requireValid(config, below(scope, "explorer"), out.explorer);
}

// haptic_fuser.yaml's calibration keys, as the haptic_fuser node reads them; the file's other
// keys (frames, rates, the haptic map's cells) configure that node alone.
void readCalibration(YamlConfig& config, const std::string& scope, MissionConfig& out) {
  {
    Scope s(config, scope);
    visitFields(config, out.calibration);
  }
  const std::string key = below(scope, "calibration_kind");
  requireValid(config, key, out.calibration);
  try {
    out.calibration.build();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(config.message(below(scope, "calibration_torques_Nm"), e.what()));
  }
}

// The one-file form: every file's contents under its name.
void readOneFile(YamlConfig& config, MissionConfig& out, const Warn& warn) {
  readRobot(config, "robot", out, warn);
  readSimulator(config, "hexapod_sim", out, warn);
  readThresholds(config, "mission_thresholds", out, warn);
  readExplorer(config, "explorer", out, warn);
  readCalibration(config, "haptic_fuser", out);
}

}  // namespace

MissionConfig loadMissionConfig(const std::string& path, const Warn& warn) {
  MissionConfig out;
  std::error_code ec;
  if (!fs::is_directory(path, ec)) {
    YamlConfig config = YamlConfig::fromFile(path);
    readOneFile(config, out, warn);
    return out;
  }
  bool any = false;
  const auto file = [&](const char* name) -> std::optional<YamlConfig> {
    const fs::path p = fs::path(path) / name;
    if (!fs::exists(p, ec)) return std::nullopt;
    any = true;
    return YamlConfig::fromFile(p.string());
  };
  if (auto robot = file("robot.yaml")) readRobot(*robot, "", out, warn);
  if (auto sim = file("hexapod_sim.yaml")) readSimulator(*sim, "", out, warn);
  if (auto thresholds = file("mission_thresholds.yaml")) readThresholds(*thresholds, "", out, warn);
  if (auto explorer = file("explorer.yaml")) {
    readExplorer(*explorer, "", out, warn);
  } else if (const std::string m = out.explorer.validate(); !m.empty()) {
    throw ConfigError(path + ": explorer: " + m);
  }
  if (auto fuser = file("haptic_fuser.yaml")) readCalibration(*fuser, "", out);
  if (!any) {
    throw ConfigError(path +
                      ": holds none of robot.yaml, hexapod_sim.yaml, explorer.yaml, "
                      "mission_thresholds.yaml, haptic_fuser.yaml");
  }
  return out;
}

void overlayMissionConfig(const std::string& file, MissionConfig& config, const Warn& warn) {
  YamlConfig yaml = YamlConfig::fromFile(file);
  readOneFile(yaml, config, warn);
}

}  // namespace haptic_exploration::sim
