#pragma once
// Helpers shared by the sim tests.

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "haptic_exploration/sim/simulator.hpp"
#include "haptic_exploration/world/world_loader.hpp"

namespace sim_test {

namespace hs = haptic_exploration::sim;
namespace hw = haptic_exploration::world;

/// A world with the robot at the origin facing +x and the given objects (YAML list items).
inline hw::WorldDescription worldWith(const std::string& objects_yaml) {
  return hw::loadWorldFromString("robot_start: {position_m: [0, 0]}\nobjects:\n" + objects_yaml,
                                 "test_world");
}

/// Table 4 of the paper (torque [N m] -> force [N]), interpolated linearly: enough to tell
/// readings below F_trav = 2 N from readings above it.
inline double table4Force_N(double torque_Nm) {
  static const std::array<double, 7> torque = {0.0, 0.17, 0.34, 0.51, 0.60, 0.79, 10.0};
  static const std::array<double, 7> force = {0.0, 1.05, 2.02, 3.10, 4.09, 6.34, 1e5};
  if (torque_Nm <= 0.0) return 0.0;
  for (std::size_t i = 1; i < torque.size(); ++i) {
    if (torque_Nm <= torque[i]) {
      const double u = (torque_Nm - torque[i - 1]) / (torque[i] - torque[i - 1]);
      return force[i - 1] + u * (force[i] - force[i - 1]);
    }
  }
  return force.back();
}

/// Largest mean over any window of `n` consecutive readings.
inline double maxMovingMean(const std::vector<hs::BumperSample>& s, std::size_t n) {
  if (s.size() < n) return 0.0;
  double sum = 0.0, best = -1e9;
  for (std::size_t i = 0; i < s.size(); ++i) {
    sum += s[i].torque_Nm;
    if (i >= n) sum -= s[i - n].torque_Nm;
    if (i + 1 >= n) best = std::max(best, sum / static_cast<double>(n));
  }
  return best;
}

}  // namespace sim_test
