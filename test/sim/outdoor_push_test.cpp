// The push reflex's command (Sec. 5.1) against each shipped outdoor object of Section 5.3
// (worlds/outdoor_terrains.yaml) and the arena curtain (worlds/arena_indoor.yaml), each alone in a
// small world ahead of the robot: through the bumper servo and the outdoor experiment's
// calibration (config/calibration/outdoor_terrains.yaml, as the mission tool uses it there) the
// grasses read their design forces (Table 5's ground truth) and let the robot through, and the
// tree trunk and the rocks stall it at about theirs; the curtain, through Table 4 (the indoor
// calibration), stays below F_trav.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "haptic_exploration/exploration/reflexes.hpp"
#include "haptic_exploration/haptic/bumper_calibration.hpp"
#include "haptic_exploration/sim/mission_config.hpp"
#include "haptic_exploration/sim/simulator.hpp"
#include "haptic_exploration/world/world_loader.hpp"

namespace he = haptic_exploration;
namespace hs = haptic_exploration::sim;
namespace hw = haptic_exploration::world;

namespace {

constexpr double kPlateAhead_m = 0.19;  // bumper plate front ahead of base_link (robot.yaml)
constexpr double kGap_m = 0.02;         // free travel before the plate touches the object

/// The command the push reflex sends: the Reflexes state machine, with its default parameters,
/// told that an apparent obstacle is within reach.
hs::BaseVelocity pushCommand() {
  const he::ReflexParams params;
  he::Reflexes reflexes(params);
  he::ReflexInputs in;
  in.now_s = 0.0;
  in.obstacle_distance_m = 0.5 * params.obstacle_approach_distance_m;
  in.bumper_force_N = 0.0;
  const he::ReflexOutput out = reflexes.update(in);
  EXPECT_EQ(out.mode, he::ReflexMode::kPushThrough);
  EXPECT_TRUE(out.override_velocity);
  return {out.command.vx_mps, out.command.vy_mps, out.command.yaw_rate_rps};
}

hw::WorldObject shippedObject(const std::string& world, const std::string& name) {
  for (const hw::WorldObject& o : hw::loadWorld(world).objects) {
    if (o.name == name) return o;
  }
  ADD_FAILURE() << "no object " << name << " in " << world;
  return {};
}

/// A world with the robot at the origin facing +x and `o` moved onto the x axis so that its
/// footprint starts kGap_m ahead of the bumper plate.
hw::WorldDescription worldAhead(hw::WorldObject o, double margin_m = 0.0) {
  o.position_m.x() = 0.0;
  o.position_m.y() = 0.0;
  double near_x = 0.0;  // the footprint's first point on the x axis, relative to its centre
  while (!o.footprintContains({near_x, 0.0}, margin_m)) near_x += 0.001;
  for (double x = 0.0; x > -5.0; x -= 0.001) {
    if (!o.footprintContains({x, 0.0}, margin_m)) break;
    near_x = x;
  }
  o.position_m.x() = kPlateAhead_m + kGap_m - near_x;
  hw::WorldDescription w = hw::loadWorldFromString(
      "robot_start: {position_m: [0, 0]}\nobjects: []\n", "push_test_" + o.name);
  w.objects.push_back(o);
  return w;
}

struct Push {
  double mean_force_N = 0.0;  // Table 4 calibration of the readings in the window
  int samples = 0;
  double start_x_m = 0.0;  // base_link x when the window opened / closed
  double end_x_m = 0.0;
  double window_s = 0.0;
};

/// Drives `command` and averages the calibrated readings taken while the plate front is between
/// from_m and to_m past the object's near edge (x = kPlateAhead_m + kGap_m).
Push push(hs::Simulator& sim, const hs::BaseVelocity& command, double from_m, double to_m,
          double max_time_s,
          const he::BumperCalibration& calibration = he::BumperCalibration::table4()) {
  sim.setCommand(command);
  Push r;
  double t_in = -1.0;
  while (sim.time() < max_time_s) {
    sim.advance(0.1);
    const auto samples = sim.takeBumperSamples();
    const double x = sim.T_world_base().translation().x();
    const double depth = x + kPlateAhead_m - (kPlateAhead_m + kGap_m);
    if (depth < from_m) continue;
    if (depth > to_m) break;
    if (t_in < 0.0) {
      t_in = sim.time();
      r.start_x_m = x;
    }
    for (const hs::BumperSample& s : samples) {
      // As the mission's fuser: negative readings (free plate, noise) are no force.
      r.mean_force_N += calibration.force(std::max(0.0, s.torque_Nm));
      ++r.samples;
    }
    r.end_x_m = x;
    r.window_s = sim.time() - t_in;
  }
  r.mean_force_N /= std::max(1, r.samples);
  return r;
}

/// The package's config with the outdoor experiment's calibration laid over it, as the mission
/// tool runs outdoor_terrains (config/calibration/outdoor_terrains.yaml, Fig. 13).
hs::MissionConfig outdoorConfig() {
  const std::string config = std::string(HAPTIC_EXPLORATION_SOURCE_DIR) + "/config";
  hs::MissionConfig out = hs::loadMissionConfig(config);
  hs::overlayMissionConfig(config + "/calibration/outdoor_terrains.yaml", out);
  return out;
}

/// The outdoor experiment's calibration.
he::BumperCalibration outdoorCalibration() { return outdoorConfig().calibration.build(); }

/// Pushes a shipped stalk patch, turned by yaw_deg, from 0.2 m to 0.65 m deep (the first 0.2 m
/// engage its rows).
void expectGrassReadsItsDesignForce(const std::string& name, double yaw_deg = 0.0) {
  hw::WorldObject grass = shippedObject("outdoor_terrains", name);
  ASSERT_EQ(grass.kind, hw::ObjectKind::kStalks);
  grass.yaw_deg = yaw_deg;
  hs::Simulator sim(worldAhead(grass));
  const hs::BaseVelocity command = pushCommand();
  const Push r = push(sim, command, 0.2, 0.65, 30.0, outdoorCalibration());
  ASSERT_GT(r.samples, 1000);  // > 3.3 s of readings at 300 Hz
  EXPECT_NEAR(r.mean_force_N, grass.push_force_N, 0.2 * grass.push_force_N) << name << yaw_deg;
  // The stalks yield: the robot walks on at about the commanded speed.
  EXPECT_GT(r.end_x_m - r.start_x_m, 0.8 * command.vx_mps * r.window_s) << name;
  std::printf("%s at %.1f deg: %.3f N (design %.2f N, %d readings), %.3f m in %.1f s\n",
              name.c_str(), yaw_deg, r.mean_force_N, grass.push_force_N, r.samples,
              r.end_x_m - r.start_x_m, r.window_s);
}

/// Pushes a shipped rigid object for 4 s after contact: the robot stalls at its traction limit.
void expectRigidStallsTheRobot(const std::string& name) {
  const hw::WorldObject rigid = shippedObject("outdoor_terrains", name);
  ASSERT_EQ(rigid.kind, hw::ObjectKind::kRigid);
  hs::Simulator sim(worldAhead(rigid));
  const hs::BaseVelocity command = pushCommand();
  sim.setCommand(command);
  sim.advance(kGap_m / command.vx_mps + 2.0);  // contact, the hinge deflects, the feet slip
  const double x_before = sim.T_world_base().translation().x();
  sim.takeBumperSamples();
  const Push r = push(sim, command, -1.0, 1.0, sim.time() + 2.0, outdoorCalibration());
  const double x_after = sim.T_world_base().translation().x();
  // Stalled: 2 s of commanded walking (0.1 m) move the robot by less than 3 mm ...
  EXPECT_NEAR(x_after, x_before, 0.003) << name;
  EXPECT_LT(std::abs(sim.baseVelocityWorld().x()), 0.005) << name;
  // The plate's front (deflected back on its hinge) is still at the face (contact slop: 2 mm).
  const double plate_front_x = (sim.T_world_base() * sim.T_base_bumper()).translation().x();
  EXPECT_LT(plate_front_x, kPlateAhead_m + kGap_m + 0.002) << name;
  // ... pushing far above F_trav, so reflex 2 samples it and backs off. Through the outdoor
  // calibration the bumper reads the force of the legs' traction limit, Table 5's ground truth
  // within 20 % (13.9 N for the trunk, 12.3 N for the rocks).
  EXPECT_GT(r.mean_force_N, he::ReflexParams{}.traversable_force_N) << name;
  EXPECT_NEAR(r.mean_force_N, rigid.push_force_N, 0.2 * rigid.push_force_N) << name;
  std::printf(
      "%s: %.2f N through the outdoor calibration (design %.1f N, %d readings), moved "
      "%.4f m in 2 s\n",
      name.c_str(), r.mean_force_N, rigid.push_force_N, r.samples, x_after - x_before);
}

}  // namespace

TEST(OutdoorPush, TheReflexPushesAtItsConfiguredSpeed) {
  const hs::BaseVelocity command = pushCommand();
  EXPECT_EQ(command.vx_mps, he::ReflexParams{}.push_speed_mps);
  EXPECT_GT(command.vx_mps, 0.0);
  EXPECT_EQ(command.vy_mps, 0.0);
  EXPECT_EQ(command.yaw_rate_rps, 0.0);
}

TEST(OutdoorPush, SparseGrassReadsAbout1p1NAndLetsTheRobotThrough) {
  expectGrassReadsItsDesignForce("sparse_grass");
}

TEST(OutdoorPush, DenseGrassReadsAbout2p5NAndLetsTheRobotThrough) {
  expectGrassReadsItsDesignForce("dense_grass_with_hay");
}

TEST(OutdoorPush, SparseGrassReadsTheSameWhenPushedAcrossItsRows) {
  // The stalks bend alike whichever way they are pushed: 37.7 deg is the heading at which the
  // seed-1 mission probes the sparse grass.
  expectGrassReadsItsDesignForce("sparse_grass", 37.7);
}

TEST(OutdoorPush, TheOutdoorCalibrationIsTheSimulatedBumpersTorqueAndForce) {
  // The pairs of config/calibration/outdoor_terrains.yaml are the static balance of the
  // simulated hinge with the package's config: the servo torque tau holds the plate at
  // theta = tau / k_p and pushes it with F = tau / (L cos theta) (src/sim/bumper_servo.cpp).
  const hs::MissionConfig config = outdoorConfig();
  const he::BumperCalibrationParams& file = config.calibration;
  ASSERT_EQ(file.torques_Nm.size(), file.forces_N.size());
  EXPECT_EQ(file.torques_Nm.back(), config.simulator.bumper_torque_limit_Nm);
  const double L = config.simulator.robot.bumper_arm_length_m;
  const double kp = config.simulator.bumper_kp_Nm_per_rad;
  for (std::size_t i = 0; i < file.torques_Nm.size(); ++i) {
    const double tau = file.torques_Nm[i];
    EXPECT_NEAR(file.forces_N[i], tau / (L * std::cos(tau / kp)), 5e-4) << tau;
  }
  // The cubic through them is the bumper's force within 0.5 % over the servo's range.
  const he::BumperCalibration cubic = file.build();
  for (double tau = 0.25; tau <= 3.0; tau += 0.05) {
    const double force = tau / (L * std::cos(tau / kp));
    EXPECT_NEAR(cubic.force(tau), force, 0.005 * force) << tau;
  }
}

TEST(OutdoorPush, TreeTrunkStallsTheRobot) { expectRigidStallsTheRobot("tree_trunk"); }

TEST(OutdoorPush, RocksStallTheRobot) {
  expectRigidStallsTheRobot("rock_1");
  expectRigidStallsTheRobot("rock_2");
}

TEST(OutdoorPush, ArenaCurtainReadsBelowFtravAndLetsTheRobotThrough) {
  const hw::WorldObject curtain = shippedObject("arena_indoor", "curtain_room_exit");
  ASSERT_EQ(curtain.kind, hw::ObjectKind::kCloth);
  hs::Simulator sim(worldAhead(curtain, 0.005));
  const hs::BaseVelocity command = pushCommand();
  // From touching the sheet until the plate is 0.25 m past its line (the cloth drapes over it).
  const Push r = push(sim, command, 0.0, 0.25, 20.0);
  ASSERT_GT(r.samples, 1000);
  EXPECT_GT(r.mean_force_N, 0.1);  // felt: no free space
  EXPECT_LT(r.mean_force_N, he::ReflexParams{}.traversable_force_N);
  EXPECT_GT(r.end_x_m - r.start_x_m, 0.8 * command.vx_mps * r.window_s);
  std::printf("curtain_room_exit: %.3f N (%d readings), %.3f m in %.1f s\n", r.mean_force_N,
              r.samples, r.end_x_m - r.start_x_m, r.window_s);
}
