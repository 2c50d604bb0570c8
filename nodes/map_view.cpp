#include "map_view.hpp"

#include <sensor_msgs/point_cloud2_iterator.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "conversions.hpp"
#include "haptic_exploration/learning/traversability.hpp"

namespace haptic_exploration::nodes {
namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

std::optional<bool> belowForce(float force_n, double f_trav_n) {
  if (std::isnan(force_n)) return std::nullopt;
  return force_n <= f_trav_n;
}
}  // namespace

float MapView::layerValue(CellIndex c, TileFloatLayer layer, const TileMirror& fallback) const {
  // A sender that owns every layer (the explorer) puts them all in the geometry tiles.
  const ElevationTile* t = geometry.tileAt(c);
  if (t != nullptr && !((*t).*layer).empty()) return geometry.value(c, layer);
  return fallback.value(c, layer);
}

float MapView::traversability(CellIndex c) const {
  const float geom = geometry.value(c, &ElevationTile::p_geom);
  if (std::isnan(geom)) return kNaN;
  const ElevationTile* t = geometry.tileAt(c);
  if (t != nullptr && !t->traversability.empty())
    return geometry.value(c, &ElevationTile::traversability);
  return static_cast<float>(fusedTraversability(
      belowForce(layerValue(c, &ElevationTile::haptic_force_n, haptic), f_trav_n_),
      geom < 0.5f ? GeometricTraversability::kObstacle : GeometricTraversability::kTraversable,
      belowForce(layerValue(c, &ElevationTile::predicted_force_n, prediction), f_trav_n_)));
}

sensor_msgs::PointCloud2 MapView::toCloud(const std_msgs::Header& header) const {
  std::size_t n = 0;
  geometry.forEachTile([&](const ElevationTile& t) {
    for (float h : t.elevation_m) n += std::isnan(h) ? 0 : 1;
  });
  sensor_msgs::PointCloud2 msg;
  msg.header = header;
  sensor_msgs::PointCloud2Modifier modifier(msg);
  using F = sensor_msgs::PointField;
  modifier.setPointCloud2Fields(10, "x", 1, F::FLOAT32, "y", 1, F::FLOAT32, "z", 1, F::FLOAT32,
                                "rgb", 1, F::FLOAT32, "elevation", 1, F::FLOAT32, "p_geom", 1,
                                F::FLOAT32, "traversability", 1, F::FLOAT32, "predicted_force_n", 1,
                                F::FLOAT32, "entropy_nat", 1, F::FLOAT32, "haptic_force_n", 1,
                                F::FLOAT32);
  modifier.resize(n);
  msg.is_dense = false;
  if (n == 0) return msg;
  sensor_msgs::PointCloud2Iterator<float> x(msg, "x");  // x..haptic_force_n are consecutive
  sensor_msgs::PointCloud2Iterator<std::uint8_t> bgr(msg, "rgb");
  const double res = geometry.resolution();
  geometry.forEachTile([&](const ElevationTile& t) {
    for (int dy = 0, i = 0; dy < t.size; ++dy) {
      for (int dx = 0; dx < t.size; ++dx, ++i) {
        const float h = t.elevation_m[std::size_t(i)];
        if (std::isnan(h)) continue;
        const CellIndex c{t.x0 + dx, t.y0 + dy};
        x[0] = static_cast<float>((c.x + 0.5) * res);
        x[1] = static_cast<float>((c.y + 0.5) * res);
        x[2] = h;
        x[4] = h;
        x[5] = t.p_geom.empty() ? kNaN : t.p_geom[std::size_t(i)];
        x[6] = traversability(c);
        x[7] = layerValue(c, &ElevationTile::predicted_force_n, prediction);
        x[8] = layerValue(c, &ElevationTile::entropy_nat, prediction);
        x[9] = layerValue(c, &ElevationTile::haptic_force_n, haptic);
        if (!t.rgb.empty()) {
          bgr[0] = t.rgb[3 * std::size_t(i) + 2];
          bgr[1] = t.rgb[3 * std::size_t(i) + 1];
          bgr[2] = t.rgb[3 * std::size_t(i)];
          bgr[3] = 0;
        }
        ++x;
        ++bgr;
      }
    }
  });
  return msg;
}

nav_msgs::OccupancyGrid MapView::toOccupancyGrid(const std_msgs::Header& header) const {
  CellIndex min, max;
  if (!geometry.bounds(min, max)) {
    return nodes::toOccupancyGrid(GridLayer<float>(), std::max(geometry.resolution(), 0.05),
                                  header);
  }
  GridLayer<float> layer(min, max.x - min.x + 1, max.y - min.y + 1, kNaN);
  geometry.forEachTile([&](const ElevationTile& t) {
    for (int dy = 0; dy < t.size; ++dy) {
      for (int dx = 0; dx < t.size; ++dx) {
        const CellIndex c{t.x0 + dx, t.y0 + dy};
        layer[c] = traversability(c);
      }
    }
  });
  return nodes::toOccupancyGrid(layer, geometry.resolution(), header);
}

}  // namespace haptic_exploration::nodes
