#include "haptic_exploration/world/world_limits.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace haptic_exploration::world {
namespace {

[[noreturn]] void refuse(const std::string& key, const std::string& what) {
  throw std::invalid_argument("key '" + key + "': " + what);
}

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Key path of an object's field, with its name for the reader.
std::string objectKey(std::size_t i, const WorldObject& o, const std::string& field) {
  return "objects[" + std::to_string(i) + "]" + (field.empty() ? "" : "." + field) +
         (o.name.empty() ? "" : " (" + o.name + ")");
}

void requireAtMost(const std::string& key, double value, double limit, const char* limit_name) {
  if (!(std::abs(value) <= limit)) {
    refuse(key, number(value) + " exceeds the limit of " + number(limit) + " (" + limit_name +
                    ", world_limits.hpp)");
  }
}

void requireAtLeast(const std::string& key, double value, double limit, const char* limit_name) {
  if (!(value >= limit)) {
    refuse(key, number(value) + " is below the limit of " + number(limit) + " (" + limit_name +
                    ", world_limits.hpp)");
  }
}

// Nodes along a cloth side, as the builder makes them: max(3, round(side / spacing) + 1), in
// double so that no ratio can overflow before it is compared.
double clothNodesAlong(double side_m, double spacing_m) {
  return std::max(3.0, std::round(side_m / spacing_m) + 1.0);
}

}  // namespace

void checkWorldLimits(const WorldDescription& world) {
  requireAtMost("ground.size_m", world.ground_size_m, kMaxGroundSize_m, "kMaxGroundSize_m");
  if (world.objects.size() > kMaxObjects) {
    refuse("objects", std::to_string(world.objects.size()) + " objects exceed the limit of " +
                          std::to_string(kMaxObjects) + " (kMaxObjects, world_limits.hpp)");
  }
  double cloth_nodes_total = 0.0;
  double stalk_bodies = 0.0;
  for (std::size_t i = 0; i < world.objects.size(); ++i) {
    const WorldObject& o = world.objects[i];
    for (int k = 0; k < 3; ++k) {
      requireAtMost(objectKey(i, o, "position_m[" + std::to_string(k) + "]"), o.position_m[k],
                    kMaxObjectExtent_m, "kMaxObjectExtent_m");
      requireAtMost(objectKey(i, o, "size_m[" + std::to_string(k) + "]"), o.size_m[k],
                    kMaxObjectExtent_m, "kMaxObjectExtent_m");
    }
    if (o.kind == ObjectKind::kCloth) {
      const std::string key = objectKey(i, o, "node_spacing_m");
      requireAtLeast(key, o.node_spacing_m, kMinClothNodeSpacing_m, "kMinClothNodeSpacing_m");
      const double nodes = clothNodesAlong(o.size_m.x(), o.node_spacing_m) *
                           clothNodesAlong(o.size_m.z(), o.node_spacing_m);
      if (!(nodes <= static_cast<double>(kMaxClothNodes))) {
        refuse(key, number(o.node_spacing_m) + " m on a " + number(o.size_m.x()) + " x " +
                        number(o.size_m.z()) + " m sheet makes " + number(nodes) +
                        " nodes, above the limit of " + std::to_string(kMaxClothNodes) +
                        " (kMaxClothNodes, world_limits.hpp)");
      }
      cloth_nodes_total += nodes;
      if (cloth_nodes_total > static_cast<double>(kMaxClothNodesTotal)) {
        refuse(key, "the cloth sheets up to this one have " + number(cloth_nodes_total) +
                        " nodes, above the limit of " + std::to_string(kMaxClothNodesTotal) +
                        " (kMaxClothNodesTotal, world_limits.hpp)");
      }
    } else if (o.kind == ObjectKind::kStalks) {
      const std::string key = objectKey(i, o, "stalk_spacing_m");
      requireAtLeast(key, o.stalk_spacing_m, kMinStalkSpacing_m, "kMinStalkSpacing_m");
      requireAtLeast(objectKey(i, o, "stalk_diameter_m"), o.stalk_diameter_m, kMinStalkDiameter_m,
                     "kMinStalkDiameter_m");
      requireAtMost(objectKey(i, o, "stalk_diameter_m"), o.stalk_diameter_m, kMaxStalkDiameter_m,
                    "kMaxStalkDiameter_m");
      requireAtMost(objectKey(i, o, "size_m[2]"), o.size_m.z(), kMaxStalkHeight_m,
                    "kMaxStalkHeight_m");
      // As the builder grows them: floor(extent / spacing), at least one a side.
      const double stalks = std::max(1.0, std::floor(o.size_m.x() / o.stalk_spacing_m)) *
                            std::max(1.0, std::floor(o.size_m.y() / o.stalk_spacing_m));
      stalk_bodies += stalks * std::max(1, o.stalk_segments);
      if (!(stalk_bodies <= static_cast<double>(kMaxStalkBodies))) {
        refuse(key, number(o.stalk_spacing_m) + " m on a " + number(o.size_m.x()) + " x " +
                        number(o.size_m.y()) + " m patch makes " + number(stalks) +
                        " stalks; with the patches before it, " + number(stalk_bodies) +
                        " stalk segments, above the limit of " + std::to_string(kMaxStalkBodies) +
                        " (kMaxStalkBodies, world_limits.hpp)");
      }
    }
  }
  double bounding_area = 0.0;
  for (std::size_t s = 0; s < world.sections.size(); ++s) {
    for (std::size_t p = 0; p < world.sections[s].polygons_m.size(); ++p) {
      const FloorPolygon& poly = world.sections[s].polygons_m[p];
      const std::string key = "sections[" + std::to_string(s) + "] (" + world.sections[s].name +
                              ") piece " + std::to_string(p);
      if (poly.size() > kMaxPolygonVertices) {
        refuse(key, std::to_string(poly.size()) + " vertices exceed the limit of " +
                        std::to_string(kMaxPolygonVertices) +
                        " (kMaxPolygonVertices, world_limits.hpp)");
      }
      if (poly.empty()) refuse(key, "has no vertices");
      Eigen::Vector2d lo = poly.front(), hi = poly.front();
      for (const Eigen::Vector2d& v : poly) {
        requireAtMost(key, v.cwiseAbs().maxCoeff(), 0.5 * kMaxGroundSize_m,
                      "half of kMaxGroundSize_m");
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
      bounding_area += (hi - lo).prod();
      if (bounding_area > kMaxSectionsBoundingArea_m2) {
        refuse(key, "the section pieces up to this one span " + number(bounding_area) +
                        " m^2 of bounding boxes, above the limit of " +
                        number(kMaxSectionsBoundingArea_m2) +
                        " (kMaxSectionsBoundingArea_m2, world_limits.hpp)");
      }
    }
  }
}

}  // namespace haptic_exploration::world
