// Stalks at rest far from the robot leave the dynamics world and come back before the robot
// reaches them (Simulator::Impl::updateStalkParking): a patch the robot walks to from afar
// pushes back as one it starts beside.

#include <gtest/gtest.h>

#include <cstdio>

#include "sim_test_util.hpp"

namespace hs = haptic_exploration::sim;
using sim_test::worldWith;

namespace {

struct Walk {
  double mean_torque_Nm = 0.0;  // while the plate is inside the patch
  double x_end_m = 0.0;
};

// Walks at 0.2 m/s into a 0.8 x 0.8 m grass patch whose front edge is `edge_m` ahead, until the
// robot is 0.8 m past that edge.
Walk walkInto(double edge_m) {
  char yaml[256];
  std::snprintf(yaml, sizeof yaml,
                "  - {name: grass, kind: stalks, position_m: [%g, 0, 0], size_m: [0.8, 0.8, 0.3], "
                "color_rgb: [95, 160, 60], push_force_N: 2.5, stalk_spacing_m: 0.06}\n",
                edge_m + 0.4);
  hs::Simulator sim(worldWith(yaml));
  sim.setCommand({0.2, 0.0, 0.0});
  double sum = 0.0;
  int n = 0;
  while (sim.T_world_base().translation().x() < edge_m + 0.8 && sim.time() < 30.0) {
    sim.advance(0.1);
    const auto samples = sim.takeBumperSamples();
    const double x = sim.T_world_base().translation().x() - edge_m;
    if (x > -0.05 && x < 0.55) {
      for (const auto& s : samples) sum += s.torque_Nm;
      n += static_cast<int>(samples.size());
    }
  }
  return {sum / std::max(1, n), sim.T_world_base().translation().x()};
}

}  // namespace

TEST(StalkParking, APatchReachedFromAfarPushesBackAsOneStartedBeside) {
  const Walk beside = walkInto(0.6);  // the nearest stalks are simulated from the start
  const Walk afar = walkInto(2.6);    // every stalk starts out of the dynamics world
  ASSERT_GT(beside.mean_torque_Nm, 0.05);
  EXPECT_NEAR(afar.mean_torque_Nm, beside.mean_torque_Nm, 0.1 * beside.mean_torque_Nm);
  EXPECT_GT(afar.x_end_m, 2.6 + 0.8 - 0.05);  // and it still walks through
}
