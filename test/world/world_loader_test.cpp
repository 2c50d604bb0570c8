#include "haptic_exploration/world/world_loader.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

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
