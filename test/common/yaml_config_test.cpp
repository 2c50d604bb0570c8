// YamlConfig: config files onto the core's params structs through their field lists.
#include "haptic_exploration/common/yaml_config.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "haptic_exploration/exploration/explorer.hpp"
#include "haptic_exploration/map/elevation_map.hpp"
#include "haptic_exploration/map/geometric_traversability.hpp"

namespace haptic_exploration {
namespace {

std::string errorOf(const std::string& text, const std::string& ns = "explorer") {
  try {
    YamlConfig config = YamlConfig::fromString(text, "explorer.yaml");
    ExplorerParams p;
    visitNamespace(config, ns, p);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return {};
}

TEST(YamlConfig, SetKeysOverwriteTheFieldsAndTheRestKeepTheStructDefaults) {
  YamlConfig config = YamlConfig::fromString(
      "cell_size_m: 0.1\n"
      "carving_enabled: false\n"
      "carving_every_n_clouds: 7\n"
      "max_range_m: 3\n",  // an integer for a double
      "mapper.yaml");
  ElevationMapParams p;
  visitFields(config, p);
  EXPECT_EQ(p.cell_size_m, 0.1);
  EXPECT_FALSE(p.carving_enabled);
  EXPECT_EQ(p.carving_every_n_clouds, 7);
  EXPECT_EQ(p.max_range_m, 3.0);
  EXPECT_EQ(p.min_range_m, ElevationMapParams{}.min_range_m);
  EXPECT_EQ(config.unknownKeys(), std::vector<std::string>{});
}

TEST(YamlConfig, NestedNamespacesAndEnumerationsFollowTheFieldList) {
  YamlConfig config = YamlConfig::fromString(
      "explorer:\n"
      "  strategy:\n"
      "    cluster_radius_m: 1.5\n"
      "  terrain:\n"
      "    geometry:\n"
      "      unknown_neighbours: obstacle\n"
      "    predictor:\n"
      "      descriptor: hist\n",
      "explorer.yaml");
  ExplorerParams p;
  visitNamespace(config, "explorer", p);
  EXPECT_EQ(p.strategy.cluster_radius_m, 1.5);
  EXPECT_EQ(p.terrain.geometry.unknown_neighbours, UnknownNeighbourPolicy::kObstacle);
  EXPECT_EQ(p.terrain.predictor.descriptor, DescriptorKind::kHistogram);
  EXPECT_EQ(config.unknownKeys(), std::vector<std::string>{});
}

TEST(YamlConfig, AWrongTypeNamesTheFileAndTheKeyPath) {
  EXPECT_EQ(errorOf("explorer:\n  strategy:\n    cluster_radius_m: far\n"),
            "explorer.yaml: explorer/strategy/cluster_radius_m: expected a number, got 'far'");
  EXPECT_EQ(errorOf("explorer:\n  strategy:\n    min_cluster_size: 2.5\n"),
            "explorer.yaml: explorer/strategy/min_cluster_size: expected an integer, got '2.5'");
  EXPECT_EQ(errorOf("explorer:\n  terrain:\n    learning_enabled: 1\n"),
            "explorer.yaml: explorer/terrain/learning_enabled: expected true or false, got '1'");
  EXPECT_EQ(errorOf("explorer:\n  replan_period_s: [1, 2]\n"),
            "explorer.yaml: explorer/replan_period_s: expected a number, got a list");
  EXPECT_EQ(errorOf("explorer:\n  strategy: 3\n"),
            "explorer.yaml: explorer/strategy: is a value, expected a namespace");
}

TEST(YamlConfig, NanAndInfinityAreRefused) {
  EXPECT_EQ(errorOf("explorer:\n  replan_period_s: .nan\n"),
            "explorer.yaml: explorer/replan_period_s: expected a finite number, got '.nan'");
  EXPECT_EQ(errorOf("explorer:\n  replan_period_s: -.inf\n"),
            "explorer.yaml: explorer/replan_period_s: expected a finite number, got '-.inf'");
}

TEST(YamlConfig, AnUnknownEnumerationNameListsTheAcceptedOnes) {
  EXPECT_EQ(errorOf("explorer:\n  terrain:\n    predictor:\n      descriptor: rgb\n"),
            "explorer.yaml: explorer/terrain/predictor/descriptor: 'rgb', expected one of: ab, "
            "hist");
}

TEST(YamlConfig, ADuplicateKeyIsRefusedWithItsLine) {
  try {
    YamlConfig::fromString("a: 1\nexplorer:\n  replan_period_s: 1\n  replan_period_s: 2\n",
                           "explorer.yaml");
    FAIL() << "a duplicate key passed";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "explorer.yaml: explorer/replan_period_s: duplicate key (line 4)");
  }
}

TEST(YamlConfig, UnknownKeysAreReportedByTheirPath) {
  YamlConfig config = YamlConfig::fromString(
      "explorer:\n"
      "  replan_period_s: 2\n"
      "  strategy:\n"
      "    cluster_radius: 1.0\n"  // misspelt: the field is cluster_radius_m
      "  typo: 1\n"
      "map_frame: map\n",  // outside the namespace asked about
      "explorer.yaml");
  ExplorerParams p;
  visitNamespace(config, "explorer", p);
  EXPECT_EQ(config.unknownKeys("explorer"),
            (std::vector<std::string>{"explorer/strategy/cluster_radius", "explorer/typo"}));
  EXPECT_EQ(config.unknownKeys(), (std::vector<std::string>{"explorer/strategy/cluster_radius",
                                                            "explorer/typo", "map_frame"}));
  config.markRead("map_frame");
  EXPECT_EQ(config.unknownKeys().size(), 2u);
}

TEST(YamlConfig, FilesThatCannotBeReadAreNamed) {
  try {
    YamlConfig::fromFile("/nonexistent/explorer.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/explorer.yaml: cannot open the config file");
  }
  try {
    YamlConfig::fromString("a: [1, 2\n", "broken.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("broken.yaml: not valid YAML: line ", 0), 0u) << e.what();
  }
  EXPECT_THROW(YamlConfig::fromString("- 1\n- 2\n", "list.yaml"), ConfigError);
  EXPECT_NO_THROW(YamlConfig::fromString("", "empty.yaml"));
}

// Writes every field of a struct one step away from its value, as nested YAML.
struct DefaultsShifted {
  std::string text;
  std::vector<std::string> stack;
  std::string indent() const { return std::string(2 * stack.size(), ' '); }
  void operator()(const std::string& key, bool& v) {
    text += indent() + key + ": " + (v ? "false" : "true") + "\n";
  }
  void operator()(const std::string& key, int& v) {
    text += indent() + key + ": " + std::to_string(v + 1) + "\n";
  }
  void operator()(const std::string& key, std::size_t& v) {
    text += indent() + key + ": " + std::to_string(v + 1) + "\n";
  }
  void operator()(const std::string& key, double& v) {
    text += indent() + key + ": " + std::to_string(v + 0.5) + "\n";
  }
  template <class E>
  void enumeration(const std::string& key, E&,
                   const std::vector<std::pair<std::string, E>>& names) {
    text += indent() + key + ": " + names.back().first + "\n";
  }
  void push(const std::string& ns) {
    text += indent() + ns + ":\n";
    stack.push_back(ns);
  }
  void pop() { stack.pop_back(); }
};

TEST(YamlConfig, ARoundTripThroughTheFieldListKeepsEveryValue) {
  // Every field of ExplorerParams set away from its default reads back: no field is missing
  // from the list the reader walks.
  DefaultsShifted writer;
  ExplorerParams defaults;
  visitFields(writer, defaults);
  YamlConfig config = YamlConfig::fromString(writer.text, "all.yaml");
  ExplorerParams p;
  visitFields(config, p);
  EXPECT_EQ(config.unknownKeys(), std::vector<std::string>{});
  EXPECT_EQ(p.replan_period_s, defaults.replan_period_s + 0.5);
  EXPECT_EQ(p.strategy.min_cluster_size, defaults.strategy.min_cluster_size + 1);
  EXPECT_EQ(p.terrain.learning_enabled, !defaults.terrain.learning_enabled);
  EXPECT_EQ(p.terrain.predictor.descriptor, DescriptorKind::kHistogram);
}

}  // namespace
}  // namespace haptic_exploration
