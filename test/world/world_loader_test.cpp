#include "haptic_exploration/world/world_loader.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>

#include "haptic_exploration/world/world_limits.hpp"

namespace hw = haptic_exploration::world;

namespace {

const std::string kWorldsDir = std::string(HAPTIC_EXPLORATION_SOURCE_DIR) + "/worlds/";

// Returns the message of the runtime_error loadWorldFromString throws ("" if none).
std::string loadError(const std::string& yaml) {
  try {
    hw::loadWorldFromString(yaml, "test.yaml");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

const char* kMinimal =
    "robot_start: {position_m: [0, 0]}\n"
    "objects:\n"
    "  - {name: wall, kind: rigid, position_m: [1, 0, 0.5], size_m: [0.1, 2, 1], "
    "color_rgb: [255, 255, 255]}\n";

}  // namespace

TEST(WorldLoader, MinimalWorldLoadsWithDefaults) {
  const hw::WorldDescription w = hw::loadWorldFromString(kMinimal);
  ASSERT_EQ(w.objects.size(), 1u);
  EXPECT_EQ(w.objects[0].kind, hw::ObjectKind::kRigid);
  EXPECT_EQ(w.objects[0].shape, hw::RigidShape::kBox);
  EXPECT_DOUBLE_EQ(w.objects[0].size_m.y(), 2.0);
  EXPECT_EQ(w.objects[0].color, (haptic_exploration::Rgb8{255, 255, 255}));
  EXPECT_DOUBLE_EQ(w.ground_size_m, 20.0);
  EXPECT_TRUE(w.sections.empty());
}

TEST(WorldLoader, ArenaIndoorHasThreeSectionsAndTwoPurpleCurtains) {
  const hw::WorldDescription w = hw::loadWorld("arena_indoor");
  EXPECT_EQ(w.name, "arena_indoor");
  ASSERT_EQ(w.sections.size(), 3u);
  // About 35 m^2 in total (Section 5.2); the office room is 4 x 3.5 m.
  EXPECT_NEAR(w.sections[0].area_m2(), 14.0, 1e-9);
  EXPECT_NEAR(w.sectionsArea_m2(), 35.0, 2.0);
  int cloths = 0;
  for (const auto& o : w.objects) {
    if (o.kind != hw::ObjectKind::kCloth) continue;
    ++cloths;
    EXPECT_GT(o.color.r, o.color.g);  // purple: red and blue over green
    EXPECT_GT(o.color.b, o.color.g);
    EXPECT_LT(o.push_force_N, 2.0);  // below F_trav: traversable
  }
  EXPECT_EQ(cloths, 2);
  // The robot starts in section 1; the sections do not overlap.
  EXPECT_EQ(w.sectionAt(w.robot_start_position_m), 0);
  EXPECT_EQ(w.sectionAt({0.0, 0.0}), 1);
  EXPECT_EQ(w.sectionAt({5.0, 0.0}), 2);
  EXPECT_EQ(w.sectionAt({-8.0, 0.0}), -1);
  // Reachable floor excludes the wooden boxes (7 boxes, ~1.5 m^2 of footprint inside sections).
  const double reachable = w.reachableFloorArea_m2(0.02);
  EXPECT_LT(reachable, w.sectionsArea_m2() - 1.0);
  EXPECT_GT(reachable, w.sectionsArea_m2() - 2.5);
}

TEST(WorldLoader, OutdoorTerrainsCarryTable5DesignForces) {
  const hw::WorldDescription w = hw::loadWorld(kWorldsDir + "outdoor_terrains.yaml");
  auto force = [&](const std::string& name) {
    for (const auto& o : w.objects) {
      if (o.name == name) return o.push_force_N;
    }
    return -1.0;
  };
  EXPECT_DOUBLE_EQ(force("sparse_grass"), 1.1);
  EXPECT_DOUBLE_EQ(force("dense_grass_with_hay"), 2.5);
  EXPECT_DOUBLE_EQ(force("tree_trunk"), 13.9);
  EXPECT_DOUBLE_EQ(force("rock_1"), 12.3);
  for (const auto& o : w.objects) {
    if (o.name == "dense_grass_with_hay") {
      EXPECT_EQ(o.kind, hw::ObjectKind::kStalks);
      EXPECT_EQ(o.extra_colors.size(), 2u);  // hay
    }
    if (o.name == "tree_trunk") {
      EXPECT_EQ(o.shape, hw::RigidShape::kCylinder);
    }
  }
}

TEST(WorldLoader, MissingKeyNamesKeyAndLine) {
  const std::string msg = loadError(
      "robot_start: {position_m: [0, 0]}\n"
      "objects:\n"
      "  - name: box\n"
      "    kind: rigid\n"
      "    position_m: [1, 0, 0.5]\n"
      "    color_rgb: [1, 2, 3]\n");
  EXPECT_NE(msg.find("objects[0].size_m"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 3"), std::string::npos) << msg;
}

TEST(WorldLoader, MalformedValueNamesKeyAndLine) {
  const std::string msg = loadError(
      "robot_start: {position_m: [0, 0]}\n"
      "objects:\n"
      "  - name: box\n"
      "    kind: rigid\n"
      "    position_m: [1, 0, 0.5]\n"
      "    size_m: [0.5, wide, 0.5]\n"
      "    color_rgb: [1, 2, 3]\n");
  EXPECT_NE(msg.find("objects[0].size_m[1]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 6"), std::string::npos) << msg;
}

TEST(WorldLoader, UnknownKeyIsAnErrorWithItsLine) {
  const std::string msg = loadError(std::string(kMinimal) + "sectoins: []\n");
  EXPECT_NE(msg.find("sectoins"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 4"), std::string::npos) << msg;
}

TEST(WorldLoader, WrongVectorLengthAndColourRangeAreErrors) {
  EXPECT_NE(loadError("robot_start: {position_m: [0, 0, 0]}\nobjects: []\n")
                .find("robot_start.position_m"),
            std::string::npos);
  const std::string msg = loadError(
      "robot_start: {position_m: [0, 0]}\n"
      "objects:\n"
      "  - {name: c, kind: cloth, position_m: [1, 0, 0.3], size_m: [0.8, 0, 0.6],\n"
      "     color_rgb: [300, 0, 0], mass_kg: 1}\n");
  EXPECT_NE(msg.find("objects[0].color_rgb[0]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 4"), std::string::npos) << msg;
}

TEST(WorldLoader, UnknownKindAndYamlSyntaxErrorsGiveLines) {
  const std::string kind = loadError(
      "robot_start: {position_m: [0, 0]}\n"
      "objects:\n"
      "  - {name: c, kind: jelly, position_m: [1, 0, 0.3], size_m: [1, 1, 1], color_rgb: [0, 0, "
      "0]}\n");
  EXPECT_NE(kind.find("objects[0].kind"), std::string::npos) << kind;
  EXPECT_NE(kind.find("line 3"), std::string::npos) << kind;
  const std::string syntax = loadError("robot_start: {position_m: [0, 0]\nobjects: [\n");
  EXPECT_NE(syntax.find("line "), std::string::npos) << syntax;
  EXPECT_NE(syntax.find("syntax"), std::string::npos) << syntax;
}

TEST(WorldLoader, ClothWithoutMassAndDuplicateNamesAreErrors) {
  const std::string mass = loadError(
      "robot_start: {position_m: [0, 0]}\n"
      "objects:\n"
      "  - {name: c, kind: cloth, position_m: [1, 0, 0.3], size_m: [0.8, 0, 0.6], "
      "color_rgb: [0, 0, 0]}\n");
  EXPECT_NE(mass.find("objects[0].mass_kg"), std::string::npos) << mass;
  const std::string dup = loadError(std::string(kMinimal) +
                                    "  - {name: wall, kind: rigid, position_m: [2, 0, 0.5], "
                                    "size_m: [0.1, 2, 1], color_rgb: [0, 0, 0]}\n");
  EXPECT_NE(dup.find("duplicate"), std::string::npos) << dup;
  EXPECT_NE(dup.find("line 4"), std::string::npos) << dup;
}

TEST(WorldLoader, DuplicateKeysAreRefusedNamingTheKeyAndTheFile) {
  // yaml-cpp would keep one of the two silently; the loader names the second.
  const std::string top = loadError(std::string(kMinimal) + "robot_start: {position_m: [1, 1]}\n");
  EXPECT_EQ(top, "world file test.yaml: line 4: key 'robot_start': duplicate key");
  const std::string nested = loadError(
      "robot_start: {position_m: [0, 0]}\n"
      "objects:\n"
      "  - name: wall\n"
      "    kind: rigid\n"
      "    position_m: [1, 0, 0.5]\n"
      "    size_m: [0.1, 2, 1]\n"
      "    size_m: [0.2, 2, 1]\n"
      "    color_rgb: [255, 255, 255]\n");
  EXPECT_EQ(nested, "world file test.yaml: line 7: key 'objects[0].size_m': duplicate key");
}

TEST(WorldLoader, SectionPiecesWithoutAreaAreRefused) {
  const std::string collinear =
      loadError(std::string(kMinimal) +
                "sections:\n  - {name: line, polygons: [[[0, 0], [1, 1], [2, 2]]]}\n");
  EXPECT_NE(collinear.find("key 'sections[0].polygons[0]': the polygon encloses no area (0.000000 "
                           "m^2, at least 0.000100 m^2, kMinSectionArea_m2)"),
            std::string::npos)
      << collinear;
  const std::string repeated =
      loadError(std::string(kMinimal) +
                "sections:\n  - {name: dot, polygons: [[[1, 1], [1, 1], [1, 1], [1, 1]]]}\n");
  EXPECT_NE(repeated.find("encloses no area"), std::string::npos) << repeated;
  const std::string sliver =
      loadError(std::string(kMinimal) +
                "sections:\n  - {name: sliver, boxes: [{min_m: [0, 0], max_m: [2, 1.0e-9]}]}\n");
  EXPECT_NE(sliver.find("key 'sections[0].boxes[0].max_m': the box encloses no area"),
            std::string::npos)
      << sliver;
  // A clockwise 1 m^2 polygon and a 2 cm square box load.
  EXPECT_EQ(loadError(std::string(kMinimal) +
                      "sections:\n  - {name: cw, polygons: [[[0, 0], [0, 1], [1, 1], [1, 0]]]}\n"),
            "");
  EXPECT_EQ(loadError(std::string(kMinimal) +
                      "sections:\n  - {name: cm, boxes: [{min_m: [0, 0], max_m: [0.02, 0.02]}]}\n"),
            "");
}

TEST(WorldLoader, BareNameResolvesThroughEnvironmentAndMissingNameListsDirectories) {
  EXPECT_THROW(hw::resolveWorldPath("no_such_world"), std::runtime_error);
  try {
    hw::resolveWorldPath("no_such_world");
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_world.yaml"), std::string::npos);
  }
  EXPECT_EQ(hw::resolveWorldPath("some/dir/x.yaml"), "some/dir/x.yaml");
  EXPECT_NE(hw::resolveWorldPath("arena_indoor").find("arena_indoor.yaml"), std::string::npos);
}

TEST(WorldSection, AreaAndContainmentOfAnLShapedPolygon) {
  hw::Section s;
  s.polygons_m.push_back({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}});
  EXPECT_DOUBLE_EQ(s.area_m2(), 3.0);
  EXPECT_TRUE(s.contains({0.5, 1.5}));
  EXPECT_FALSE(s.contains({1.5, 1.5}));
}

// ---- budgets before anything is built (world_limits.hpp) -----------------------------------

namespace {

// The message of the std::invalid_argument a world beyond a budget throws ("" if none).
std::string budgetError(const std::string& yaml) {
  try {
    hw::loadWorldFromString(yaml, "budget.yaml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

std::string withObject(const std::string& object) {
  return std::string("robot_start: {position_m: [0, 0]}\nobjects:\n  - ") + object + "\n";
}

const char* kCurtain =
    "{name: curtain, kind: cloth, position_m: [1, 0, 0.3], size_m: [1.0, 0, 0.6], "
    "color_rgb: [110, 40, 140], mass_kg: 1.0";
const char* kGrass =
    "{name: grass, kind: stalks, position_m: [1, 0, 0], size_m: [1.2, 1.4, 0.3], "
    "color_rgb: [95, 160, 60], push_force_N: 1.1";

}  // namespace

TEST(WorldLimits, AGroundPastTheFloorMeshBudgetIsRefusedNamingKeyAndLimit) {
  const std::string e = budgetError(std::string("ground: {size_m: 131070}\n") + kMinimal);
  EXPECT_NE(e.find("budget.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("ground.size_m"), std::string::npos) << e;
  EXPECT_NE(e.find("kMaxGroundSize_m"), std::string::npos) << e;
  EXPECT_NE(e.find("200"), std::string::npos) << e;
  EXPECT_EQ(budgetError(std::string("ground: {size_m: 200}\n") + kMinimal), "");
}

TEST(WorldLimits, ACurtainOf2mmNodeSpacingIsRefused) {
  const std::string e = budgetError(withObject(std::string(kCurtain) + ", node_spacing_m: 0.002}"));
  EXPECT_NE(e.find("objects[0].node_spacing_m (curtain)"), std::string::npos) << e;
  EXPECT_NE(e.find("kMinClothNodeSpacing_m"), std::string::npos) << e;
  // Fine enough spacing but a sheet too large: 10 m x 3 m at 2 cm is 501 x 151 nodes.
  const std::string big = budgetError(
      withObject("{name: sail, kind: cloth, position_m: [1, 0, 1.5], size_m: [10, 0, 3], "
                 "color_rgb: [1, 2, 3], mass_kg: 5, node_spacing_m: 0.02}"));
  EXPECT_NE(big.find("75651 nodes"), std::string::npos) << big;
  EXPECT_NE(big.find("kMaxClothNodes"), std::string::npos) << big;
  EXPECT_EQ(budgetError(withObject(std::string(kCurtain) + ", node_spacing_m: 0.05}")), "");
}

TEST(WorldLimits, GrassOf2mmStalksIsRefused) {
  const std::string e = budgetError(withObject(std::string(kGrass) + ", stalk_spacing_m: 0.002}"));
  EXPECT_NE(e.find("objects[0].stalk_spacing_m (grass)"), std::string::npos) << e;
  EXPECT_NE(e.find("kMinStalkSpacing_m"), std::string::npos) << e;
  const std::string thin =
      budgetError(withObject(std::string(kGrass) + ", stalk_diameter_m: 0.001}"));
  EXPECT_NE(thin.find("stalk_diameter_m"), std::string::npos) << thin;
  EXPECT_NE(thin.find("kMinStalkDiameter_m"), std::string::npos) << thin;
  // 1 cm spacing on a 20 x 20 m patch: 4e6 stalks.
  const std::string field = budgetError(
      withObject("{name: field, kind: stalks, position_m: [1, 0, 0], size_m: [20, 20, 0.3], "
                 "color_rgb: [95, 160, 60], push_force_N: 1.1, stalk_spacing_m: 0.01}"));
  EXPECT_NE(field.find("kMaxStalkBodies"), std::string::npos) << field;
  EXPECT_NE(field.find("4e+06 stalks"), std::string::npos) << field;
  EXPECT_EQ(budgetError(withObject(std::string(kGrass) + ", stalk_spacing_m: 0.06}")), "");
}

TEST(WorldLimits, HugeObjectsAndSectionsAreRefused) {
  const std::string box = budgetError(withObject(
      "{name: slab, kind: rigid, position_m: [1, 0, 0], size_m: [1e9, 1, 1], color_rgb: [1, 2, "
      "3]}"));
  EXPECT_NE(box.find("objects[0].size_m[0] (slab)"), std::string::npos) << box;
  EXPECT_NE(box.find("kMaxObjectExtent_m"), std::string::npos) << box;
  const std::string section =
      budgetError(std::string(kMinimal) +
                  "sections:\n  - {name: all, boxes: [{min_m: [-99, -99], max_m: [99, 99]}]}\n");
  EXPECT_NE(section.find("sections[0] (all)"), std::string::npos) << section;
  EXPECT_NE(section.find("kMaxSectionsBoundingArea_m2"), std::string::npos) << section;
}

TEST(WorldLimits, TheShippedWorldsAreWithinTheBudgets) {
  for (const char* name : {"arena_indoor", "outdoor_terrains"}) {
    EXPECT_NO_THROW(hw::checkWorldLimits(hw::loadWorld(name))) << name;
  }
}

TEST(WorldLimits, ADescriptionBuiltInCodeIsCheckedTheSameWay) {
  hw::WorldDescription w = hw::loadWorldFromString(kMinimal);
  w.ground_size_m = 131070.0;
  EXPECT_THROW(hw::checkWorldLimits(w), std::invalid_argument);
  w.ground_size_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(hw::checkWorldLimits(w), std::invalid_argument);
  w.ground_size_m = 20.0;
  w.objects.resize(hw::kMaxObjects + 1, w.objects.front());
  try {
    hw::checkWorldLimits(w);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("kMaxObjects"), std::string::npos) << e.what();
  }
}

TEST(WorldLoader, ADirectoryOrAnEmptyFileIsNamedAsSuch) {
  const std::string dir = ::testing::TempDir() + "world_loader_test_dir";
  std::filesystem::create_directories(dir);
  try {
    hw::loadWorld(dir);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(dir + ": is a directory"), std::string::npos) << e.what();
  }
  const std::string empty = ::testing::TempDir() + "world_loader_test_empty.yaml";
  std::ofstream(empty) << "\n";
  try {
    hw::loadWorld(empty);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(empty + ": is empty"), std::string::npos) << e.what();
  }
  std::filesystem::remove(dir);
  std::filesystem::remove(empty);
}
