// The world the simulator builds, read back through its scene meshes: the floor spans the
// ground box, rigid objects sit where the world description puts them.

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "sim_test_util.hpp"

namespace hs = haptic_exploration::sim;
namespace hw = haptic_exploration::world;
using sim_test::worldWith;

namespace {

struct Bounds {
  Eigen::Vector3f min, max;
};

Bounds boundsOf(const hs::ColoredMesh& mesh) {
  return {mesh.vertices_world.rowwise().minCoeff(), mesh.vertices_world.rowwise().maxCoeff()};
}

}  // namespace

TEST(WorldBuilder, FloorMeshSpansTheGroundInTilesOfAtMostTwoMetres) {
  hw::WorldDescription world = worldWith("  []\n");
  world.ground_size_m = 7.0;
  world.ground_color = haptic_exploration::Rgb8{10, 20, 30};
  hs::Simulator sim(world);
  std::vector<hs::ColoredMesh> meshes;
  sim.collectSceneMeshes(meshes);
  ASSERT_EQ(meshes.size(), 1u);  // no objects, no robot: the floor alone
  const hs::ColoredMesh& floor = meshes.front();
  const Bounds b = boundsOf(floor);
  EXPECT_FLOAT_EQ(b.min.x(), -3.5f);
  EXPECT_FLOAT_EQ(b.max.x(), 3.5f);
  EXPECT_FLOAT_EQ(b.min.y(), -3.5f);
  EXPECT_FLOAT_EQ(b.max.y(), 3.5f);
  EXPECT_EQ(b.min.z(), 0.0f);
  EXPECT_EQ(b.max.z(), 0.0f);
  // ceil(7 / 2) = 4 tiles a side of 1.75 m, two triangles each.
  EXPECT_EQ(floor.triangle_colors.size(), 32u);
  for (const auto& c : floor.triangle_colors) EXPECT_EQ(c, world.ground_color);
}

TEST(WorldBuilder, RigidBoxMeshIsPosedAsDescribed) {
  // A 0.2 x 0.4 x 0.5 m box centred at (2, 1, 0.25), turned by 90 deg: 0.4 m along x.
  hs::Simulator sim(worldWith(
      "  - {name: crate, kind: rigid, position_m: [2.0, 1.0, 0.25], size_m: [0.2, 0.4, 0.5], "
      "yaw_deg: 90, color_rgb: [200, 100, 50]}\n"));
  std::vector<hs::ColoredMesh> meshes;
  sim.collectSceneMeshes(meshes);
  ASSERT_EQ(meshes.size(), 2u);
  const Bounds b = boundsOf(meshes[1]);
  EXPECT_NEAR(b.min.x(), 1.8f, 1e-5f);
  EXPECT_NEAR(b.max.x(), 2.2f, 1e-5f);
  EXPECT_NEAR(b.min.y(), 0.9f, 1e-5f);
  EXPECT_NEAR(b.max.y(), 1.1f, 1e-5f);
  EXPECT_NEAR(b.min.z(), 0.0f, 1e-5f);
  EXPECT_NEAR(b.max.z(), 0.5f, 1e-5f);
  EXPECT_EQ(meshes[1].triangle_colors.size(), 12u);
}

TEST(WorldBuilder, ADescriptionBeyondTheWorldBudgetsIsRefusedBeforeBuilding) {
  // Given in code, not through the loader: the builder applies the same limits
  // (world_limits.hpp). 131070 m would need 4.3e9 floor tiles.
  hw::WorldDescription world = worldWith("  []\n");
  world.ground_size_m = 131070.0;
  try {
    hs::Simulator sim(world);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ground.size_m"), std::string::npos) << e.what();
  }
  world = worldWith(
      "  - {name: curtain, kind: cloth, position_m: [1, 0, 0.3], size_m: [1.0, 0, 0.6], "
      "color_rgb: [110, 40, 140], mass_kg: 1.0}\n");
  world.objects.front().node_spacing_m = 0.002;
  EXPECT_THROW(hs::Simulator{world}, std::invalid_argument);
}
