// Vegetation as compliant stalks (Section 5.3, Fig. 14): the stiffness formula, and walking
// through a patch at walking speed (0.2 m/s). The design forces at the push reflex's speed are
// asserted in outdoor_push_test.cpp.

#include "stalks.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include "sim_test_util.hpp"

namespace hs = haptic_exploration::sim;
namespace hw = haptic_exploration::world;
using sim_test::worldWith;

namespace {

struct PushResult {
  double mean_force_N = 0.0;  // through Table 4's slope, torque / 0.165 m
  double x_end_m = 0.0;
  std::size_t stalk_triangles = 0;
  bool hay_coloured = false;
};

// Walks at 0.2 m/s through a 0.8 x 0.8 m patch whose front edge is at x = 0.6 m.
PushResult pushThrough(double spacing_m, double force_N, double height_m) {
  char yaml[512];
  std::snprintf(yaml, sizeof yaml,
                "  - {name: grass, kind: stalks, position_m: [1.0, 0, 0], size_m: [0.8, 0.8, %g], "
                "color_rgb: [95, 160, 60], extra_colors_rgb: [[200, 180, 100]], "
                "push_force_N: %g, stalk_spacing_m: %g}\n",
                height_m, force_N, spacing_m);
  hs::Simulator sim(worldWith(yaml));
  sim.setCommand({0.2, 0.0, 0.0});
  double sum = 0.0;
  int n = 0;
  while (sim.time() < 7.5) {
    sim.advance(0.1);
    const auto samples = sim.takeBumperSamples();
    const double x = sim.T_world_base().translation().x();
    if (x > 0.55 && x < 1.15) {  // the plate (0.19 m ahead of x) is inside the patch
      for (const auto& s : samples) sum += s.torque_Nm;
      n += static_cast<int>(samples.size());
    }
  }
  PushResult r;
  r.mean_force_N = sum / std::max(1, n) / 0.165;
  r.x_end_m = sim.T_world_base().translation().x();
  std::vector<hs::ColoredMesh> meshes;
  sim.collectSceneMeshes(meshes);
  const hs::ColoredMesh& stalks = meshes.back();
  r.stalk_triangles = stalks.triangle_colors.size();
  for (const auto& c : stalks.triangle_colors) {
    r.hay_coloured = r.hay_coloured || c == haptic_exploration::Rgb8{200, 180, 100};
  }
  return r;
}

}  // namespace

TEST(Stalks, RootStiffnessFollowsThePushForceOverDensityAndBumperWidth) {
  // k = F / (rho * w_bumper * c), rho = 1 / spacing^2, w_bumper = 0.30 m, c = 0.64.
  hw::WorldObject grass;
  grass.kind = hw::ObjectKind::kStalks;
  grass.push_force_N = 1.1;
  grass.stalk_spacing_m = 0.09;
  const double k = hs::detail::stalkRootStiffness(grass);
  EXPECT_NEAR(k, 1.1 * 0.0081 / (0.30 * 0.64), 1e-15);  // 0.0464 N m/rad
  grass.push_force_N = 2.2;                             // twice the force, twice as stiff
  EXPECT_NEAR(hs::detail::stalkRootStiffness(grass), 2.0 * k, 1e-15);
  grass.stalk_spacing_m = 0.045;  // four times as many stalks share it
  EXPECT_NEAR(hs::detail::stalkRootStiffness(grass), 0.5 * k, 1e-15);
}

TEST(Stalks, SparseGrassStaysBelowFtravAtWalkingSpeedAndIsTraversed) {
  // Calibrated at the push reflex's 0.05 m/s (outdoor_push_test.cpp); at four times that speed
  // the reading stays within ~25 % of the design force, below F_trav = 2 N.
  const PushResult r = pushThrough(0.09, 1.1, 0.30);
  EXPECT_GT(r.mean_force_N, 0.7) << r.mean_force_N;
  EXPECT_LT(r.mean_force_N, 1.6) << r.mean_force_N;
  EXPECT_GT(r.x_end_m, 1.4);  // walked on through the patch at about the commanded speed
  EXPECT_GT(r.stalk_triangles, 0u);
  EXPECT_TRUE(r.hay_coloured);
}

TEST(Stalks, DenseGrassReadsAboveFtravAtWalkingSpeedYetYields) {
  const PushResult r = pushThrough(0.06, 2.5, 0.35);
  EXPECT_GT(r.mean_force_N, 2.0) << r.mean_force_N;  // F_trav: the reflex would call it an obstacle
  EXPECT_LT(r.mean_force_N, 4.0) << r.mean_force_N;
  EXPECT_GT(r.x_end_m, 1.4);  // though the robot's traction could push through
}

TEST(Stalks, StifferPatchOfTheSameLayoutReadsMore) {
  const PushResult soft = pushThrough(0.09, 0.8, 0.30);
  const PushResult stiff = pushThrough(0.09, 1.6, 0.30);
  EXPECT_GT(stiff.mean_force_N, 1.5 * soft.mean_force_N);
}

TEST(OutdoorTerrains, TreeTrunkReadsAboutItsTable5ForceWhenTheRobotStalls) {
  hw::WorldDescription world = hw::loadWorld("outdoor_terrains");
  world.robot_start_position_m = {-1.2, 0.0};  // facing the trunk at x = -2.2 (radius 0.225)
  world.robot_start_yaw_deg = 180.0;
  hs::Simulator sim(world);
  sim.setCommand({0.2, 0.0, 0.0});
  sim.advance(4.5);
  sim.takeBumperSamples();
  sim.advance(1.0);
  double mean = 0.0;
  const auto samples = sim.takeBumperSamples();
  for (const auto& s : samples) mean += s.torque_Nm;
  mean /= samples.size();
  EXPECT_NEAR(mean / 0.165, 13.9, 1.5);  // the traction limit, as Table 5's rigid terrains
  EXPECT_LT(std::abs(sim.baseVelocityWorld().x()), 0.01);
}
