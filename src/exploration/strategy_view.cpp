#include "haptic_exploration/exploration/detail/strategy_view.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace haptic_exploration::detail {

StrategyInputs strategyInputsFor(const TerrainModel& terrain, const Eigen::Vector2d& robot_xy,
                                 double now_s, const StrategyViewOptions& options) {
  const TerrainLayers& layers =
      options.information_gain ? terrain.layers() : terrain.layersWithoutInformationGain();
  const ElevationMap& map = terrain.map();
  StrategyInputs in;
  in.resolution_m = layers.resolution_m;
  in.now_s = now_s;
  in.robot = map.toIndex(robot_xy);
  // The robot is a 0.4 m square walking on 5 cm cells: plan through cells that are passable by
  // eq. (4) and not within its radius of an untraversable cell, except right around the robot
  // so that it can always leave the spot it stands on.
  in.traversable = layers.traversable;
  if (!layers.too_close.empty()) {
    const double escape2 = options.escape_radius_m * options.escape_radius_m;
    for (std::size_t i = 0; i < in.traversable.size(); ++i) {
      if (layers.too_close.data()[i] == 0) continue;
      const Eigen::Vector2d c = map.cellCenter(in.traversable.cellAt(i));
      if ((c - robot_xy).squaredNorm() > escape2) in.traversable.data()[i] = 0;
    }
  }
  in.geometric = layers.geometric;
  // For the strategy a depression is no apparent obstacle (nothing there to push or probe): it
  // is passed as unknown, and p_hat = 0 keeps it untraversable.
  for (std::size_t i = 0; i < in.geometric.size() && i < layers.depression.size(); ++i) {
    if (layers.depression.data()[i] != 0) in.geometric.data()[i] = kGeomUnknown;
  }
  in.penalty = layers.penalty;
  if (options.information_gain) in.information_gain = layers.information_gain;
  if (options.min_information_gain > 0.0) {
    for (float& v : in.information_gain.data()) {
      if (v < options.min_information_gain) v = 0.f;
    }
  }
  // Exploration goals are ground the robot can stand on to look around: not the cells of an
  // apparent obstacle it would push through (a curtain learned passable), nor the free cells of
  // its flat top, from where the camera would see over everything around. Standing "in" a
  // curtain the robot pushes on, overshoots and comes back, and the goal is never reached.
  for (std::size_t i = 0; i < in.information_gain.size() && i < layers.geometric.size(); ++i) {
    const std::int8_t g = layers.geometric.data()[i];
    if (g == kGeomObstacle ||
        (g == kGeomTraversable && i < layers.ground.size() && layers.ground.data()[i] == 0)) {
      in.information_gain.data()[i] = 0.f;
    }
  }
  if (options.max_explore_distance_m > 0.0 && options.explore_center) {
    const double r2 = options.max_explore_distance_m * options.max_explore_distance_m;
    for (std::size_t i = 0; i < in.information_gain.size(); ++i) {
      const Eigen::Vector2d c = map.cellCenter(in.information_gain.cellAt(i));
      if ((c - *options.explore_center).squaredNorm() > r2) in.information_gain.data()[i] = 0.f;
    }
  }
  const bool learning = terrain.params().learning_enabled;
  if (learning && !options.bumper_alive) {
    maskUnprobedObstacles(terrain, robot_xy, options.escape_radius_m, in);
  }
  if (learning && options.bumper_alive) {
    in.predicted_entropy = layers.predicted_entropy;
    in.predictor_learned = terrain.predictor().learned();
  } else {
    // Baseline (or a dead bumper): apparent obstacles are untraversable and never probed, so
    // the mission ends when geometric exploration does. An all-NaN entropy layer with "learned"
    // gives no probe goal (eq. 25 finds nothing above I_thr).
    in.predicted_entropy =
        GridLayer<float>(layers.traversable.origin(), layers.traversable.width(),
                         layers.traversable.height(), std::numeric_limits<float>::quiet_NaN());
    in.predictor_learned = true;
  }
  return in;
}

void maskUnprobedObstacles(const TerrainModel& terrain, const Eigen::Vector2d& robot_xy,
                           double escape_radius_m, StrategyInputs& in) {
  const TerrainLayers& layers = terrain.layersWithoutInformationGain();
  const GridLayer<std::int8_t>& geometric = layers.geometric;
  if (geometric.empty() || in.traversable.empty()) return;
  const double res = layers.resolution_m;
  const double robot_radius_m = terrain.params().distance.robot_radius_m;
  const int r = static_cast<int>(std::ceil(robot_radius_m / res));
  const double r2 = (robot_radius_m / res) * (robot_radius_m / res);
  const double escape2 = escape_radius_m * escape_radius_m;
  std::vector<CellIndex> blocked;
  for (std::size_t i = 0; i < geometric.size(); ++i) {
    if (geometric.data()[i] != kGeomObstacle || layers.traversable.data()[i] == 0) continue;
    if (std::isfinite(layers.haptic_force.data()[i])) continue;  // haptic truth: p_haptic holds
    blocked.push_back(geometric.cellAt(i));
  }
  for (const CellIndex b : blocked) {
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        if (dx * dx + dy * dy > r2) continue;
        const CellIndex c{b.x + dx, b.y + dy};
        if (!in.traversable.contains(c) || in.traversable[c] == 0) continue;
        if ((terrain.map().cellCenter(c) - robot_xy).squaredNorm() <= escape2) {
          continue;  // the robot can always leave the spot it stands on
        }
        in.traversable[c] = 0;
      }
    }
  }
}

bool boxedIn(const StrategyInputs& in, std::size_t limit) {
  const GridLayer<std::uint8_t>& traversable = in.traversable;
  if (!traversable.contains(in.robot) || traversable[in.robot] == 0) return true;
  std::vector<std::uint8_t> seen(traversable.size(), 0);
  std::vector<CellIndex> frontier{in.robot};
  seen[traversable.offset(in.robot)] = 1;
  std::size_t reached = 1;
  while (!frontier.empty()) {
    const CellIndex c = frontier.back();
    frontier.pop_back();
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const CellIndex n{c.x + dx, c.y + dy};
        if (!traversable.contains(n) || traversable[n] == 0) continue;
        std::uint8_t& s = seen[traversable.offset(n)];
        if (s != 0) continue;
        s = 1;
        if (++reached >= limit) return false;
        frontier.push_back(n);
      }
    }
  }
  return true;
}

}  // namespace haptic_exploration::detail
