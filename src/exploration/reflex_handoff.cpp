#include "haptic_exploration/exploration/detail/reflex_handoff.hpp"

#include <limits>

namespace haptic_exploration::detail {

double apparentObstacleAhead(const std::vector<Eigen::Vector2d>& path,
                             const Eigen::Vector2d& robot_xy, double lookahead_m,
                             const GridLayer<std::int8_t>& geometric, const ElevationMap& map) {
  if (path.empty() || geometric.empty()) return std::numeric_limits<double>::infinity();
  std::size_t nearest = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < path.size(); ++i) {
    const double d = (path[i] - robot_xy).squaredNorm();
    if (d < best) best = d, nearest = i;
  }
  double along = 0.0;
  for (std::size_t i = nearest; i < path.size(); ++i) {
    if (i > nearest) along += (path[i] - path[i - 1]).norm();
    if (along > lookahead_m) break;
    CellIndex c;
    if (!map.tryToIndex(path[i], c)) continue;
    if (geometric.valueOr(c, kGeomUnknown) == kGeomObstacle) return (path[i] - robot_xy).norm();
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace haptic_exploration::detail
