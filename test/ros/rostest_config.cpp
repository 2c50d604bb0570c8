// Runs under rostest (config.test): every config/<node>.yaml, loaded by roslaunch into /<node>
// (and config/mission_thresholds.yaml into /<node>/thresholds), reads onto the node's settings
// with no unread key, passes validate(), and equals config_specs.hpp's settings; and
// haptic_exploration_mission's loader (sim::loadMissionConfig), reading the same files, builds the
// simulator, camera and explorer the nodes load, field by field.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include "config_specs.hpp"
#include "config_visitors.hpp"
#include "haptic_exploration/sim/mission_config.hpp"
#include "parameters.hpp"
#include "settings_loader.hpp"

namespace haptic_exploration::nodes {
namespace {

TEST(ConfigFiles, LoadOntoTheSettingsWithoutUnreadKeysAndEqualTheDefaults) {
  int checked = 0;
  forEachNodeConfig([&](const std::string& name, auto& defaults, const std::set<std::string>&) {
    SCOPED_TRACE(name);
    auto loaded = defaults;
    ParamReader reader = ParamReader::fromNodeHandle(ros::NodeHandle("/" + name));
    ASSERT_NO_THROW(visitFields(reader, loaded));
    // The thresholds file is a node of its own here (one file, loaded into each ~thresholds).
    EXPECT_EQ(reader.unreadKeys(), std::vector<std::string>{});
    EXPECT_NO_THROW(requireValid(loaded, name));
    FlatCollector a, b;
    visitFields(a, defaults);
    visitFields(b, loaded);
    EXPECT_GE(a.fields.size(), 3u);  // mission_thresholds has three
    for (const auto& [key, value] : a.fields) EXPECT_EQ(b.fields[key], value) << key;
    ++checked;
  });
  EXPECT_EQ(checked, 8);
}

/// Every field of the params as the Explorer runs them, the components' handed copies included
/// (ExplorerParams' own list skips those).
std::map<std::string, std::string> usedExplorer(const ExplorerParams& params) {
  ExplorerParams used = withThresholds(params, params.thresholds);
  FlatCollector c;
  visitFields(c, used);
  visitNamespace(c, "terrain", used.terrain);
  visitNamespace(c, "strategy", used.strategy);
  visitNamespace(c, "reflexes", used.reflexes);
  return c.fields;
}

template <class Params>
std::map<std::string, std::string> flat(Params params) {
  FlatCollector c;
  visitFields(c, params);
  return c.fields;
}

void expectSameFields(const std::map<std::string, std::string>& nodes,
                      const std::map<std::string, std::string>& tool) {
  EXPECT_GT(nodes.size(), 10u);
  EXPECT_EQ(nodes.size(), tool.size());
  for (const auto& [key, value] : nodes) {
    const auto t = tool.find(key);
    ASSERT_NE(t, tool.end()) << key;
    EXPECT_EQ(t->second, value) << key;
  }
}

TEST(ConfigFiles, TheMissionToolRunsTheSimulatorCameraRobotAndExplorerTheNodesLoad) {
  // What hexapod_sim and explorer load from the parameter server (roslaunch put config/ there).
  ParamReader sim_reader = ParamReader::fromNodeHandle(ros::NodeHandle("/hexapod_sim"));
  const auto sim = loadSettings<HexapodSimSettings>(sim_reader);
  ParamReader explorer_reader = ParamReader::fromNodeHandle(ros::NodeHandle("/explorer"));
  const auto explorer = loadSettings<ExplorerSettings>(explorer_reader);
  // What haptic_exploration_mission builds from the same files with the core's YAML reader.
  std::vector<std::string> warnings;
  const sim::MissionConfig tool =
      sim::loadMissionConfig(HAPTIC_EXPLORATION_SOURCE_DIR "/config",
                             [&](const std::string& w) { warnings.push_back(w); });
  EXPECT_EQ(warnings, std::vector<std::string>{});
  SCOPED_TRACE("simulator and robot");
  expectSameFields(flat(sim.sim), flat(tool.simulator));
  expectSameFields(flat(sim.sim.robot), flat(tool.simulator.robot));
  EXPECT_EQ(explorer.robot.cameraHeightAboveFloor(),
            tool.explorer.terrain.information_gain.camera_height_m);
  SCOPED_TRACE("camera");
  expectSameFields(flat(sim.camera), flat(tool.camera));
  SCOPED_TRACE("explorer");
  // The tool sets the learning switch from --mode as the launch sets ~learning; proposed here.
  ExplorerParams tool_explorer = tool.explorer;
  tool_explorer.terrain.learning_enabled = explorer.learning;
  expectSameFields(usedExplorer(explorer.explorer), usedExplorer(tool_explorer));
  EXPECT_EQ(tool.camera.ambient, 0.85);  // the office light, the one value of both drivers
}

TEST(ConfigFiles, AnInvalidValueIsRefusedNamingTheField) {
  ros::NodeHandle nh("/bad_mapper");
  nh.setParam("thresholds/t_trav_m", -0.12);
  ParamReader reader = ParamReader::fromNodeHandle(nh);
  try {
    loadSettings<ElevationMapperSettings>(reader);
    FAIL() << "a negative t_trav passed";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("/bad_mapper: thresholds/t_trav_m"), std::string::npos)
        << e.what();
  }
}

TEST(ConfigFiles, AWrongTypeIsRefusedNamingTheParameter) {
  ros::NodeHandle nh("/bad_fuser");
  nh.setParam("haptic/bumper_width_m", std::string("wide"));
  HapticFuserSettings settings;
  ParamReader reader = ParamReader::fromNodeHandle(nh);
  try {
    visitFields(reader, settings);
    FAIL() << "a string for a double passed";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("/bad_fuser/haptic/bumper_width_m"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace haptic_exploration::nodes

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "config_probe");
  return RUN_ALL_TESTS();
}
