#include "haptic_exploration/exploration/goal_clustering.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <unordered_map>

namespace haptic_exploration {
namespace {

struct Cluster {
  double sum_x = 0.0;
  double sum_y = 0.0;
  std::size_t size = 0;
  std::int64_t bucket = 0;
  double meanX() const { return sum_x / static_cast<double>(size); }
  double meanY() const { return sum_y / static_cast<double>(size); }
};

std::int64_t bucketKey(std::int64_t bx, std::int64_t by) {
  const std::uint64_t key =
      (static_cast<std::uint64_t>(bx) << 32) ^ (static_cast<std::uint64_t>(by) & 0xFFFFFFFFull);
  return static_cast<std::int64_t>(key);
}

}  // namespace

std::string GoalClusteringParams::validate() const {
  if (!(std::isfinite(cluster_radius_m) && cluster_radius_m > 0.0)) {
    return "GoalClusteringParams.cluster_radius_m must be finite and > 0";
  }
  if (min_cluster_size < 0) return "GoalClusteringParams.min_cluster_size must be >= 0";
  if (!(std::isfinite(resolution_m) && resolution_m > 0.0)) {
    return "GoalClusteringParams.resolution_m must be finite and > 0";
  }
  return {};
}

std::vector<GoalCluster> clusterGoals(std::vector<CellIndex> cells,
                                      const GoalClusteringParams& params) {
  if (const std::string error = params.validate(); !error.empty()) {
    throw std::invalid_argument(error);
  }
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());

  const double radius = params.cluster_radius_m / params.resolution_m;  // [cells]
  const double radius2 = radius * radius;
  // Cluster means are indexed in square buckets of side d_cl: a mean closer than d_cl to a cell
  // lies in the cell's bucket or one of its 8 neighbours.
  const auto bucketOf = [radius](double x, double y) {
    return std::pair<std::int64_t, std::int64_t>{static_cast<std::int64_t>(std::floor(x / radius)),
                                                 static_cast<std::int64_t>(std::floor(y / radius))};
  };
  std::unordered_map<std::int64_t, std::vector<int>> buckets;
  std::vector<Cluster> clusters;
  std::vector<int> cluster_of(cells.size(), -1);

  for (std::size_t i = 0; i < cells.size(); ++i) {
    const double x = cells[i].x, y = cells[i].y;
    const auto [bx, by] = bucketOf(x, y);
    int best = -1;
    double best_d2 = std::numeric_limits<double>::infinity();
    for (std::int64_t ny = by - 1; ny <= by + 1; ++ny) {
      for (std::int64_t nx = bx - 1; nx <= bx + 1; ++nx) {
        const auto it = buckets.find(bucketKey(nx, ny));
        if (it == buckets.end()) continue;
        for (const int id : it->second) {
          const Cluster& c = clusters[static_cast<std::size_t>(id)];
          const double ddx = c.meanX() - x, ddy = c.meanY() - y;
          const double d2 = ddx * ddx + ddy * ddy;
          if (d2 < best_d2 || (d2 == best_d2 && id < best)) {
            best_d2 = d2;
            best = id;
          }
        }
      }
    }
    if (best < 0 || !(best_d2 < radius2)) {  // Alg. 1 lines 3-4 and 10: a new cluster
      best = static_cast<int>(clusters.size());
      Cluster c;
      c.bucket = bucketKey(bx, by);
      clusters.push_back(c);
      buckets[c.bucket].push_back(best);
    }
    Cluster& c = clusters[static_cast<std::size_t>(best)];  // Alg. 1 line 8: join it
    c.sum_x += x;
    c.sum_y += y;
    ++c.size;
    cluster_of[i] = best;
    const auto [mx, my] = bucketOf(c.meanX(), c.meanY());
    const std::int64_t key = bucketKey(mx, my);
    if (key != c.bucket) {  // the mean moved into another bucket
      auto& old_list = buckets[c.bucket];
      old_list.erase(std::find(old_list.begin(), old_list.end(), best));
      auto& new_list = buckets[key];
      new_list.insert(std::lower_bound(new_list.begin(), new_list.end(), best), best);
      c.bucket = key;
    }
  }

  // Representatives (Alg. 1 lines 13-16): the member closest to the final mean.
  std::vector<double> best_d2(clusters.size(), std::numeric_limits<double>::infinity());
  std::vector<CellIndex> representative(clusters.size());
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const auto id = static_cast<std::size_t>(cluster_of[i]);
    const double ddx = cells[i].x - clusters[id].meanX(), ddy = cells[i].y - clusters[id].meanY();
    const double d2 = ddx * ddx + ddy * ddy;
    if (d2 < best_d2[id]) {  // strict: ties keep the first cell in row-major order
      best_d2[id] = d2;
      representative[id] = cells[i];
    }
  }
  std::vector<GoalCluster> out;
  for (std::size_t id = 0; id < clusters.size(); ++id) {
    if (clusters[id].size <= static_cast<std::size_t>(params.min_cluster_size)) continue;
    out.push_back(GoalCluster{representative[id], clusters[id].size, clusters[id].meanX(),
                              clusters[id].meanY()});
  }
  return out;
}

std::vector<GoalCluster> clusterGoals(const GridLayer<float>& information_gain,
                                      const GoalClusteringParams& params) {
  std::vector<CellIndex> cells;
  for (std::size_t i = 0; i < information_gain.size(); ++i) {
    if (information_gain.data()[i] > 0.f) cells.push_back(information_gain.cellAt(i));
  }
  return clusterGoals(std::move(cells), params);
}

}  // namespace haptic_exploration
