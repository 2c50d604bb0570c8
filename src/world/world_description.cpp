#include "haptic_exploration/world/world_description.hpp"

#include <cmath>
#include <stdexcept>

namespace haptic_exploration::world {
namespace {

double polygonArea(const FloorPolygon& poly) {
  double twice = 0.0;
  for (std::size_t i = 0, n = poly.size(); i < n; ++i) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[(i + 1) % n];
    twice += a.x() * b.y() - b.x() * a.y();
  }
  return 0.5 * std::abs(twice);
}

// Even-odd crossing test.
bool polygonContains(const FloorPolygon& poly, const Eigen::Vector2d& p) {
  bool inside = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

}  // namespace

double Section::area_m2() const {
  double area = 0.0;
  for (const auto& poly : polygons_m) area += polygonArea(poly);
  return area;
}

bool Section::contains(const Eigen::Vector2d& point_m) const {
  for (const auto& poly : polygons_m) {
    if (polygonContains(poly, point_m)) return true;
  }
  return false;
}

int WorldDescription::sectionAt(const Eigen::Vector2d& point_m) const {
  for (std::size_t i = 0; i < sections.size(); ++i) {
    if (sections[i].contains(point_m)) return static_cast<int>(i);
  }
  return -1;
}

double WorldDescription::sectionsArea_m2() const {
  double area = 0.0;
  for (const auto& s : sections) area += s.area_m2();
  return area;
}

bool WorldObject::footprintContains(const Eigen::Vector2d& point_m, double margin_m) const {
  const double yaw = yaw_deg * M_PI / 180.0;
  const Eigen::Vector2d d = point_m - position_m.head<2>();
  // Into the object frame (rotate by -yaw).
  const Eigen::Vector2d local(std::cos(yaw) * d.x() + std::sin(yaw) * d.y(),
                              -std::sin(yaw) * d.x() + std::cos(yaw) * d.y());
  if (kind == ObjectKind::kRigid && shape == RigidShape::kCylinder) {
    return local.norm() <= 0.5 * size_m.x() + margin_m;
  }
  return std::abs(local.x()) <= 0.5 * size_m.x() + margin_m &&
         std::abs(local.y()) <= 0.5 * size_m.y() + margin_m;
}

bool WorldDescription::insideRigidFootprint(const Eigen::Vector2d& point_m) const {
  for (const auto& o : objects) {
    if (o.kind == ObjectKind::kRigid && o.footprintContains(point_m)) return true;
  }
  return false;
}

double WorldDescription::reachableFloorArea_m2(double cell_m) const {
  if (!(cell_m > 0.0)) throw std::invalid_argument("reachableFloorArea_m2: cell_m must be > 0");
  double area = 0.0;
  for (const auto& s : sections) {
    for (const auto& poly : s.polygons_m) {
      Eigen::Vector2d lo = poly.front();
      Eigen::Vector2d hi = poly.front();
      for (const auto& v : poly) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
      for (double y = lo.y() + 0.5 * cell_m; y < hi.y(); y += cell_m) {
        for (double x = lo.x() + 0.5 * cell_m; x < hi.x(); x += cell_m) {
          const Eigen::Vector2d p(x, y);
          if (polygonContains(poly, p) && !insideRigidFootprint(p)) area += cell_m * cell_m;
        }
      }
    }
  }
  return area;
}

}  // namespace haptic_exploration::world
