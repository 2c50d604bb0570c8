// A settled curtain clear of the robot sleeps (Bullet skips it) and wakes before the robot can
// touch it (Simulator::Impl::updateClothSleep): a curtain the robot walks to from afar pushes
// back as one it starts beside, and it sleeps again once the robot has gone through.

#include <gtest/gtest.h>

#include <cstdio>

#include "sim_test_util.hpp"

namespace hs = haptic_exploration::sim;
using sim_test::worldWith;

namespace {

struct Push {
  double mean_torque_Nm = 0.0;  // while the plate is within 0.3 m past the curtain line
  double x_end_m = 0.0;
  double awake_before_touch_s = -1.0;  // from waking to the first node moving > 5 mm
  bool asleep_while_far = false;       // asleep from 1 s of sim time until it woke
  bool asleep_after = false;           // asleep again 10 s after the robot stopped beyond it
};

constexpr double kPlateAhead_m = 0.2;  // base_link to the plate's front face (0.19 m) + margin

// Walks at 0.2 m/s through a curtain `line_m` ahead of the robot until the trunk is 0.7 m
// past it, then stands still for 10 s.
Push pushThrough(double line_m) {
  char yaml[256];
  std::snprintf(yaml, sizeof yaml,
                "  - {name: curtain, kind: cloth, position_m: [%g, 0, 0.33], yaw_deg: 90, "
                "size_m: [0.76, 0, 0.6], color_rgb: [110, 40, 140], mass_kg: 0.75}\n",
                line_m);
  hs::Simulator sim(worldWith(yaml));
  Push push;
  sim.advance(1.2);  // past the first second, in which a cloth never sleeps
  push.asleep_while_far = sim.clothAsleep("curtain");
  sim.setCommand({0.2, 0.0, 0.0});
  double woke_at = sim.clothAsleep("curtain") ? -1.0 : 0.0;
  double sum = 0.0;
  int n = 0;
  while (sim.T_world_base().translation().x() < line_m + 0.7 && sim.time() < 30.0) {
    sim.advance(1.0 / 30.0);
    const auto samples = sim.takeBumperSamples();
    if (woke_at < 0.0 && !sim.clothAsleep("curtain")) woke_at = sim.time();
    if (push.awake_before_touch_s < 0.0 && sim.clothMaxDisplacement_m("curtain") > 0.005) {
      push.awake_before_touch_s = sim.time() - woke_at;
    }
    const double plate = sim.T_world_base().translation().x() + kPlateAhead_m - line_m;
    if (plate > 0.0 && plate < 0.3) {
      for (const auto& s : samples) sum += s.torque_Nm;
      n += static_cast<int>(samples.size());
    }
  }
  push.mean_torque_Nm = sum / std::max(1, n);
  push.x_end_m = sim.T_world_base().translation().x();
  sim.setCommand({0.0, 0.0, 0.0});
  sim.advance(10.0);
  push.asleep_after = sim.clothAsleep("curtain");
  return push;
}

}  // namespace

TEST(ClothSleep, ACurtainReachedFromAfarWakesBeforeTheTouchAndPushesBackAsOneStartedBeside) {
  const Push beside = pushThrough(0.5);  // within the wake gap: awake from the start
  const Push afar = pushThrough(2.5);    // asleep until the robot comes near
  EXPECT_FALSE(beside.asleep_while_far);
  EXPECT_TRUE(afar.asleep_while_far);
  // It wakes >= 0.5 s (kClothWakeLead_s at the 0.3 m/s speed limit) before a node moves;
  // walking at 0.2 m/s leaves more.
  EXPECT_GT(afar.awake_before_touch_s, 0.5);
  ASSERT_GT(beside.mean_torque_Nm, 0.03);
  EXPECT_NEAR(afar.mean_torque_Nm, beside.mean_torque_Nm, 0.1 * beside.mean_torque_Nm);
  EXPECT_GT(afar.x_end_m, 2.5 + 0.7 - 0.05);  // and it still walks through
  // Once the robot has gone through and stopped beyond it, the curtain settles and sleeps.
  EXPECT_TRUE(beside.asleep_after);
  EXPECT_TRUE(afar.asleep_after);
}

TEST(ClothSleep, NamesAnUnknownCloth) {
  hs::Simulator sim(
      worldWith("  - {name: box, kind: rigid, position_m: [2, 0, 0.2], "
                "size_m: [0.4, 0.4, 0.4], color_rgb: [200, 150, 100]}\n"));
  try {
    sim.clothAsleep("curtain");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'curtain'"), std::string::npos) << e.what();
  }
}
