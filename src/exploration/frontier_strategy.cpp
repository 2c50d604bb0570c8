#include "haptic_exploration/exploration/frontier_strategy.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <stdexcept>

#include "haptic_exploration/planning/dijkstra.hpp"

namespace haptic_exploration {
namespace {

bool finitePositive(double v) { return std::isfinite(v) && v > 0.0; }

template <class T>
void requireGeometry(const GridLayer<T>& layer, const GridLayer<std::uint8_t>& reference,
                     const char* name) {
  if (!layer.empty() &&
      !(layer.origin() == reference.origin() && layer.width() == reference.width() &&
        layer.height() == reference.height())) {
    throw std::invalid_argument(std::string("FrontierStrategy: StrategyInputs.") + name +
                                " must be empty or match the traversable layer's geometry");
  }
}

constexpr int kN4[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
constexpr int kN8[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {1, -1}, {-1, 1}, {-1, -1}};

}  // namespace

std::string FrontierStrategyParams::validate() const {
  if (!(std::isfinite(potential_scale) && potential_scale >= 0.0)) {
    return "FrontierStrategyParams.potential_scale must be finite and >= 0";
  }
  if (!(std::isfinite(gain_scale) && gain_scale >= 0.0)) {
    return "FrontierStrategyParams.gain_scale must be finite and >= 0";
  }
  if (!(std::isfinite(min_frontier_size_m) && min_frontier_size_m >= 0.0)) {
    return "FrontierStrategyParams.min_frontier_size_m must be finite and >= 0";
  }
  if (!finitePositive(progress_timeout_s)) {
    return "FrontierStrategyParams.progress_timeout_s must be finite and > 0";
  }
  if (!(std::isfinite(blacklist_tolerance_m) && blacklist_tolerance_m >= 0.0)) {
    return "FrontierStrategyParams.blacklist_tolerance_m must be finite and >= 0";
  }
  if (max_reported_candidates < 0) {
    return "FrontierStrategyParams.max_reported_candidates must be >= 0";
  }
  return {};
}

FrontierStrategy::FrontierStrategy(FrontierStrategyParams params) : params_(params) {
  if (const std::string error = params_.validate(); !error.empty()) {
    throw std::invalid_argument(error);
  }
}

std::vector<Frontier> FrontierStrategy::search(const StrategyInputs& in) const {
  const GridLayer<std::uint8_t>& trav = in.traversable;
  if (in.elevation.empty() && !trav.empty()) {
    throw std::invalid_argument(
        "FrontierStrategy::search: StrategyInputs.elevation must be given (NaN = unobserved)");
  }
  requireGeometry(in.elevation, trav, "elevation");
  std::vector<Frontier> frontiers;
  if (trav.empty() || !trav.contains(in.robot)) return frontiers;
  const auto unknown = [&](CellIndex c) { return std::isnan(in.elevation[c]); };
  const auto free = [&](CellIndex c) { return trav[c] == 1 && !unknown(c); };

  // The start: the robot's cell, or the closest known free cell (explore_lite's nearestCell).
  CellIndex start = in.robot;
  if (!free(start)) {
    GridLayer<std::uint8_t> seen(trav.origin(), trav.width(), trav.height(), 0);
    std::deque<CellIndex> queue{in.robot};
    seen[in.robot] = 1;
    bool found = false;
    while (!queue.empty() && !found) {
      const CellIndex c = queue.front();
      queue.pop_front();
      for (const auto& d : kN4) {
        const CellIndex n{c.x + d[0], c.y + d[1]};
        if (!trav.contains(n) || seen[n]) continue;
        seen[n] = 1;
        if (free(n)) {
          start = n;
          found = true;
          break;
        }
        queue.push_back(n);
      }
    }
    if (!found) return frontiers;
  }

  const double res = in.resolution_m;
  const auto distance = [&](CellIndex c) {
    return res *
           std::hypot(static_cast<double>(c.x - in.robot.x), static_cast<double>(c.y - in.robot.y));
  };
  // A frontier cell: unobserved, with a known free 4-neighbour.
  const auto frontierCell = [&](CellIndex c) {
    if (!unknown(c)) return false;
    for (const auto& d : kN4) {
      const CellIndex n{c.x + d[0], c.y + d[1]};
      if (trav.contains(n) && free(n)) return true;
    }
    return false;
  };
  GridLayer<std::uint8_t> visited(trav.origin(), trav.width(), trav.height(), 0);
  GridLayer<std::uint8_t> flagged(trav.origin(), trav.width(), trav.height(), 0);
  std::deque<CellIndex> bfs{start};
  visited[start] = 1;
  const double min_cells = params_.min_frontier_size_m / res - 1e-9;
  while (!bfs.empty()) {
    const CellIndex c = bfs.front();
    bfs.pop_front();
    for (const auto& d : kN4) {
      const CellIndex n{c.x + d[0], c.y + d[1]};
      if (!trav.contains(n) || visited[n]) continue;
      if (free(n)) {
        visited[n] = 1;
        bfs.push_back(n);
      } else if (!flagged[n] && frontierCell(n)) {
        // A new frontier: every frontier cell 8-connected to this one.
        Frontier f;
        std::deque<CellIndex> grow{n};
        flagged[n] = 1;
        double sx = 0.0, sy = 0.0;
        while (!grow.empty()) {
          const CellIndex g = grow.front();
          grow.pop_front();
          f.cells.push_back(g);
          sx += g.x;
          sy += g.y;
          const double dg = distance(g);
          if (dg < f.min_distance_m) {
            f.min_distance_m = dg;
            f.closest = g;
          }
          for (const auto& e : kN8) {
            const CellIndex m{g.x + e[0], g.y + e[1]};
            if (!trav.contains(m) || flagged[m] || !frontierCell(m)) continue;
            flagged[m] = 1;
            grow.push_back(m);
          }
        }
        if (static_cast<double>(f.cells.size()) < min_cells) continue;
        const double count = static_cast<double>(f.cells.size());
        f.centroid = {static_cast<int>(std::floor(sx / count + 0.5)),
                      static_cast<int>(std::floor(sy / count + 0.5))};
        f.cost =
            params_.potential_scale * f.min_distance_m * res - params_.gain_scale * count * res;
        frontiers.push_back(std::move(f));
      }
    }
  }
  std::stable_sort(frontiers.begin(), frontiers.end(),
                   [](const Frontier& a, const Frontier& b) { return a.cost < b.cost; });
  return frontiers;
}

bool FrontierStrategy::isBlacklisted(CellIndex centroid) const {
  const double tolerance = params_.blacklist_tolerance_m / resolution_m_;
  for (const CellIndex b : blacklist_) {
    if (std::abs(centroid.x - b.x) < tolerance && std::abs(centroid.y - b.y) < tolerance) {
      return true;
    }
  }
  return false;
}

void FrontierStrategy::reportFailure(CellIndex goal) {
  blacklist_.push_back(has_goal_ ? goal_centroid_ : goal);
  has_goal_ = false;
}

void FrontierStrategy::holdTimers(double held_s) {
  if (has_goal_ && std::isfinite(held_s) && held_s > 0.0) last_progress_s_ += held_s;
}

void FrontierStrategy::clearBlacklist() {
  blacklist_.clear();
  has_goal_ = false;
}

ExplorationDecision FrontierStrategy::decide(const StrategyInputs& in) {
  if (!std::isfinite(in.now_s)) {
    throw std::invalid_argument("FrontierStrategy::decide: StrategyInputs.now_s must be finite");
  }
  if (!finitePositive(in.resolution_m)) {
    throw std::invalid_argument(
        "FrontierStrategy::decide: StrategyInputs.resolution_m must be finite and > 0");
  }
  requireGeometry(in.penalty, in.traversable, "penalty");
  resolution_m_ = in.resolution_m;
  if (has_clock_ && in.now_s < last_now_s_) has_goal_ = false;  // sim reset
  has_clock_ = true;
  last_now_s_ = in.now_s;

  ExplorationDecision decision;
  decision.reason = DecisionReason::kBlocked;
  if (in.traversable.empty()) {
    decision.detail = "empty map";
    has_goal_ = false;
    return decision;
  }
  if (!in.traversable.contains(in.robot)) {
    decision.detail = "robot outside the map";
    has_goal_ = false;
    return decision;
  }
  const std::vector<Frontier> frontiers = search(in);
  bool any_free = false;
  for (std::size_t i = 0; i < in.traversable.size() && !any_free; ++i) {
    any_free = in.traversable.data()[i] == 1 && !std::isnan(in.elevation.data()[i]);
  }
  if (!any_free) {  // nothing observed to stand on yet: no search can say the map is done
    decision.detail = "no known free cell";
    has_goal_ = false;
    return decision;
  }
  if (frontiers.empty()) {
    decision.reason = DecisionReason::kFinished;
    decision.detail = "no frontier left";
    has_goal_ = false;
    return decision;
  }

  // Paths through traversable cells (unknown ones included, as move_base plans into unknown).
  const GridLayer<std::uint8_t>& trav = in.traversable;
  GridLayer<std::uint8_t> passable(trav.origin(), trav.width(), trav.height(), kCellBlocked);
  for (std::size_t i = 0; i < trav.size(); ++i) {
    if (trav.data()[i] == 1) passable.data()[i] = kCellPassable;
  }
  const CostField field = costToAllFrom(in.robot, passable, in.penalty, in.resolution_m);
  const auto goalOf = [&](const Frontier& f) {
    if (field.reachable(f.centroid)) return f.centroid;
    CellIndex best = f.centroid;
    double best_d2 = std::numeric_limits<double>::infinity();
    for (const CellIndex c : f.cells) {
      if (!field.reachable(c)) continue;
      const double dx = c.x - f.centroid.x, dy = c.y - f.centroid.y;
      if (dx * dx + dy * dy < best_d2) {
        best_d2 = dx * dx + dy * dy;
        best = c;
      }
    }
    return best;
  };

  std::vector<GoalCandidate> candidates;
  for (const Frontier& f : frontiers) {
    GoalCandidate g;
    g.cell = goalOf(f);
    g.cost = field.costTo(g.cell);
    g.value = f.cost;
    g.blacklisted = isBlacklisted(f.centroid);
    candidates.push_back(g);
  }
  for (;;) {
    std::size_t skipped = 0;
    std::size_t chosen = frontiers.size();
    for (std::size_t i = 0; i < frontiers.size(); ++i) {
      candidates[i].blacklisted = isBlacklisted(frontiers[i].centroid);
      if (candidates[i].blacklisted || !std::isfinite(candidates[i].cost)) {
        ++skipped;
        continue;
      }
      chosen = i;
      break;
    }
    if (chosen == frontiers.size()) {
      decision.reason = DecisionReason::kBlocked;
      decision.blacklisted_goals = skipped;
      decision.detail =
          "all " + std::to_string(frontiers.size()) + " frontiers blacklisted or unreachable";
      has_goal_ = false;
      break;
    }
    const Frontier& f = frontiers[chosen];
    const bool same_goal = has_goal_ && f.centroid == goal_centroid_;
    if (!same_goal || f.min_distance_m < best_distance_m_) {
      last_progress_s_ = in.now_s;  // a new goal, or progress on this one
      best_distance_m_ = f.min_distance_m;
    }
    has_goal_ = true;
    goal_centroid_ = f.centroid;
    if (in.now_s - last_progress_s_ > params_.progress_timeout_s) {
      blacklist_.push_back(f.centroid);  // no progress for too long: the next frontier
      has_goal_ = false;
      continue;
    }
    decision.reason = DecisionReason::kExplore;
    decision.goal = candidates[chosen].cell;
    decision.path = field.pathTo(decision.goal);
    decision.cost = candidates[chosen].cost;
    decision.value = f.cost;
    decision.blacklisted_goals = skipped;
    char detail[96];
    std::snprintf(detail, sizeof detail, "cheapest of %zu frontiers (%zu cells, %.2f m away)",
                  frontiers.size(), f.cells.size(), f.min_distance_m);
    decision.detail = detail;
    break;
  }
  if (candidates.size() > static_cast<std::size_t>(params_.max_reported_candidates)) {
    candidates.resize(static_cast<std::size_t>(params_.max_reported_candidates));
  }
  decision.candidates = std::move(candidates);
  return decision;
}

}  // namespace haptic_exploration
