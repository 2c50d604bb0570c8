#pragma once
// Optimal 8-connected grid A* for the path cost of eq. (20)-(21).
//
// The search runs on a bounded rectangular window of cells (SearchWindow). Inside the window all
// per-cell state lives in one flat array indexed by the cell offset (no hash maps, no per-node
// allocation); a GridAStar object keeps that array between calls, so repeated planning only
// allocates when the window grows. The functors are asked lazily: the cells are evaluated
// (passable, then the penalty of the passable ones) in tiles of 32 x 4, the first time an expanded
// cell's neighbourhood reaches into a tile, and a generation stamp per tile tells evaluated tiles
// from those of an earlier search, so nothing is cleared between searches. A query therefore
// costs what it touches (plus a rim of at most one tile), not the size of its window.
//
// The search pops cells in bucket order (BucketQueue: buckets in key order; within a bucket in
// push order on large windows, last pushed first on small ones) and stays exact by re-expanding
// a cell that improves after its expansion and by emptying the goal's bucket of the entries that
// could still lower the goal's cost before it stops; see the loop for the details that make it
// fast (branch-free relaxation, prefetching the cell a few pops ahead, the parent move in the
// cell's record).
// The heuristic is the plain octile distance: a tighter one (least penalty times the step count)
// would need the least penalty of the whole window, i.e. a sweep of it.
//
// The overload without a window handles any CellIndex coordinates (but the int range's two
// extreme values, which leave no room for a padding ring) on an unbounded grid by
// iterative window growth: it searches a window around start and goal, and accepts the result
// only when it is provably globally optimal (its cost does not exceed a lower bound of every path
// that leaves the window); otherwise, and when no path exists inside but a passable cell just
// outside was touched, it widens the margin (two to four times, see the loop). The growth stops at
// AStarLimits::max_window_cells, so the search never hangs on an unbounded passable grid: at the
// cap it answers kNoPath (no path inside the largest window) or returns the cheapest path inside
// that window (optimal among paths that stay inside it). Each window is searched lazily too, so a
// growth costs the cells the larger search touches, not the larger window.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "haptic_exploration/common/cell_index.hpp"
#include "haptic_exploration/common/grid_layer.hpp"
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
  ///        than 65534 cells on a side or touches the ends of the int range (its padding ring
  ///        needs one more cell), or penalty returns NaN or a negative value for a cell the
  ///        search evaluates (the functors are asked only about cells next to expanded ones).
  template <class Passable, class Penalty>
  PlanResult plan(CellIndex start, CellIndex goal, double resolution_m, Passable&& passable,
                  Penalty&& penalty, const SearchWindow& window);

  /// Unbounded grid: iterative window growth (see the file comment).
  /// @throw std::invalid_argument as the windowed overload, for invalid limits, or for a start or
  ///        goal coordinate at the very end of the int range (INT_MIN or INT_MAX).
  template <class Passable, class Penalty>
  PlanResult plan(CellIndex start, CellIndex goal, double resolution_m, Passable&& passable,
                  Penalty&& penalty, const AStarLimits& limits = {});

 private:
  template <class Passable, class Penalty>
  PlanResult search(CellIndex start, CellIndex goal, double resolution_m, Passable& passable,
                    Penalty& penalty, const SearchWindow& window, bool& touched_outside);

  // The window with one ring of cells around it, row-major: cell (lx, ly) of the window is at
  // (ly + 1) * wp + lx + 1.
  struct Padded {
    explicit Padded(const SearchWindow& window)
        : w(window.width),
          h(window.height),
          ox(window.origin.x),
          oy(window.origin.y),
          wp(static_cast<std::size_t>(window.width) + 2),
          n(wp * (static_cast<std::size_t>(window.height) + 2)) {}
    int w, h, ox, oy;
    std::size_t wp, n;
  };

  // Cell flags, written when the cell is evaluated; bits 5-7 hold the move that last improved
  // the cell (its parent; a walk back by costs alone fails once g + resolution_m == g in double).
  static constexpr std::uint8_t kPassable = 1;  // may be a side cell of a diagonal step
  static constexpr std::uint8_t kOutside = 2;   // passable, in the ring outside the window
  static constexpr std::uint8_t kBorder = 4;    // inside the window, on its first or last row/col
  static constexpr std::uint8_t kExpanded = 8;  // expanded, and not improved since
  static constexpr int kParentShift = 5;

  // Cells are evaluated a tile at a time, the first time the search reaches next to the tile:
  // the functors are then asked in a short sequential sweep, and an expansion checks the stamps
  // of the (at most four) tiles its neighbourhood spans instead of one stamp per neighbour.
  // 32 x 4 on large windows: the sweep of a tile reads 32 cells in a row (which streams better
  // than 8 x 8, measured 5-10 % faster on the 1000 x 1000 benchmark grid) and a rim of 4 rows
  // beyond what is searched. 8 x 4 on windows of up to kSmallWindowCells cells, where a query
  // expands a few hundred cells and the rim of wide tiles would be most of what it evaluates.
  // Small windows also pop each bucket last in, first out: where keys tie (open floor, where
  // the octile heuristic is exact, gives a whole parallelogram of cells one key) the cell
  // pushed last is the one nearest the goal, so the search runs ahead to the goal instead of
  // expanding the tie breadth first. On the MovingAI maps that is 7,677 expansions instead of
  // 23,375 for the 160 queries of the 49 x 49 `arena` and 2,453 instead of 3,665 on the
  // 256 x 256 `Berlin_1_256`; on large windows, whose state does not fit in the cache, push
  // order keeps the prefetch a few pops ahead right (last in, first out ran 4-8 % slower on
  // the 1000 x 1000 benchmark grid and the 512 x 512 maze, with the same expansions).
  static constexpr int kWideTileShiftX = 5;
  static constexpr int kNarrowTileShiftX = 3;
  static constexpr int kTileShiftY = 2;
  static constexpr int kTileH = 1 << kTileShiftY;
  static constexpr std::int64_t kSmallWindowCells = std::int64_t{1} << 16;
  int tile_shift_x_ = kWideTileShiftX;  // of the current search
  template <class Passable, class Penalty>
  void evaluateTile(std::size_t tile, const Padded& pad, Passable& passable, Penalty& penalty);

  struct Cell {
    double g;      // best path cost found so far
    double enter;  // penalty of entering; +inf if the cell cannot be entered
  };
  std::vector<Cell> cells_;                // one record per padded cell (4 to a cache line)
  std::vector<std::uint8_t> flags_;        // flags and parent move per padded cell
  std::vector<std::uint32_t> tile_stamp_;  // generation_ of the search that evaluated the tile
  std::uint32_t generation_ = 0;           // stamp of the current search
  std::size_t tiles_per_row_ = 0;
  // A queue entry is the cell's local x | local y << 16 (window sides <= 65534), nothing else: an
  // entry is stale once its cell is kExpanded, which a pop reads with the flags it needs anyway.
  // The first of a cell's entries to pop expands it with its current g (in a push-order bucket
  // that may be an older entry than the one its g was pushed with; the later ones are then
  // stale). 4 bytes an entry instead of 16 (the cost at push beside the coordinates): the
  // buckets' inline slots take 32 KB, and the searches ran 2-10 % faster on the MovingAI maps.
  using Queued = std::uint32_t;
  BucketQueue<Queued> queue_;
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

// The search pads its window with one ring of cells, whose coordinates must be ints too.
inline bool leavesRoomForTheRing(int origin, int side) {
  return static_cast<std::int64_t>(origin) - 1 >= std::numeric_limits<int>::min() &&
         static_cast<std::int64_t>(origin) + side <= std::numeric_limits<int>::max();
}
inline bool strictlyInsideIntRange(CellIndex c) {
  return leavesRoomForTheRing(c.x, 1) && leavesRoomForTheRing(c.y, 1);
}

// The calling thread's workspace. Defined out of line on purpose: inlined into a caller in a
// shared library, the thread-local's address is a __tls_get_addr call, which GCC repeated
// inside the search loop instead of keeping the pointer (20 calls in planPath's body, 17 % of
// the 1000 x 1000 benchmark grid's time); returned from a call it is an ordinary pointer.
GridAStar& threadLocalAStar();

// Lower bound [cells] of octile(start, x) + octile(x, goal) over the ring of cells just outside
// `w`: every path that leaves the window visits one of them.
inline double ringLowerBoundCells(CellIndex s, CellIndex t, const SearchWindow& w) {
  double best = std::numeric_limits<double>::infinity();
  const int x0 = w.origin.x - 1, x1 = w.origin.x + w.width;
  const int y0 = w.origin.y - 1, y1 = w.origin.y + w.height;
  // The loops stop at the last cell, not past it: the ring may end at INT_MAX.
  for (int x = x0;; ++x) {
    best = std::min(best, octileDistanceCells(s, {x, y0}) + octileDistanceCells({x, y0}, t));
    best = std::min(best, octileDistanceCells(s, {x, y1}) + octileDistanceCells({x, y1}, t));
    if (x == x1) break;
  }
  for (int y = y0;; ++y) {
    best = std::min(best, octileDistanceCells(s, {x0, y}) + octileDistanceCells({x0, y}, t));
    best = std::min(best, octileDistanceCells(s, {x1, y}) + octileDistanceCells({x1, y}, t));
    if (y == y1) break;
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
  if (!detail::leavesRoomForTheRing(window.origin.x, window.width) ||
      !detail::leavesRoomForTheRing(window.origin.y, window.height)) {
    throw std::invalid_argument(
        "GridAStar::plan: the window must end at least one cell inside the int range, got origin "
        "(" +
        std::to_string(window.origin.x) + ", " + std::to_string(window.origin.y) + ")");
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
  if (!detail::strictlyInsideIntRange(start) || !detail::strictlyInsideIntRange(goal)) {
    throw std::invalid_argument(
        "planPath: start and goal must lie strictly inside the int range (a window around them "
        "needs one more cell on each side)");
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
    // Clipped to the int range less one cell, which the padding ring needs.
    constexpr std::int64_t kLowest = std::numeric_limits<int>::min() + std::int64_t{1};
    constexpr std::int64_t kHighest = std::numeric_limits<int>::max() - std::int64_t{1};
    const std::int64_t x0 = std::max(std::min<std::int64_t>(start.x, goal.x) - margin, kLowest);
    const std::int64_t y0 = std::max(std::min<std::int64_t>(start.y, goal.y) - margin, kLowest);
    const std::int64_t x1 = std::min(std::max<std::int64_t>(start.x, goal.x) + margin, kHighest);
    const std::int64_t y1 = std::min(std::max<std::int64_t>(start.y, goal.y) + margin, kHighest);
    const SearchWindow window{{static_cast<int>(x0), static_cast<int>(y0)},
                              static_cast<int>(x1 - x0 + 1),
                              static_cast<int>(y1 - y0 + 1)};
    bool touched_outside = false;
    PlanResult result =
        search(start, goal, resolution_m, passable, penalty, window, touched_outside);
    expansions += result.expansions;
    result.expansions = expansions;
    // The next margin. A path that may leave the window bounds every better one: a cell x on a
    // path of cost C (in cells) has |x - s| + |x - t| <= C along each axis (octile >=
    // Chebyshev, penalties >= 0), so a margin of (C - the shorter span) / 2 holds them all and
    // makes the next search the last. It grows to that margin, at least twice and at most four
    // times the current one (a window is searched lazily, so a larger one costs only what the
    // search touches, but it is allocated in full). With no path but a passable cell outside,
    // the search flooded what it reaches in the window: four times the margin, since fewer,
    // larger floods cost less than many doublings (a winding maze's growths re-expand 34 %
    // of the window overload's cells instead of 63 %).
    std::int64_t next = 4 * margin;
    if (result.status == PlanStatus::kOk) {
      // The ring bound (a sweep of the window's perimeter) only when a path may leave it.
      if (!touched_outside || at_cap) return result;
      if (result.cost <= resolution_m * detail::ringLowerBoundCells(start, goal, window)) {
        return result;
      }
      const double cost_cells = result.cost / resolution_m;
      const double shorter_span = static_cast<double>(std::min(span_x, span_y));
      const double path_margin = std::ceil((cost_cells - shorter_span) / 2) + 1;
      if (path_margin < static_cast<double>(next)) {
        next = std::max(2 * margin, static_cast<std::int64_t>(path_margin));
      }
    } else if (!touched_outside || at_cap) {
      return result;  // kNoPath: the reachable set is enclosed, or the cap is reached
    }
    margin = next;
  }
}

template <class Passable, class Penalty>
void GridAStar::evaluateTile(std::size_t tile, const Padded& pad, Passable& passable,
                             Penalty& penalty) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  tile_stamp_[tile] = generation_;
  const int tile_w = 1 << tile_shift_x_;
  const int px0 = static_cast<int>(tile % tiles_per_row_) * tile_w;
  const int py0 = static_cast<int>(tile / tiles_per_row_) * kTileH;
  const int wp = static_cast<int>(pad.wp);
  const int hp = pad.h + 2;
  const int px1 = std::min(px0 + tile_w, wp);
  const int py1 = std::min(py0 + kTileH, hp);
  for (int py = py0; py < py1; ++py) {
    const int ly = py - 1;
    const std::size_t row = static_cast<std::size_t>(py) * pad.wp;
    Cell* const cell_row = cells_.data() + row;
    std::uint8_t* const flag_row = flags_.data() + row;
    const bool ring_row = ly < 0 || ly >= pad.h;
    // Two passes: which cells are passable (one bit each, no branch), then the penalty of each
    // passable cell found from the bits. On clutter a branch per cell would mispredict at every
    // fifth cell.
    std::uint64_t open = 0;
    for (int px = px0; px < px1; ++px) {
      open |= static_cast<std::uint64_t>(passable(CellIndex{pad.ox + px - 1, pad.oy + ly}) ? 1 : 0)
              << (px - px0);
      cell_row[px] = Cell{kInf, kInf};
      flag_row[px] = 0;
    }
    for (; open != 0; open &= open - 1) {
      const int px = px0 + __builtin_ctzll(open);
      const int lx = px - 1;
      if (ring_row || lx < 0 || lx >= pad.w) {
        // The ring: never entered, but a passable ring cell is a side cell of a diagonal step
        // and tells the unbounded overload that a path may leave the window.
        flag_row[px] = kPassable | kOutside;
        continue;
      }
      const CellIndex c{pad.ox + lx, pad.oy + ly};
      const double e = penalty(c);
      if (!(e >= 0.0)) {
        throw std::invalid_argument("planPath: penalty must be >= 0 and not NaN, got " +
                                    std::to_string(e) + " at cell (" + std::to_string(c.x) + ", " +
                                    std::to_string(c.y) + ")");
      }
      if (e == kInf) continue;  // blocked, also as a side cell
      cell_row[px].enter = e;
      const bool border = lx == 0 || ly == 0 || lx == pad.w - 1 || ly == pad.h - 1;
      flag_row[px] = border ? kPassable | kBorder : kPassable;
    }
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
  // array only grows; cells of earlier searches carry older stamps and count as unevaluated.
  const Padded pad(window);
  const int ox = pad.ox, oy = pad.oy;
  const std::size_t wp = pad.wp, n = pad.n;
  if (cells_.size() < n) {
    cells_.resize(n);
    flags_.resize(n);
  }
  // A small window's queries expand a few hundred cells: narrow tiles, less rim, and buckets
  // last in, first out.
  const bool small = window.cellCount() <= kSmallWindowCells;
  tile_shift_x_ = small ? kNarrowTileShiftX : kWideTileShiftX;
  const unsigned shift_x = static_cast<unsigned>(tile_shift_x_);
  tiles_per_row_ = (wp + (std::size_t{1} << shift_x) - 1) >> shift_x;
  const std::size_t tile_rows = (static_cast<std::size_t>(pad.h) + 2 + kTileH - 1) / kTileH;
  if (tile_stamp_.size() < tiles_per_row_ * tile_rows) {
    tile_stamp_.resize(tiles_per_row_ * tile_rows, 0);
  }
  if (++generation_ == 0) {  // the stamps wrapped: forget them all once
    std::fill(tile_stamp_.begin(), tile_stamp_.end(), 0u);
    generation_ = 1;
  }
  const std::uint32_t gen = generation_;
  const std::size_t tpr = tiles_per_row_;
  std::uint32_t* const tile_stamp = tile_stamp_.data();
  // The tile of padded cell (px, py).
  const auto tileOf = [tpr, shift_x](unsigned px, unsigned py) {
    return (py >> kTileShiftY) * tpr + (px >> shift_x);
  };

  const auto index = [wp](int lx, int ly) {
    return (static_cast<std::size_t>(ly) + 1) * wp + static_cast<std::size_t>(lx) + 1;
  };
  const double diag = std::sqrt(2.0) * resolution_m;
  const double diag_extra = (std::sqrt(2.0) - 1.0) * resolution_m;
  const int gx = goal.x - ox;
  const int gy = goal.y - oy;
  // Buckets are at most one straight step wide: within a bucket cells pop in push order (or
  // last pushed first), and a wide bucket (one dear cell inflates the span) would turn the search
  // into a label-correcting one that re-expands many cells. The span starts at what free cells need
  // (the dearest edge plus the largest heuristic step, no penalty) and widens when a penalty pushes
  // a key beyond.
  queue_.reset(diag + resolution_m + diag_extra, resolution_m, true, small);
  // Inlined by force: GCC kept it a call at every push (measured under perf on the MovingAI maps).
  const auto heuristic = [&](std::uint32_t xy) __attribute__((always_inline)) {
    const int dx = std::abs(static_cast<int>(xy & 0xFFFFu) - gx);
    const int dy = std::abs(static_cast<int>(xy >> 16) - gy);
    return resolution_m * std::max(dx, dy) + diag_extra * std::min(dx, dy);
  };
  const auto pack = [](int lx, int ly) {
    return static_cast<std::uint32_t>(lx) | (static_cast<std::uint32_t>(ly) << 16);
  };
  const auto unpack = [&](std::uint32_t xy) {
    return index(static_cast<int>(xy & 0xFFFFu), static_cast<int>(xy >> 16));
  };

  // Moves: 0 E, 1 W, 2 N(+y), 3 S(-y), 4 NE, 5 NW, 6 SE, 7 SW.
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, -1, 1, -1};
  static constexpr int kDy[8] = {0, 0, 1, -1, 1, 1, -1, -1};
  const std::ptrdiff_t sw = static_cast<std::ptrdiff_t>(wp);
  const std::ptrdiff_t step[8] = {1, -1, sw, -sw, sw + 1, sw - 1, -sw + 1, -sw - 1};
  // The packed coordinates change by this much per move (x in the low 16 bits, wrapping).
  static constexpr std::uint32_t kPackedStep[8] = {1u,       0xFFFFFFFFu, 0x10000u,    0xFFFF0000u,
                                                   0x10001u, 0x0FFFFu,    0xFFFF0001u, 0xFFFEFFFFu};

  const std::size_t sp = index(start.x - ox, start.y - oy);
  const std::size_t gp = index(gx, gy);
  Cell* const cell = cells_.data();
  std::uint8_t* const flags = flags_.data();
  // The start is evaluated like any cell (with an infinite penalty it is no side cell), but it
  // is expanded whatever its penalty: its own moves are needed.
  evaluateTile(
      tileOf(static_cast<unsigned>(start.x - ox + 1), static_cast<unsigned>(start.y - oy + 1)), pad,
      passable, penalty);
  cell[sp].g = 0.0;
  const std::uint32_t start_xy = pack(start.x - ox, start.y - oy);
  queue_.push(heuristic(start_xy), start_xy);
  bool found = false;
  while (!queue_.empty() && !(found && !queue_.currentBucketHasMore())) {
    const std::uint32_t xy = queue_.pop();
    const std::size_t p = unpack(xy);
    Cell* const here = cell + p;
    const double g = here->g;
    if ((flags[p] & kExpanded) != 0) continue;  // stale: expanded since its last improvement
    if (p == gp) {
      // The goal's bucket pops in push (or reverse push) order, so its other entries may still
      // lower the goal's cost: the search stops once that bucket is empty (every later key is
      // above the cost).
      found = true;
      continue;
    }
    // With a consistent heuristic a path through this cell costs at least its key: once that
    // reaches the goal's cost, the cell cannot lower it. This keeps the goal's bucket from
    // expanding in full the cells whose key ties with the optimum (on open floor, all of
    // them), which last-in-first-out buckets would otherwise keep pushing into it.
    if (found && g + heuristic(xy) >= cell[gp].g) continue;
    ++result.expansions;
    flags[p] |= kExpanded;
    // Fetch the neighbourhood of the cell that pops a few expansions from now (on large windows
    // cells pop in push order within a bucket, so that guess is nearly always right): on a large
    // grid the frontier does not fit in the cache, and a distance of 4 hid most of the latency
    // here.
    if (const Queued* next = queue_.peek(4)) {
      const Cell* c = cell + unpack(*next);
      __builtin_prefetch(c - sw - 1);
      __builtin_prefetch(c - sw + 1);
      __builtin_prefetch(c - 1);
      __builtin_prefetch(c + 1);
      __builtin_prefetch(c + sw - 1);
      __builtin_prefetch(c + sw + 1);
    }
    // Tiles met for the first time are evaluated now. The neighbourhood (padded x +- 1, y +- 1)
    // spans at most four tiles, those of its corners; inside the searched region all of them are
    // evaluated, and this is one well-predicted branch.
    {
      const unsigned px = (xy & 0xFFFFu) + 1u, py = (xy >> 16) + 1u;
      const std::size_t t[4] = {tileOf(px - 1, py - 1), tileOf(px + 1, py - 1),
                                tileOf(px - 1, py + 1), tileOf(px + 1, py + 1)};
      if ((tile_stamp[t[0]] != gen) | (tile_stamp[t[1]] != gen) | (tile_stamp[t[2]] != gen) |
          (tile_stamp[t[3]] != gen)) {
        for (const std::size_t tile : t) {
          if (tile_stamp[tile] != gen) evaluateTile(tile, pad, passable, penalty);
        }
      }
    }
    Cell* const up = here + sw;
    Cell* const down = here - sw;
    const std::uint8_t* const f = flags + p;
    // No corner cutting: a diagonal needs both side cells passable.
    const unsigned side_e = f[1] & kPassable, side_w = f[-1] & kPassable;
    const unsigned side_n = f[sw] & kPassable, side_s = f[-sw] & kPassable;
    if ((f[0] & kBorder) != 0 && !touched_outside) {
      // A legal move into a passable ring cell: a path may leave the window here.
      const auto out = [](std::uint8_t c) { return (c & kOutside) != 0; };
      touched_outside =
          out(f[1]) || out(f[-1]) || out(f[sw]) || out(f[-sw]) ||
          (out(f[sw + 1]) && side_e && side_n) || (out(f[sw - 1]) && side_w && side_n) ||
          (out(f[-sw + 1]) && side_e && side_s) || (out(f[-sw - 1]) && side_w && side_s);
    }
    // The eight neighbours are compared without branches (the padding makes reading them safe):
    // whether a neighbour improves is a coin toss on a cluttered grid, which a branch predictor
    // loses. A cell that cannot be entered has enter = +inf and never improves; a diagonal
    // without both side cells passable is masked out. Only the improved cells are written, in
    // the loop over the mask: a store to all eight and +inf added to the illegal diagonals from
    // a table took 10-25 % more time on the MovingAI maps (docs/performance.md).
    const double g_straight = g + resolution_m;
    const double g_diagonal = g + diag;
    const double candidate[8] = {g_straight + here[1].enter, g_straight + here[-1].enter,
                                 g_straight + up[0].enter,   g_straight + down[0].enter,
                                 g_diagonal + up[1].enter,   g_diagonal + up[-1].enter,
                                 g_diagonal + down[1].enter, g_diagonal + down[-1].enter};
    const unsigned legal = 0x0Fu | (side_e & side_n) << 4 | (side_w & side_n) << 5 |
                           (side_e & side_s) << 6 | (side_w & side_s) << 7;
    unsigned improved = 0;
#pragma GCC unroll 8
    for (int d = 0; d < 8; ++d) {
      improved |= static_cast<unsigned>(candidate[d] < here[step[d]].g) << d;
    }
    for (improved &= legal; improved != 0; improved &= improved - 1) {
      const int d = __builtin_ctz(improved);
      const std::uint32_t nxy = xy + kPackedStep[d];
      const double ng = candidate[d];
      here[step[d]].g = ng;
      queue_.push(ng + heuristic(nxy), nxy);
      std::uint8_t& bits_q = flags[p + static_cast<std::size_t>(step[d])];
      // The parent move, and kExpanded cleared: the cell is to be expanded again.
      bits_q = static_cast<std::uint8_t>((bits_q & (kPassable | kOutside | kBorder)) |
                                         (d << kParentShift));
    }
  }
  if (!found) {
    result.status = PlanStatus::kNoPath;
    return result;
  }
  result.status = PlanStatus::kOk;
  result.cost = cell[gp].g;
  // Walk back along the moves that last improved each cell. A walk back by costs alone fails
  // once g + resolution_m == g in double (costs >= 2^53 cells).
  // Two walks: one counts the cells, the second fills the path from its end (one allocation).
  std::size_t count = 1;
  for (std::size_t cp = gp; cp != sp; ++count) {
    if (count > n) {
      // Unreachable by construction (every improvement records its move); a clear error beats
      // walking forever if that ever breaks.
      throw std::logic_error("GridAStar: the path back from the goal does not reach the start");
    }
    cp -= static_cast<std::size_t>(step[flags[cp] >> kParentShift]);
  }
  result.cells.resize(count);
  int cx = gx;
  int cy = gy;
  std::size_t cp = gp;
  for (std::size_t i = count; i-- > 0;) {
    result.cells[i] = CellIndex{ox + cx, oy + cy};
    if (i == 0) break;
    const int d = flags[cp] >> kParentShift;
    cp -= static_cast<std::size_t>(step[d]);
    cx -= kDx[d];
    cy -= kDy[d];
  }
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
