#include "haptic_exploration/exploration/exploration_strategy.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "haptic_exploration/exploration/goal_clustering.hpp"
#include "haptic_exploration/map/geometric_traversability.hpp"
#include "haptic_exploration/planning/astar.hpp"
#include "haptic_exploration/planning/dijkstra.hpp"

namespace haptic_exploration {
namespace {

template <class A, class B>
bool sameGeometry(const GridLayer<A>& a, const GridLayer<B>& b) {
  return a.origin() == b.origin() && a.width() == b.width() && a.height() == b.height();
}

template <class T>
void requireGeometry(const GridLayer<T>& layer, const GridLayer<std::uint8_t>& reference,
                     const char* name) {
  if (!layer.empty() && !sameGeometry(layer, reference)) {
    throw std::invalid_argument(std::string("ExplorationStrategy::decide: StrategyInputs.") + name +
                                " must be empty or match the traversable layer's geometry");
  }
}

bool finitePositive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

std::string ExplorationStrategyParams::validate() const {
  if (!(std::isfinite(prediction_entropy_threshold_nat))) {
    return "ExplorationStrategyParams.prediction_entropy_threshold_nat must be finite";
  }
  if (!(std::isfinite(probe_entropy_tolerance_nat) && probe_entropy_tolerance_nat >= 0.0)) {
    return "ExplorationStrategyParams.probe_entropy_tolerance_nat must be finite and >= 0";
  }
  if (!(std::isfinite(probe_footprint_radius_m) && probe_footprint_radius_m >= 0.0)) {
    return "ExplorationStrategyParams.probe_footprint_radius_m must be finite and >= 0";
  }
  if (!(std::isfinite(passage_reach_m) && passage_reach_m >= 0.0)) {
    return "ExplorationStrategyParams.passage_reach_m must be finite and >= 0";
  }
  if (!(std::isfinite(passage_min_unknown_m2) && passage_min_unknown_m2 >= 0.0)) {
    return "ExplorationStrategyParams.passage_min_unknown_m2 must be finite and >= 0";
  }
  if (!finitePositive(cluster_radius_m)) {
    return "ExplorationStrategyParams.cluster_radius_m must be finite and > 0";
  }
  if (min_cluster_size < 0) return "ExplorationStrategyParams.min_cluster_size must be >= 0";
  if (!(std::isfinite(prediction_goal_clearance_m) && prediction_goal_clearance_m >= 0.0)) {
    return "ExplorationStrategyParams.prediction_goal_clearance_m must be finite and >= 0";
  }
  if (!(std::isfinite(blacklist_duration_s) && blacklist_duration_s >= 0.0)) {
    return "ExplorationStrategyParams.blacklist_duration_s must be finite and >= 0";
  }
  if (!(std::isfinite(blacklist_radius_m) && blacklist_radius_m >= 0.0)) {
    return "ExplorationStrategyParams.blacklist_radius_m must be finite and >= 0";
  }
  if (!(std::isfinite(probe_blacklist_radius_m) && probe_blacklist_radius_m >= 0.0)) {
    return "ExplorationStrategyParams.probe_blacklist_radius_m must be finite and >= 0";
  }
  if (!finitePositive(progress_timeout_s)) {
    return "ExplorationStrategyParams.progress_timeout_s must be finite and > 0";
  }
  if (!(std::isfinite(min_progress_m) && min_progress_m >= 0.0)) {
    return "ExplorationStrategyParams.min_progress_m must be finite and >= 0";
  }
  if (!(std::isfinite(min_goal_distance_m) && min_goal_distance_m >= 0.0)) {
    return "ExplorationStrategyParams.min_goal_distance_m must be finite and >= 0";
  }
  if (max_reported_candidates < 0) {
    return "ExplorationStrategyParams.max_reported_candidates must be >= 0";
  }
  if (const std::string e = information_gain.validate(); !e.empty()) {
    return "ExplorationStrategyParams.information_gain: " + e;
  }
  return {};
}

const char* toString(DecisionReason reason) {
  switch (reason) {
    case DecisionReason::kExplore:
      return "explore";
    case DecisionReason::kProbeInit:
      return "probe_init";
    case DecisionReason::kProbeEntropy:
      return "probe_entropy";
    case DecisionReason::kFinished:
      return "finished";
    case DecisionReason::kBlocked:
      return "blocked";
  }
  return "unknown";
}

ExplorationStrategy::ExplorationStrategy(ExplorationStrategyParams params) : params_(params) {
  if (const std::string error = params_.validate(); !error.empty()) {
    throw std::invalid_argument(error);
  }
}

void ExplorationStrategy::setPredictionEntropyThreshold(double threshold_nat) {
  ExplorationStrategyParams next = params_;
  next.prediction_entropy_threshold_nat = threshold_nat;
  if (const std::string error = next.validate(); !error.empty()) {
    throw std::invalid_argument("ExplorationStrategy::setPredictionEntropyThreshold: " + error);
  }
  params_ = next;
}

void ExplorationStrategy::observeClock(double now_s) {
  if (has_clock_ && now_s < last_now_s_) {  // sim reset: no deadline can be trusted
    blacklist_.clear();
    tracking_ = false;
  }
  has_clock_ = true;
  last_now_s_ = now_s;
  blacklist_.erase(std::remove_if(blacklist_.begin(), blacklist_.end(),
                                  [now_s](const BlacklistEntry& e) { return e.until_s <= now_s; }),
                   blacklist_.end());
}

bool ExplorationStrategy::isBlacklisted(CellIndex cell, double now_s) const {
  return isBlacklistedFor(cell, now_s, GoalKind::kAny, false);
}

void ExplorationStrategy::reportFailure(CellIndex goal, double now_s) {
  if (!std::isfinite(now_s)) {
    throw std::invalid_argument("ExplorationStrategy::reportFailure: now_s must be finite");
  }
  observeClock(now_s);
  const GoalKind kind = tracking_ && tracked_goal_ == goal ? tracked_kind_ : GoalKind::kAny;
  blacklist_.push_back(BlacklistEntry{goal, now_s + params_.blacklist_duration_s, kind, false,
                                      params_.blacklist_radius_m});
  if (tracking_ && tracked_goal_ == goal) tracking_ = false;
}

void ExplorationStrategy::reportProbed(CellIndex goal, double now_s) {
  if (!std::isfinite(now_s)) {
    throw std::invalid_argument("ExplorationStrategy::reportProbed: now_s must be finite");
  }
  observeClock(now_s);
  blacklist_.push_back(BlacklistEntry{goal, std::numeric_limits<double>::infinity(),
                                      GoalKind::kProbe, false, params_.probe_blacklist_radius_m});
  if (tracking_ && tracked_goal_ == goal) tracking_ = false;
}

void ExplorationStrategy::reportReached() { tracking_ = false; }

void ExplorationStrategy::reportVisited(CellIndex goal, double now_s) {
  if (!std::isfinite(now_s)) {
    throw std::invalid_argument("ExplorationStrategy::reportVisited: now_s must be finite");
  }
  observeClock(now_s);
  blacklist_.push_back(BlacklistEntry{goal, now_s + params_.blacklist_duration_s,
                                      GoalKind::kExplore, true, params_.blacklist_radius_m});
  if (tracking_ && tracked_goal_ == goal) tracking_ = false;
}

bool ExplorationStrategy::isBlacklistedFor(CellIndex cell, double now_s, GoalKind kind,
                                           bool failures_only) const {
  for (const BlacklistEntry& e : blacklist_) {
    if (e.until_s <= now_s || (failures_only && e.visited)) continue;
    if (kind != GoalKind::kAny && e.kind != GoalKind::kAny && e.kind != kind) continue;
    const double r = e.radius_m / resolution_m_;
    const double dx = cell.x - e.cell.x, dy = cell.y - e.cell.y;
    if (dx * dx + dy * dy <= r * r) return true;
  }
  return false;
}

void ExplorationStrategy::clearBlacklist() { blacklist_.clear(); }

void ExplorationStrategy::holdTimers(double held_s) {
  if (tracking_ && held_s > 0.0 && std::isfinite(held_s)) last_progress_s_ += held_s;
}

bool ExplorationStrategy::reportProgress(double distance_to_goal_m, double now_s) {
  if (!std::isfinite(now_s)) {
    throw std::invalid_argument("ExplorationStrategy::reportProgress: now_s must be finite");
  }
  observeClock(now_s);
  if (!tracking_) return false;
  if (distance_to_goal_m < best_distance_m_ - params_.min_progress_m) {
    best_distance_m_ = distance_to_goal_m;
    last_progress_s_ = now_s;
    return false;
  }
  if (now_s - last_progress_s_ >= params_.progress_timeout_s) {
    blacklist_.push_back(BlacklistEntry{tracked_goal_, now_s + params_.blacklist_duration_s,
                                        tracked_kind_, false, params_.blacklist_radius_m});
    tracking_ = false;
    return true;
  }
  return false;
}

void ExplorationStrategy::trackGoal(const ExplorationDecision& decision, double now_s) {
  if (!decision.hasGoal()) {
    tracking_ = false;
    return;
  }
  if (tracking_ && decision.goal == tracked_goal_) return;  // same goal: keep its progress timer
  tracking_ = true;
  tracked_goal_ = decision.goal;
  tracked_kind_ =
      decision.reason == DecisionReason::kExplore ? GoalKind::kExplore : GoalKind::kProbe;
  best_distance_m_ = std::numeric_limits<double>::infinity();
  last_progress_s_ = now_s;
}

ExplorationDecision ExplorationStrategy::decide(const StrategyInputs& in) {
  if (!std::isfinite(in.now_s)) {
    throw std::invalid_argument("ExplorationStrategy::decide: StrategyInputs.now_s must be finite");
  }
  if (!finitePositive(in.resolution_m)) {
    throw std::invalid_argument(
        "ExplorationStrategy::decide: StrategyInputs.resolution_m must be finite and > 0");
  }
  const GridLayer<std::uint8_t>& trav = in.traversable;
  requireGeometry(in.geometric, trav, "geometric");
  requireGeometry(in.penalty, trav, "penalty");
  requireGeometry(in.information_gain, trav, "information_gain");
  requireGeometry(in.elevation, trav, "elevation");
  requireGeometry(in.predicted_entropy, trav, "predicted_entropy");
  resolution_m_ = in.resolution_m;
  observeClock(in.now_s);

  ExplorationDecision decision;
  decision.reason = DecisionReason::kBlocked;
  if (trav.empty()) {
    decision.detail = "empty map";
    trackGoal(decision, in.now_s);
    return decision;
  }
  if (!trav.contains(in.robot)) {
    decision.detail = "robot outside the map";
    trackGoal(decision, in.now_s);
    return decision;
  }

  if (std::find(trav.data().begin(), trav.data().end(), std::uint8_t{1}) == trav.data().end()) {
    decision.detail = "no traversable cells";
    trackGoal(decision, in.now_s);
    return decision;
  }

  // One Dijkstra from the robot: traversable cells are crossed, apparent obstacles (p_geom = 0,
  // not traversable) are priced as final cells so eq. (26) needs no second search.
  GridLayer<std::uint8_t> passable(trav.origin(), trav.width(), trav.height(), kCellBlocked);
  for (std::size_t i = 0; i < trav.size(); ++i) {
    if (trav.data()[i] == 1) {
      passable.data()[i] = kCellPassable;
    } else if (!in.geometric.empty() && in.geometric.data()[i] == 0) {
      passable.data()[i] = kCellTerminal;
    }
  }
  // A robot standing inside an apparent obstacle (pushing through it) must be able to leave: the
  // apparent-obstacle cells within the clearance radius around it become passable.
  const double clearance_cells = params_.prediction_goal_clearance_m / in.resolution_m;
  const int rc = static_cast<int>(std::floor(clearance_cells + 1e-9));
  if (trav[in.robot] != 1 && !in.geometric.empty()) {
    for (int dy = -rc; dy <= rc; ++dy) {
      for (int dx = -rc; dx <= rc; ++dx) {
        const CellIndex c{in.robot.x + dx, in.robot.y + dy};
        if (dx * dx + dy * dy <= clearance_cells * clearance_cells && trav.contains(c) &&
            in.geometric[c] == 0) {
          passable[c] = kCellPassable;
        }
      }
    }
  }
  const CostField field = costToAllFrom(in.robot, passable, in.penalty, in.resolution_m);

  // I_model: given, or computed from the elevation.
  const GridLayer<float>* gain = &in.information_gain;
  if (gain->empty() && !in.elevation.empty()) {
    InformationGainParams ig = params_.information_gain;
    ig.resolution_m = in.resolution_m;
    if (!gain_field_ || gain_field_->params().resolution_m != ig.resolution_m) {
      gain_field_ = std::make_unique<InformationGainField>(ig);
    }
    gain = &gain_field_->compute(in.elevation, trav);
  }

  std::size_t skipped_blacklisted = 0;
  std::size_t skipped_explore = 0;  // of which explore goals that failed
  std::size_t visited_explore = 0;  // ... and explore goals that were visited
  bool unreachable_work = false;    // something is left to do, but not from here
  // Sorts explore goals closest first and returns the first one not blacklisted (nullptr if
  // none), counting the blacklisted ones it passes as failed or visited.
  const auto closestAllowedExploreGoal =
      [&](std::vector<GoalCandidate>& goals) -> const GoalCandidate* {
    std::stable_sort(
        goals.begin(), goals.end(),
        [](const GoalCandidate& a, const GoalCandidate& b) { return a.cost < b.cost; });
    for (const GoalCandidate& g : goals) {
      if (!g.blacklisted) return &g;
      ++skipped_blacklisted;
      if (isBlacklistedFor(g.cell, in.now_s, GoalKind::kExplore, true)) {
        ++skipped_explore;
      } else {
        ++visited_explore;
      }
    }
    return nullptr;
  };
  const auto report = [this](std::vector<GoalCandidate>& all) {
    if (all.size() > static_cast<std::size_t>(params_.max_reported_candidates)) {
      all.resize(static_cast<std::size_t>(params_.max_reported_candidates));
    }
  };

  // ---- explore: eq. (23) on Algorithm 1 clusters of reachable cells with I_model > 0 ----
  if (!gain->empty()) {
    std::vector<CellIndex> informative;
    for (std::size_t i = 0; i < trav.size(); ++i) {
      if (!(gain->data()[i] > 0.f) || trav.data()[i] != 1) continue;
      const CellIndex c = trav.cellAt(i);
      if (field.reachable(c)) {
        informative.push_back(c);
      } else {
        unreachable_work = true;
      }
    }
    if (!informative.empty()) {
      GoalClusteringParams cp;
      cp.cluster_radius_m = params_.cluster_radius_m;
      cp.min_cluster_size = params_.min_cluster_size;
      cp.resolution_m = in.resolution_m;
      std::vector<GoalCandidate> candidates;
      const double min_d = params_.min_goal_distance_m / in.resolution_m;
      for (const GoalCluster& cluster : clusterGoals(informative, cp)) {
        const double rdx = cluster.representative.x - in.robot.x;
        const double rdy = cluster.representative.y - in.robot.y;
        if (rdx * rdx + rdy * rdy < min_d * min_d) continue;  // already there
        GoalCandidate g;
        g.cell = cluster.representative;
        g.cost = field.costTo(g.cell);
        g.value = (*gain)[g.cell];
        g.blacklisted = isBlacklistedFor(g.cell, in.now_s, GoalKind::kExplore, false);
        candidates.push_back(g);
      }
      if (const GoalCandidate* g = closestAllowedExploreGoal(candidates)) {
        decision.reason = DecisionReason::kExplore;
        decision.goal = g->cell;
        decision.path = field.pathTo(g->cell);
        decision.cost = g->cost;
        decision.value = g->value;
        decision.detail = "closest of " + std::to_string(candidates.size()) + " goal clusters";
      }
      if (decision.hasGoal()) {
        report(candidates);
        decision.candidates = std::move(candidates);
        trackGoal(decision, in.now_s);
        return decision;
      }
    }
  }

  // ---- predictor goals: eq. (24)-(26) on apparent obstacles (p_geom = 0) ----
  std::vector<GoalCandidate> candidates;
  std::size_t unresolved = 0;  // apparent obstacles eq. (25)/(26) still asks about
  if (!in.geometric.empty()) {
    const bool learned = in.predictor_learned;
    // Cheapest reachable cell of the clearance disc around c (+inf if none): once the disc is
    // cleared (it is 4-connected), c is reachable exactly when this is finite.
    const auto approachCost = [&](CellIndex c) {
      double best = field.costTo(c);
      for (int dy = -rc; dy <= rc; ++dy) {
        for (int dx = -rc; dx <= rc; ++dx) {
          if (dx * dx + dy * dy > clearance_cells * clearance_cells) continue;
          best = std::min(best, field.costTo({c.x + dx, c.y + dy}));
        }
      }
      return best;
    };
    // eq. (25)'s value of a probe at c: its own I_predict h, or the mean over the apparent
    // obstacles under the plate (probe_footprint_radius_m).
    const double footprint = params_.probe_footprint_radius_m / in.resolution_m + 1e-9;
    const int rf = static_cast<int>(std::floor(footprint));
    const auto footprintEntropy = [&](CellIndex c, float h) {
      if (rf == 0) return static_cast<double>(h);
      double sum = 0.0;
      int count = 0;
      for (int dy = -rf; dy <= rf; ++dy) {
        for (int dx = -rf; dx <= rf; ++dx) {
          const CellIndex n{c.x + dx, c.y + dy};
          if (dx * dx + dy * dy > footprint * footprint || !in.geometric.contains(n) ||
              in.geometric[n] != kGeomObstacle) {
            continue;
          }
          const float e = in.predicted_entropy[n];
          if (std::isfinite(e)) {
            sum += e;
            ++count;
          }
        }
      }
      return sum / count;  // count >= 1: c itself
    };
    for (std::size_t i = 0; i < trav.size(); ++i) {
      if (in.geometric.data()[i] != 0) continue;
      const CellIndex c = trav.cellAt(i);
      GoalCandidate g;
      g.cell = c;
      if (learned) {
        if (in.predicted_entropy.empty()) continue;
        // (Cells predicted traversable stay candidates: eq. (25) ranks every p_geom = 0 cell.)
        const float h = in.predicted_entropy.data()[i];
        if (!(h > params_.prediction_entropy_threshold_nat)) continue;  // eq. (25) + I_thr
        ++unresolved;
        g.value = footprintEntropy(c, h);
        g.cost = approachCost(c);
      } else {
        // eq. (26) asks for potentially untraversable cells: skip those already known passable.
        if (trav.data()[i] == 1) continue;
        ++unresolved;
        // Priced like eq. (25)'s goals: through the cleared disc of Sec. 4.5, so an obstacle
        // behind a margin the planner keeps free around obstacles is still approachable.
        g.cost = approachCost(c);
        if (!std::isfinite(g.cost)) {
          unreachable_work = true;  // interior or unreachable obstacle cells
          continue;
        }
      }
      if (!std::isfinite(g.cost)) {
        unreachable_work = true;
        continue;
      }
      g.blacklisted = isBlacklistedFor(c, in.now_s, GoalKind::kProbe, false);
      candidates.push_back(g);
    }
    if (learned) {  // highest I_predict first; ties: cheaper, then row-major
      std::stable_sort(candidates.begin(), candidates.end(),
                       [](const GoalCandidate& a, const GoalCandidate& b) {
                         return a.value > b.value || (a.value == b.value && a.cost < b.cost);
                       });
      // Within the tolerance of the highest I_predict a goal may take: cheapest first.
      const auto top = std::find_if(candidates.begin(), candidates.end(),
                                    [](const GoalCandidate& g) { return !g.blacklisted; });
      if (top != candidates.end()) {
        const double floor = top->value - params_.probe_entropy_tolerance_nat;
        const auto band_end = std::find_if(
            top, candidates.end(), [floor](const GoalCandidate& g) { return g.value < floor; });
        std::stable_sort(
            candidates.begin(), band_end,
            [](const GoalCandidate& a, const GoalCandidate& b) { return a.cost < b.cost; });
      }
    } else {
      std::stable_sort(
          candidates.begin(), candidates.end(),
          [](const GoalCandidate& a, const GoalCandidate& b) { return a.cost < b.cost; });
    }
    for (const GoalCandidate& g : candidates) {
      if (g.blacklisted) {
        ++skipped_blacklisted;
        continue;
      }
      // Section 4.5: clear the goal's vicinity as traversable and plan into it.
      const auto cleared = [&](CellIndex c) {
        const double dx = c.x - g.cell.x, dy = c.y - g.cell.y;
        return dx * dx + dy * dy <= clearance_cells * clearance_cells;
      };
      const auto canEnter = [&](CellIndex c) {
        return passable.contains(c) &&
               (passable[c] == kCellPassable || cleared(c) || c == in.robot);
      };
      const auto penalty = [&](CellIndex c) {
        return in.penalty.empty() ? 0.0 : static_cast<double>(in.penalty[c]);
      };
      const PlanResult plan = planPath(in.robot, g.cell, in.resolution_m, canEnter, penalty,
                                       SearchWindow{trav.origin(), trav.width(), trav.height()});
      if (plan.status != PlanStatus::kOk) {  // cannot happen after approachCost; be safe
        unreachable_work = true;
        continue;
      }
      decision.reason = learned ? DecisionReason::kProbeEntropy : DecisionReason::kProbeInit;
      decision.goal = g.cell;
      decision.path = plan.cells;
      decision.cost = plan.cost;
      decision.value = g.value;
      for (int dy = -rc; dy <= rc; ++dy) {
        for (int dx = -rc; dx <= rc; ++dx) {
          const CellIndex c{g.cell.x + dx, g.cell.y + dy};
          if (trav.contains(c) && cleared(c) && trav[c] != 1) decision.cleared.push_back(c);
        }
      }
      decision.detail = learned ? "most informative apparent obstacle (eq. 25)"
                                : "closest apparent obstacle (eq. 26)";
      break;
    }
  }
  // ---- passages: an apparent obstacle learned passable that borders unknown space ----
  // Where Algorithm 2 would finish, a curtain the GP surely predicts passable (p-hat = 1, eq. 4)
  // may still close off unexplored space: the camera cannot see through it, so no ground cell
  // carries I_model > 0 towards it, and it is never probed, since its entropy is below I_thr.
  // The closest of its cells with an unobserved cell within passage_reach_m is then an
  // exploration goal: walking there pushes through it (the push-through reflex), and the space
  // beyond comes into view.
  if (!decision.hasGoal() && in.predictor_learned && params_.explore_through_passable_obstacles &&
      !in.geometric.empty()) {
    // Within reach rather than adjacent: the camera may have seen a strip of floor behind the
    // cloth (under its hem, past its edge), too small to be ground, with the unknown beyond it.
    const double reach = params_.passage_reach_m / in.resolution_m;
    const int rr = static_cast<int>(std::floor(reach + 1e-9));
    const double min_unknown_cells =
        std::ceil(params_.passage_min_unknown_m2 / (in.resolution_m * in.resolution_m) - 1e-9);
    const GridLayer<std::uint8_t> wide_unknown =
        largeRegions(in.geometric, kGeomUnknown,
                     static_cast<int>(std::clamp(min_unknown_cells, 1.0, 1e9)), true);
    const auto bordersUnknown = [&](CellIndex c) {
      for (int dy = -rr; dy <= rr; ++dy) {
        for (int dx = -rr; dx <= rr; ++dx) {
          if (dx * dx + dy * dy > reach * reach) continue;
          const CellIndex n{c.x + dx, c.y + dy};
          if (!in.geometric.contains(n) || wide_unknown[n] != 0) return true;
        }
      }
      return false;
    };
    const double min_d = params_.min_goal_distance_m / in.resolution_m;
    std::vector<GoalCandidate> passages;
    for (std::size_t i = 0; i < trav.size(); ++i) {
      if (in.geometric.data()[i] != kGeomObstacle || trav.data()[i] != 1) continue;
      const CellIndex c = trav.cellAt(i);
      const double dx = c.x - in.robot.x, dy = c.y - in.robot.y;
      if (dx * dx + dy * dy < min_d * min_d || !bordersUnknown(c) || !field.reachable(c)) continue;
      GoalCandidate g;
      g.cell = c;
      g.cost = field.costTo(c);
      g.blacklisted = isBlacklistedFor(c, in.now_s, GoalKind::kExplore, false);
      passages.push_back(g);
    }
    if (const GoalCandidate* g = closestAllowedExploreGoal(passages)) {
      decision.reason = DecisionReason::kExplore;
      decision.passage = true;
      decision.goal = g->cell;
      decision.path = field.pathTo(g->cell);
      decision.cost = g->cost;
      decision.value = 0.0;
      decision.detail = "closest of " + std::to_string(passages.size()) +
                        " apparent obstacle cells learned passable beside unexplored space";
      candidates = std::move(passages);
    }
  }
  decision.blacklisted_goals = skipped_blacklisted;
  if (!decision.hasGoal()) {
    decision.unresolved_obstacles = unresolved;
    decision.unreachable_work = unreachable_work;
    const std::string left = unresolved == 0
                                 ? std::string()
                                 : "; " + std::to_string(unresolved) +
                                       " apparent obstacle cells above I_thr could not be probed";
    if (skipped_blacklisted > 0 && skipped_explore == 0 && in.predictor_learned) {
      // eq. (25) over the cells that can still be probed: every apparent obstacle above I_thr
      // was tried (unreachable, or probed without its entropy falling) and every explore goal
      // left was visited, so Algorithm 2 ends by the I_thr rule. Retrying them after the
      // blacklist expires would repeat the same attempts.
      decision.reason = DecisionReason::kFinished;
      decision.detail = "I_predict <= I_thr at every apparent obstacle left to probe (" +
                        std::to_string(skipped_blacklisted - visited_explore) +
                        " above it were tried: unreachable or unchanged by probing; " +
                        std::to_string(visited_explore) + " explore goals visited)" + left;
    } else if (skipped_blacklisted > 0) {
      decision.reason = DecisionReason::kBlocked;
      decision.detail = "all " + std::to_string(skipped_blacklisted) + " goals blacklisted";
    } else if (unreachable_work) {
      // Algorithm 2 finishes: cells that cannot be reached are no goals (the paper's escape
      // mission ends when nothing reachable is left to explore or probe).
      decision.reason = DecisionReason::kFinished;
      decision.detail =
          "nothing reachable left to explore or probe (some work is unreachable)" + left;
    } else {
      decision.reason = DecisionReason::kFinished;
      decision.detail = "nothing left to explore or probe";
    }
  }
  report(candidates);
  decision.candidates = std::move(candidates);
  trackGoal(decision, in.now_s);
  return decision;
}

}  // namespace haptic_exploration
