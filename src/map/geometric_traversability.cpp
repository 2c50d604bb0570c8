#include "haptic_exploration/map/geometric_traversability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "haptic_exploration/map/elevation_map.hpp"

namespace haptic_exploration {

namespace {

void throwIfInvalid(const GeometricTraversabilityParams& params) {
  const std::string error = params.validate();
  if (!error.empty()) throw std::invalid_argument(error);
}

// Fills out[c] for c in the inclusive box [min, max] (which must lie in out's window) from
// `elevation`, whose window should cover [min - 1, max + 1]; cells beyond it are unobserved.
void computeBox(const GridLayer<float>& elevation, CellIndex min, CellIndex max,
                const GeometricTraversabilityParams& params, GridLayer<std::int8_t>& out) {
  const double t_trav = params.max_step_height_m;
  const bool unknown_blocks = params.unknown_neighbours == UnknownNeighbourPolicy::kObstacle;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int y = min.y; y <= max.y; ++y) {
    for (int x = min.x; x <= max.x; ++x) {
      const float h = elevation.valueOr({x, y}, nan);
      std::int8_t value = kGeomUnknown;
      if (!std::isnan(h)) {
        value = kGeomTraversable;
        for (int dy = -1; dy <= 1 && value == kGeomTraversable; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            if (dx == 0 && dy == 0) continue;
            const float hn = elevation.valueOr({x + dx, y + dy}, nan);
            const bool blocked =
                std::isnan(hn) ? unknown_blocks
                               : std::fabs(static_cast<double>(h) - hn) > t_trav;  // eq. (5)-(6)
            if (blocked) {
              value = kGeomObstacle;
              break;
            }
          }
        }
      }
      out[CellIndex{x, y}] = value;
    }
  }
}

}  // namespace

std::string GeometricTraversabilityParams::validate() const {
  if (!(std::isfinite(max_step_height_m) && max_step_height_m >= 0.0)) {
    std::ostringstream s;
    s << "GeometricTraversabilityParams.max_step_height_m = " << max_step_height_m
      << " must be finite and >= 0";
    return s.str();
  }
  if (unknown_neighbours != UnknownNeighbourPolicy::kIgnore &&
      unknown_neighbours != UnknownNeighbourPolicy::kObstacle) {
    return "GeometricTraversabilityParams.unknown_neighbours has an invalid value";
  }
  return {};
}

GridLayer<std::int8_t> geometricTraversability(const GridLayer<float>& elevation,
                                               const GeometricTraversabilityParams& params) {
  throwIfInvalid(params);
  GridLayer<std::int8_t> out(elevation.origin(), elevation.width(), elevation.height(),
                             kGeomUnknown);
  if (out.empty()) return out;
  const CellIndex o = elevation.origin();
  computeBox(elevation, o, {o.x + elevation.width() - 1, o.y + elevation.height() - 1}, params,
             out);
  return out;
}

GridLayer<std::int8_t> geometricTraversability(const ElevationMap& map, CellIndex min,
                                               CellIndex max,
                                               const GeometricTraversabilityParams& params) {
  throwIfInvalid(params);
  if (!ElevationMap::CellTree::representable(min) || !ElevationMap::CellTree::representable(max) ||
      min.x > max.x || min.y > max.y) {
    throw std::invalid_argument("geometricTraversability: box (" + std::to_string(min.x) + ", " +
                                std::to_string(min.y) + ")..(" + std::to_string(max.x) + ", " +
                                std::to_string(max.y) + ") is empty or not representable");
  }
  GridLayer<std::int8_t> out(min, max.x - min.x + 1, max.y - min.y + 1, kGeomUnknown);
  const GridLayer<float> elevation =
      map.elevationLayer({min.x - 1, min.y - 1}, {max.x + 1, max.y + 1});
  computeBox(elevation, min, max, params, out);
  return out;
}

std::size_t updateGeometricTraversability(const ElevationMap& map, CellIndex changed_min,
                                          CellIndex changed_max, GridLayer<std::int8_t>& layer,
                                          const GeometricTraversabilityParams& params) {
  throwIfInvalid(params);
  if (layer.empty() || changed_min.x > changed_max.x || changed_min.y > changed_max.y) return 0;
  const CellIndex o = layer.origin();
  const CellIndex min{std::max(changed_min.x - 1, o.x), std::max(changed_min.y - 1, o.y)};
  const CellIndex max{std::min(changed_max.x + 1, o.x + layer.width() - 1),
                      std::min(changed_max.y + 1, o.y + layer.height() - 1)};
  if (min.x > max.x || min.y > max.y) return 0;
  const GridLayer<float> elevation =
      map.elevationLayer({min.x - 1, min.y - 1}, {max.x + 1, max.y + 1});
  computeBox(elevation, min, max, params, layer);
  return static_cast<std::size_t>(max.x - min.x + 1) * static_cast<std::size_t>(max.y - min.y + 1);
}

GridLayer<std::uint8_t> groundLayer(const GridLayer<std::int8_t>& geometric, int min_cells) {
  if (min_cells < 1) {
    throw std::invalid_argument("groundLayer: min_cells = " + std::to_string(min_cells) +
                                " must be >= 1");
  }
  return largeRegions(geometric, kGeomTraversable, min_cells, false);
}

GridLayer<std::uint8_t> largeRegions(const GridLayer<std::int8_t>& geometric, std::int8_t value,
                                     int min_cells, bool edge_counts) {
  if (min_cells < 1) {
    throw std::invalid_argument("largeRegions: min_cells = " + std::to_string(min_cells) +
                                " must be >= 1");
  }
  const int w = geometric.width();
  const int h = geometric.height();
  GridLayer<std::uint8_t> large(geometric.origin(), w, h, 0);
  std::vector<std::uint8_t> seen(geometric.size(), 0);
  std::vector<int> region;  // the cells of one region, also the flood fill's stack
  for (std::size_t start = 0; start < geometric.size(); ++start) {
    if (seen[start] != 0 || geometric.data()[start] != value) continue;
    region.assign(1, static_cast<int>(start));
    seen[start] = 1;
    bool at_edge = false;
    for (std::size_t next = 0; next < region.size(); ++next) {
      const int x = region[next] % w;
      const int y = region[next] / w;
      at_edge = at_edge || x == 0 || y == 0 || x == w - 1 || y == h - 1;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int qx = x + dx, qy = y + dy;
          if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
          const int q = qy * w + qx;
          if (seen[q] != 0 || geometric.data()[q] != value) continue;
          seen[q] = 1;
          region.push_back(q);
        }
      }
    }
    if (static_cast<int>(region.size()) < min_cells && !(edge_counts && at_edge)) continue;
    for (const int q : region) large.data()[q] = 1;
  }
  return large;
}

}  // namespace haptic_exploration
