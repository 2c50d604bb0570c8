#pragma once
// Optimal 8-connected grid A* for the path cost of eq. (20)-(21).
//
// The search runs on a bounded rectangular window of cells (SearchWindow). Inside the window all
// per-cell state lives in flat arrays indexed by the cell offset (no hash maps, no per-node
// allocation); a GridAStar object keeps those arrays between calls, so repeated planning only
// allocates when the window grows. The functors are asked once per window cell, in one sequential
// sweep before the search.
//
// The overload without a window handles arbitrary CellIndex coordinates on an unbounded grid by
// iterative window growth: it searches a window around start and goal, and accepts the result
// only when it is provably globally optimal (its cost does not exceed a lower bound of every path
// that leaves the window); otherwise, and when no path exists inside but a passable cell just
// outside was touched, it doubles the margin. The growth stops at AStarLimits::max_window_cells,
// so the search never hangs on an unbounded passable grid: at the cap it answers kNoPath (no path
// inside the largest window) or returns the cheapest path inside that window (optimal among
// paths that stay inside it).

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "haptic_exploration/map/cell_index.hpp"
#include "haptic_exploration/map/grid_layer.hpp"
#include "haptic_exploration/planning/bucket_queue.hpp"

namespace haptic_exploration {

enum class PlanStatus { kOk, kStartBlocked, kGoalBlocked, kNoPath };

/// Human-readable status name for logs ("ok", "start_blocked", "goal_blocked", "no_path").
const char* toString(PlanStatus status);

struct PlanResult {
  PlanStatus status = PlanStatus::kNoPath;
  std::vector<CellIndex> cells;  ///< start to goal inclusive (empty unless kOk)
  double cost = 0.0;             ///< sum of eq. (20) edge costs [m + penalty units]
  std::size_t expansions = 0;    ///< nodes closed, summed over all windows searched
};

/// Rectangular set of cells [origin.x, origin.x + width) x [origin.y, origin.y + height).
struct SearchWindow {
  CellIndex origin{};
  int width = 0;
  int height = 0;

  bool contains(CellIndex c) const {
    return c.x >= origin.x && c.y >= origin.y && c.x - origin.x < width && c.y - origin.y < height;
  }
  std::int64_t cellCount() const {
    return static_cast<std::int64_t>(width) * static_cast<std::int64_t>(height);
  }
};

/// The window covered by a dense layer, e.g. to bound a search to the map's extent.
template <class T>
SearchWindow windowOf(const GridLayer<T>& layer) {
  return SearchWindow{layer.origin(), layer.width(), layer.height()};
}

/// Bounds of the unbounded-grid overload.
struct AStarLimits {
  /// Margin [cells] around the bounding box of start and goal for the first window.
  int initial_margin_cells = 32;
  /// Largest window the growth may reach [cells]; 2048^2 = about 100 m x 100 m at 5 cm cells
  /// (~70 MB of search state).
  std::int64_t max_window_cells = std::int64_t{2048} * 2048;

  /// Empty when valid, else a message naming the bad field.
  std::string validate() const {
    if (initial_margin_cells < 1) return "AStarLimits.initial_margin_cells must be >= 1";
    if (max_window_cells < 1) return "AStarLimits.max_window_cells must be >= 1";
    return {};
  }
};

/// Octile distance [cells]: the exact 8-connected free-space distance, the admissible and
/// consistent A* heuristic for eq. (20) with penalties >= 0.
inline double octileDistanceCells(CellIndex a, CellIndex b) {
  const double dx = std::abs(static_cast<double>(a.x) - b.x);
  const double dy = std::abs(static_cast<double>(a.y) - b.y);
  return std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy);
}

/// Reusable A* workspace. Not thread-safe; use one per thread.
class GridAStar {
 public:
  /// Search restricted to `window` (cells outside are never entered; they still count as side
  /// cells of diagonal steps through the passable functor, so the result equals the unbounded
  /// search restricted to paths whose cells lie in the window).
  /// Start (goal) outside the window or not passable -> kStartBlocked (kGoalBlocked); start is
  /// checked first. start == goal (passable) -> kOk with one cell and cost 0.
  /// @param resolution_m cell size d_nu [m], > 0.
  /// @param passable bool(CellIndex): whether a cell may be entered.
  /// @param penalty double(CellIndex): c_d of eq. (20) for entering a cell, >= 0; +inf acts as
  ///        blocked (also as a side cell of a diagonal step).
  /// @throw std::invalid_argument if resolution_m is not finite and > 0, the window is larger
  ///        than 65534 cells on a side, or penalty returns NaN or a negative value.
  template <class Passable, class Penalty>
  PlanResult plan(CellIndex start, CellIndex goal, double resolution_m, Passable&& passable,
                  Penalty&& penalty, const SearchWindow& window);

  /// Unbounded grid: iterative window growth (see the file comment).
  /// @throw std::invalid_argument as the windowed overload, or for invalid limits.
  template <class Passable, class Penalty>
  PlanResult plan(CellIndex start, CellIndex goal, double resolution_m, Passable&& passable,
                  Penalty&& penalty, const AStarLimits& limits = {});

 private:
  static constexpr std::uint8_t kClosed = 0x80;  // bit 7 of dir_: expanded; bits 0-2: parent step

  template <class Passable, class Penalty>
  PlanResult search(CellIndex start, CellIndex goal, double resolution_m, Passable& passable,
                    Penalty& penalty, const SearchWindow& window, bool& touched_outside);

  struct Cell {
    double g;      // best path cost found so far
    double enter;  // penalty of entering; +inf blocked; -1 passable but outside the window
  };
  std::vector<Cell> cells_;           // one record per padded cell (4 to a cache line)
  std::vector<std::uint8_t> dir_;     // parent step code | kClosed
  BucketQueue<std::uint32_t> heap_;  // local x | local y << 16 (window sides <= 65534)
};

/// The contract: A* on an unbounded grid with the default AStarLimits, using a
/// thread-local GridAStar workspace. See GridAStar::plan for statuses and throws.
template <class Passable, class Penalty>
PlanResult planPath(CellIndex start, CellIndex goal, double resolution_m, Passable&& passable,
                    Penalty&& penalty);

/// Bounded variant: search only inside `window` (e.g. the extent of a GridLayer).
template <class Passable, class Penalty>
PlanResult planPath(CellIndex start, CellIndex goal, double resolution_m, Passable&& passable,
                    Penalty&& penalty, const SearchWindow& window);

// ---- implementation ---------------------------------------------------------------------------

namespace detail {

inline void checkResolution(double resolution_m) {
  if (!(std::isfinite(resolution_m) && resolution_m > 0.0)) {
    throw std::invalid_argument("planPath: resolution_m must be finite and > 0, got " +
                                std::to_string(resolution_m));
  }
}

inline GridAStar& threadLocalAStar() {
  thread_local GridAStar workspace;
  return workspace;
}

// Lower bound [cells] of octile(start, x) + octile(x, goal) over the ring of cells just outside
// `w`: every path that leaves the window visits one of them.
inline double ringLowerBoundCells(CellIndex s, CellIndex t, const SearchWindow& w) {
  double best = std::numeric_limits<double>::infinity();
  const int x0 = w.origin.x - 1, x1 = w.origin.x + w.width;
  const int y0 = w.origin.y - 1, y1 = w.origin.y + w.height;
  for (int x = x0; x <= x1; ++x) {
    best = std::min(best, octileDistanceCells(s, {x, y0}) + octileDistanceCells({x, y0}, t));
    best = std::min(best, octileDistanceCells(s, {x, y1}) + octileDistanceCells({x, y1}, t));
  }
  for (int y = y0; y <= y1; ++y) {
    best = std::min(best, octileDistanceCells(s, {x0, y}) + octileDistanceCells({x0, y}, t));
    best = std::min(best, octileDistanceCells(s, {x1, y}) + octileDistanceCells({x1, y}, t));
  }
  return best;
}

}  // namespace detail

template <class Passable, class Penalty>
PlanResult GridAStar::plan(CellIndex start, CellIndex goal, double resolution_m,
                           Passable&& passable, Penalty&& penalty, const SearchWindow& window) {
  detail::checkResolution(resolution_m);
  if (window.width < 0 || window.height < 0 || window.width > 65534 || window.height > 65534) {
    throw std::invalid_argument("GridAStar::plan: window sides must be in [0, 65534], got " +
                                std::to_string(window.width) + " x " +
                                std::to_string(window.height));
  }
  bool touched_outside = false;
  return search(start, goal, resolution_m, passable, penalty, window, touched_outside);
}

template <class Passable, class Penalty>
PlanResult GridAStar::plan(CellIndex start, CellIndex goal, double resolution_m,
                           Passable&& passable, Penalty&& penalty, const AStarLimits& limits) {
  detail::checkResolution(resolution_m);
  if (const std::string error = limits.validate(); !error.empty()) {
    throw std::invalid_argument(error);
  }
  // Blocked endpoints are answered without any window.
  if (!passable(start)) return PlanResult{PlanStatus::kStartBlocked, {}, 0.0, 0};
  if (!passable(goal)) return PlanResult{PlanStatus::kGoalBlocked, {}, 0.0, 0};

  const std::int64_t span_x = std::abs(static_cast<std::int64_t>(goal.x) - start.x);
  const std::int64_t span_y = std::abs(static_cast<std::int64_t>(goal.y) - start.y);
  const auto fits = [&](std::int64_t m) {
    const std::int64_t w = span_x + 1 + 2 * m;
    const std::int64_t h = span_y + 1 + 2 * m;
    return w <= 65534 && h <= 65534 && w * h <= limits.max_window_cells;
  };
  if (!fits(0)) {
    return PlanResult{};  // start and goal too far apart for the cap: kNoPath
  }
  std::int64_t margin = limits.initial_margin_cells + std::max(span_x, span_y) / 4;
  std::size_t expansions = 0;
  for (;;) {
    bool at_cap = false;
    if (!fits(margin)) {
      // Largest margin under the cap (binary search); this is the last window.
      std::int64_t lo = 0, hi = margin;
      while (hi - lo > 1) {
        const std::int64_t mid = (lo + hi) / 2;
        (fits(mid) ? lo : hi) = mid;
      }
      margin = lo;
      at_cap = true;
    }
    const auto clampInt = [](std::int64_t v) {
      return static_cast<int>(std::clamp<std::int64_t>(
          v, std::numeric_limits<int>::min() / 2, std::numeric_limits<int>::max() / 2));
    };
    const SearchWindow window{{clampInt(std::min<std::int64_t>(start.x, goal.x) - margin),
                               clampInt(std::min<std::int64_t>(start.y, goal.y) - margin)},
                              static_cast<int>(span_x + 1 + 2 * margin),
                              static_cast<int>(span_y + 1 + 2 * margin)};
    bool touched_outside = false;
    PlanResult result = search(start, goal, resolution_m, passable, penalty, window,
                               touched_outside);
    expansions += result.expansions;
    result.expansions = expansions;
    if (result.status == PlanStatus::kOk) {
      const double bound = resolution_m * detail::ringLowerBoundCells(start, goal, window);
      if (!touched_outside || result.cost <= bound || at_cap) return result;
    } else if (!touched_outside || at_cap) {
      return result;  // kNoPath: the reachable set is enclosed, or the cap is reached
    }
    margin *= 2;
  }
}

template <class Passable, class Penalty>
PlanResult GridAStar::search(CellIndex start, CellIndex goal, double resolution_m,
                             Passable& passable, Penalty& penalty, const SearchWindow& window,
                             bool& touched_outside) {
  PlanResult result;
  touched_outside = false;
  if (!window.contains(start) || !passable(start)) {
    result.status = PlanStatus::kStartBlocked;
    return result;
  }
  if (!window.contains(goal) || !passable(goal)) {
    result.status = PlanStatus::kGoalBlocked;
    return result;
  }
  if (start == goal) {
    result.status = PlanStatus::kOk;
    result.cells.push_back(start);
    return result;
  }

  // Padded layout: one ring of cells just outside the window removes all bounds checks. The
  // entry cost of every cell is asked of the functors once, up front, in one sequential sweep
  // (the search touches nearly all of them anyway when penalties weaken the heuristic, and the
  // hot loop then reads one array instead of calling two functors).
  const int w = window.width;
  const int h = window.height;
  const std::size_t wp = static_cast<std::size_t>(w) + 2;
  const std::size_t n = wp * (static_cast<std::size_t>(h) + 2);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const int ox = window.origin.x;
  const int oy = window.origin.y;
  dir_.assign(n, 0);
  cells_.resize(n);
  double least_penalty = kInf;  // over the window's passable cells: every step pays at least this
  double most_penalty = 0.0;    // ... and at most this (bounds the queue's key span)
  for (int ly = -1; ly <= h; ++ly) {
    Cell* row = cells_.data() + (static_cast<std::size_t>(ly) + 1) * wp;
    const bool ring_row = ly < 0 || ly >= h;
    for (int lx = -1; lx <= w; ++lx) {
      const CellIndex c{ox + lx, oy + ly};
      double e = kInf;
      if (passable(c)) {
        if (ring_row || lx < 0 || lx >= w) {
          e = -1.0;  // passable, but outside the window: never entered
        } else {
          e = penalty(c);
          if (!(e >= 0.0)) {
            throw std::invalid_argument("planPath: penalty must be >= 0 and not NaN, got " +
                                        std::to_string(e) + " at cell (" + std::to_string(c.x) +
                                        ", " + std::to_string(c.y) + ")");
          }
          least_penalty = std::min(least_penalty, e);
          if (e != kInf) most_penalty = std::max(most_penalty, e);  // +inf: blocked
        }
      }
      row[lx + 1] = Cell{kInf, e};
    }
  }

  const auto index = [wp](int lx, int ly) {
    return (static_cast<std::size_t>(ly) + 1) * wp + static_cast<std::size_t>(lx) + 1;
  };
  const double diag = std::sqrt(2.0) * resolution_m;
  const double diag_extra = (std::sqrt(2.0) - 1.0) * resolution_m;
  const int gx = goal.x - ox;
  const int gy = goal.y - oy;
  // Octile distance plus the least entry penalty times the fewest steps (the Chebyshev
  // distance): still admissible and consistent (one step changes the step count by at most one
  // and pays at least least_penalty), and tighter when, as in clutter, no cell is free of the
  // obstacle-distance penalty.
  const double step_penalty = std::isfinite(least_penalty) ? least_penalty : 0.0;
  const double straight = resolution_m + step_penalty;
  // A push after popping f(a) has f(b) <= f(a) + c(a, b) + (h(a) - h(b)): at most the dearest
  // edge plus the largest heuristic step.
  heap_.reset(diag + most_penalty + straight + diag_extra);
  const auto heuristic = [&](int lx, int ly) {
    const int dx = std::abs(lx - gx);
    const int dy = std::abs(ly - gy);
    return straight * std::max(dx, dy) + diag_extra * std::min(dx, dy);
  };

  // Direction codes: 0 E, 1 W, 2 N(+y), 3 S(-y), 4 NE, 5 NW, 6 SE, 7 SW.
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, -1, 1, -1};
  static constexpr int kDy[8] = {0, 0, 1, -1, 1, 1, -1, -1};
  const std::ptrdiff_t sw = static_cast<std::ptrdiff_t>(wp);
  const std::ptrdiff_t step[8] = {1, -1, sw, -sw, sw + 1, sw - 1, -sw + 1, -sw - 1};

  const int sx = start.x - ox;
  const int sy = start.y - oy;
  const std::size_t sp = index(sx, sy);
  const std::size_t gp = index(gx, gy);
  cells_[sp].g = 0.0;
  heap_.push(heuristic(sx, sy),
             static_cast<std::uint32_t>(sx) | (static_cast<std::uint32_t>(sy) << 16));
  Cell* const cell = cells_.data();
  std::uint8_t* const dir = dir_.data();
  bool found = false;
  while (!heap_.empty()) {
    const std::uint32_t xy = heap_.pop();
    const int lx = static_cast<int>(xy & 0xFFFFu);
    const int ly = static_cast<int>(xy >> 16);
    const std::size_t p = index(lx, ly);
    // With a consistent heuristic a cell's best entry pops first; later duplicates are stale.
    if (dir[p] & kClosed) continue;
    dir[p] |= kClosed;
    ++result.expansions;
    if (p == gp) {
      found = true;
      break;
    }
    const double g = cell[p].g;
    // Passable neighbours as a bit mask, branch-free; a diagonal needs both side cells
    // (no corner cutting). Bits: 0 E, 1 W, 2 N, 3 S, 4 NE, 5 NW, 6 SE, 7 SW.
    unsigned m = 0;
    for (int d = 0; d < 8; ++d) {
      m |= static_cast<unsigned>(cell[p + static_cast<std::size_t>(step[d])].enter != kInf) << d;
    }
    const unsigned e_ = m & 1u, w_ = (m >> 1) & 1u, n_ = (m >> 2) & 1u, s_ = (m >> 3) & 1u;
    unsigned open = (m & 0x0Fu) | ((e_ & n_) << 4) | ((w_ & n_) << 5) | ((e_ & s_) << 6) |
                    ((w_ & s_) << 7);
    open &= m;
    while (open != 0) {
      const int d = __builtin_ctz(open);
      open &= open - 1;
      const std::size_t q = p + static_cast<std::size_t>(step[d]);
      const double e = cell[q].enter;
      if (e < 0.0) {
        touched_outside = true;
        continue;
      }
      // No closed-set test: a closed cell already has its optimal cost, so ng < g fails (up to
      // rounding, in which case the cell is simply reopened).
      const double ng = g + (d < 4 ? resolution_m : diag) + e;
      if (ng < cell[q].g) {
        cell[q].g = ng;
        dir[q] = static_cast<std::uint8_t>(d);
        const int nx = lx + kDx[d];
        const int ny = ly + kDy[d];
        heap_.push(ng + heuristic(nx, ny),
                   static_cast<std::uint32_t>(nx) | (static_cast<std::uint32_t>(ny) << 16));
      }
    }
  }
  if (!found) {
    result.status = PlanStatus::kNoPath;
    return result;
  }
  result.status = PlanStatus::kOk;
  result.cost = cells_[gp].g;
  int cx = gx;
  int cy = gy;
  for (;;) {
    result.cells.push_back(CellIndex{ox + cx, oy + cy});
    if (cx == sx && cy == sy) break;
    const int d = dir_[index(cx, cy)] & 7;
    cx -= kDx[d];
    cy -= kDy[d];
    assert(result.cells.size() <= n);
  }
  std::reverse(result.cells.begin(), result.cells.end());
  return result;
}

template <class Passable, class Penalty>
PlanResult planPath(CellIndex start, CellIndex goal, double resolution_m, Passable&& passable,
                    Penalty&& penalty) {
  return detail::threadLocalAStar().plan(start, goal, resolution_m,
                                         std::forward<Passable>(passable),
                                         std::forward<Penalty>(penalty), AStarLimits{});
}

template <class Passable, class Penalty>
PlanResult planPath(CellIndex start, CellIndex goal, double resolution_m, Passable&& passable,
                    Penalty&& penalty, const SearchWindow& window) {
  return detail::threadLocalAStar().plan(start, goal, resolution_m,
                                         std::forward<Passable>(passable),
                                         std::forward<Penalty>(penalty), window);
}

}  // namespace haptic_exploration
