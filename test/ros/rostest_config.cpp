// Runs under rostest (config.test): every config/<node>.yaml, loaded by roslaunch into /<node>,
// reads onto the node's settings with no unread key, passes validate(), and equals the structs'
// defaults (the core's default is the only default).
#include <gtest/gtest.h>
#include <ros/ros.h>

#include "config_specs.hpp"
#include "config_visitors.hpp"
#include "parameters.hpp"

namespace haptic_exploration::nodes {
namespace {

TEST(ConfigFiles, LoadOntoTheSettingsWithoutUnreadKeysAndEqualTheDefaults) {
  int checked = 0;
  forEachNodeConfig([&](const std::string& name, auto& defaults, const std::set<std::string>&) {
    SCOPED_TRACE(name);
    auto loaded = defaults;
    ParamReader reader = ParamReader::fromNodeHandle(ros::NodeHandle("/" + name));
    ASSERT_NO_THROW(visitFields(reader, loaded));
    EXPECT_EQ(reader.unreadKeys(), std::vector<std::string>{});
    EXPECT_NO_THROW(requireValid(loaded, name));
    FlatCollector a, b;
    visitFields(a, defaults);
    visitFields(b, loaded);
    EXPECT_GT(a.fields.size(), 5u);
    for (const auto& [key, value] : a.fields) EXPECT_EQ(b.fields[key], value) << key;
    ++checked;
  });
  EXPECT_EQ(checked, 5);
}

TEST(ConfigFiles, AnInvalidValueIsRefusedNamingTheField) {
  ros::NodeHandle nh("/bad_mapper");
  nh.setParam("traversability/max_step_height_m", -0.12);
  ElevationMapperSettings settings;
  ParamReader reader = ParamReader::fromNodeHandle(nh);
  visitFields(reader, settings);
  try {
    requireValid(settings.traversability, reader.fullName("traversability"));
    FAIL() << "a negative t_trav passed";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("max_step_height_m"), std::string::npos) << e.what();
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
