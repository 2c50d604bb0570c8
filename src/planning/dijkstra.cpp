#include "haptic_exploration/planning/dijkstra.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "haptic_exploration/planning/bucket_queue.hpp"

namespace haptic_exploration {
namespace {

constexpr int kDx[8] = {1, -1, 0, 0, 1, -1, 1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, 1, -1, -1};
constexpr std::uint8_t kNoParent = 8;

}  // namespace

bool CostField::reachable(CellIndex c) const { return std::isfinite(costTo(c)); }

double CostField::costTo(CellIndex c) const {
  return cost_.valueOr(c, std::numeric_limits<double>::infinity());
}

std::vector<CellIndex> CostField::pathTo(CellIndex goal) const {
  std::vector<CellIndex> cells;
  if (!reachable(goal)) return cells;
  CellIndex c = goal;
  for (;;) {
    cells.push_back(c);
    const std::uint8_t d = parent_[c];
    if (d == kNoParent) break;
    c = CellIndex{c.x - kDx[d], c.y - kDy[d]};
    if (cells.size() > cost_.size()) {  // cannot happen: parents form a tree
      cells.clear();
      return cells;
    }
  }
  std::reverse(cells.begin(), cells.end());
  return cells;
}

CostField costToAllFrom(CellIndex start, const GridLayer<std::uint8_t>& passable,
                        const GridLayer<float>& penalty, double resolution_m, double max_cost_m) {
  if (!(std::isfinite(resolution_m) && resolution_m > 0.0)) {
    throw std::invalid_argument("costToAllFrom: resolution_m must be finite and > 0, got " +
                                std::to_string(resolution_m));
  }
  if (std::isnan(max_cost_m)) throw std::invalid_argument("costToAllFrom: max_cost_m is NaN");
  const bool has_penalty = !penalty.empty();
  if (has_penalty &&
      (penalty.width() != passable.width() || penalty.height() != passable.height() ||
       penalty.origin() != passable.origin())) {
    throw std::invalid_argument(
        "costToAllFrom: penalty layer must be empty or match the passable layer's geometry");
  }
  double most_penalty = 0.0;  // bounds the queue's key span (with the diagonal step)
  if (has_penalty) {
    for (std::size_t i = 0; i < penalty.size(); ++i) {
      const float v = penalty.data()[i];
      if (std::isfinite(v)) most_penalty = std::max(most_penalty, static_cast<double>(v));
      if (!(v >= 0.f)) {
        throw std::invalid_argument("costToAllFrom: penalty must be >= 0 and not NaN, got " +
                                    std::to_string(penalty.data()[i]) + " at offset " +
                                    std::to_string(i));
      }
    }
  }

  constexpr double kInf = std::numeric_limits<double>::infinity();
  CostField field;
  field.start_ = start;
  field.cost_ = GridLayer<double>(passable.origin(), passable.width(), passable.height(), kInf);
  field.parent_ =
      GridLayer<std::uint8_t>(passable.origin(), passable.width(), passable.height(), kNoParent);
  if (!passable.contains(start)) return field;

  const int w = passable.width();
  const int h = passable.height();
  const std::uint8_t* pass = passable.data().data();
  const float* pen = has_penalty ? penalty.data().data() : nullptr;
  double* g = field.cost_.data().data();
  std::uint8_t* parent = field.parent_.data().data();
  std::vector<std::uint8_t> closed(passable.size(), 0);
  const double step[8] = {resolution_m,
                          resolution_m,
                          resolution_m,
                          resolution_m,
                          std::sqrt(2.0) * resolution_m,
                          std::sqrt(2.0) * resolution_m,
                          std::sqrt(2.0) * resolution_m,
                          std::sqrt(2.0) * resolution_m};

  // Dijkstra pushes within one edge cost of the last pop. Buckets narrower than the least edge
  // cost (resolution_m; half of it for rounding) make the queue's bucket order exact: nothing
  // popped from a bucket can improve an entry of the same bucket, so a cell's cost is final
  // when its first entry pops.
  BucketQueue<std::uint32_t> heap;
  heap.reset(std::min(std::sqrt(2.0) * resolution_m + most_penalty, 1e300), 0.5 * resolution_m);
  const std::size_t s = passable.offset(start);
  g[s] = 0.0;
  heap.push(0.0, static_cast<std::uint32_t>(s));
  while (!heap.empty()) {
    const std::size_t p = heap.pop();
    if (closed[p]) continue;  // stale duplicate
    closed[p] = 1;
    ++field.expansions_;
    if (p != s && pass[p] != kCellPassable) continue;  // terminal cells are not expanded
    const int x = static_cast<int>(p % static_cast<std::size_t>(w));
    const int y = static_cast<int>(p / static_cast<std::size_t>(w));
    bool orth[4] = {false, false, false, false};
    for (int d = 0; d < 8; ++d) {
      const int nx = x + kDx[d];
      const int ny = y + kDy[d];
      if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
      const std::size_t q =
          static_cast<std::size_t>(ny) * static_cast<std::size_t>(w) + static_cast<std::size_t>(nx);
      const std::uint8_t v = pass[q];
      if (d < 4) {
        orth[d] = v == kCellPassable;
      } else if (!(orth[kDx[d] > 0 ? 0 : 1] && orth[kDy[d] > 0 ? 2 : 3])) {
        continue;  // no corner cutting
      }
      if (v != kCellPassable && v != kCellTerminal) continue;
      if (closed[q]) continue;
      const double ng = g[p] + step[d] + (pen ? static_cast<double>(pen[q]) : 0.0);
      if (ng < g[q] && ng <= max_cost_m) {
        g[q] = ng;
        parent[q] = static_cast<std::uint8_t>(d);
        heap.push(ng, static_cast<std::uint32_t>(q));
      }
    }
  }
  return field;
}

GridLayer<float> costToAll(CellIndex start, const GridLayer<std::uint8_t>& passable,
                           const GridLayer<float>& penalty, double resolution_m) {
  const CostField field = costToAllFrom(start, passable, penalty, resolution_m);
  GridLayer<float> out(passable.origin(), passable.width(), passable.height());
  for (std::size_t i = 0; i < out.size(); ++i) {
    out.data()[i] = static_cast<float>(field.costs().data()[i]);
  }
  return out;
}

}  // namespace haptic_exploration
