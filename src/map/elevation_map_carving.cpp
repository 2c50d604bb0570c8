// ElevationMap's free-space carving: every carving_every_n_clouds-th cloud is ray cast into an
// OctoMap ColorOcTree, and cells whose column holds a free voxel below their top are lowered.
#include <algorithm>
#include <cassert>
#include <cmath>
#include <utility>

#include "elevation_map_carver.hpp"
#include "haptic_exploration/map/elevation_map.hpp"

namespace haptic_exploration {

void ElevationMap::carve(const Eigen::Matrix3f& R, const Eigen::Vector3f& t,
                         const ColoredPointCloud& cloud, float t_rel, IntegrationStats& stats) {
  Carver& c = *carver_;
  const float min2 = static_cast<float>(params_.min_range_m * params_.min_range_m);
  const float max2 = static_cast<float>(params_.max_range_m * params_.max_range_m);
  // OctoMap keys are 16 bit: stay well inside its +-2^15 voxels instead of letting it print.
  const float octo_limit = static_cast<float>(0.99 * 32768.0 * params_.carving_resolution_m);
  c.scan.clear();
  c.scan_colors.clear();
  const Eigen::Index n = cloud.size();
  const float* p = cloud.points.data();
  for (Eigen::Index i = 0; i < n; i += params_.carving_ray_stride) {
    const Eigen::Vector3f ps(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
    const float r2 = ps.squaredNorm();
    if (!(r2 >= min2 && r2 <= max2)) continue;  // also drops NaN
    const Eigen::Vector3f pm = R * ps + t;
    if (!(pm.cwiseAbs().maxCoeff() < octo_limit)) continue;
    c.scan.push_back(pm.x(), pm.y(), pm.z());
    c.scan_colors.push_back(cloud.colors[static_cast<std::size_t>(i)]);
  }
  if (c.scan.size() == 0 || !(t.cwiseAbs().maxCoeff() < octo_limit)) return;
  stats.carving_ran = true;

  const octomap::point3d origin(t.x(), t.y(), t.z());
  c.free_cells.clear();
  c.occupied_cells.clear();
  c.tree.computeUpdate(c.scan, origin, c.free_cells, c.occupied_cells, -1.0);
  for (const auto& key : c.free_cells) c.tree.updateNode(key, false, false);
  for (const auto& key : c.occupied_cells) c.tree.updateNode(key, true, false);
  for (std::size_t i = 0; i < c.scan.size(); ++i) {
    const octomap::point3d& q = c.scan.getPoint(static_cast<unsigned>(i));
    const Rgb8 col = c.scan_colors[i];
    c.tree.integrateNodeColor(q.x(), q.y(), q.z(), col.r, col.g, col.b);
  }

  // A voxel that is free (by the accumulated occupancy, not just this ray) and lies wholly below
  // a cell's stored top contradicts the 2.5D "solid column up to the top" reading of that cell.
  const double res = params_.carving_resolution_m;
  const double cell = params_.cell_size_m;
  const double margin = params_.carving_margin_m;
  c.lowered.clear();
  for (const auto& key : c.free_cells) {
    const octomap::ColorOcTreeNode* node = c.tree.search(key);
    if (node == nullptr || c.tree.isNodeOccupied(node)) continue;
    const octomap::point3d center = c.tree.keyToCoord(key);
    const double z_bottom = center.z() - 0.5 * res;
    const double z_top = center.z() + 0.5 * res;
    // Cells whose centre lies in the voxel footprint.
    const int x0 = static_cast<int>(std::ceil((center.x() - 0.5 * res) / cell - 0.5));
    const int x1 = static_cast<int>(std::ceil((center.x() + 0.5 * res) / cell - 0.5)) - 1;
    const int y0 = static_cast<int>(std::ceil((center.y() - 0.5 * res) / cell - 0.5));
    const int y1 = static_cast<int>(std::ceil((center.y() + 0.5 * res) / cell - 0.5)) - 1;
    cells_.forEachInBox({x0, y0}, {x1, y1}, [&](CellIndex ci, const ElevationCell& ec) {
      if (z_top <= ec.height_m - margin) {
        c.lowered.emplace_back(ci, static_cast<float>(z_bottom));
      }
    });
  }
  if (c.lowered.empty()) return;
  // The lowest contradicting free voxel of a column wins, independent of KeySet order.
  std::sort(c.lowered.begin(), c.lowered.end(), [](const auto& a, const auto& b) {
    return a.first < b.first || (a.first == b.first && a.second < b.second);
  });
  const float carved_variance = static_cast<float>(res * res);
  for (std::size_t i = 0; i < c.lowered.size(); ++i) {
    if (i > 0 && c.lowered[i].first == c.lowered[i - 1].first) continue;
    const CellIndex ci = c.lowered[i].first;
    ElevationCell* ec = cells_.find(ci);
    assert(ec != nullptr);
    ec->height_m = c.lowered[i].second;
    ec->variance_m2 = std::max(ec->variance_m2, carved_variance);
    ec->observations = 0;  // the colour of the new top is learnt afresh
    ec->last_update_s = t_rel;
    ++stats.cells_carved;
    stats.changed_min = {std::min(stats.changed_min.x, ci.x), std::min(stats.changed_min.y, ci.y)};
    stats.changed_max = {std::max(stats.changed_max.x, ci.x), std::max(stats.changed_max.y, ci.y)};
  }
}

}  // namespace haptic_exploration
