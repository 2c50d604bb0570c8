#include "haptic_exploration/planning/astar.hpp"

namespace haptic_exploration {

const char* toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kStartBlocked:
      return "start_blocked";
    case PlanStatus::kGoalBlocked:
      return "goal_blocked";
    case PlanStatus::kNoPath:
      return "no_path";
  }
  return "unknown";
}

}  // namespace haptic_exploration

namespace haptic_exploration {

void GridAStar::computeMoves(int w, int h) {
  // moves_ holds the sweep's flags; rows are rewritten bottom-up into move bits, so the flags of
  // the row below and of the row being written are kept aside.
  const std::size_t wp = static_cast<std::size_t>(w) + 2;
  std::uint8_t* const m = moves_.data();
  scratch_.resize(2 * wp);
  std::uint8_t* below = scratch_.data();
  std::uint8_t* here = below + wp;
  std::copy(m, m + wp, below);
  for (int r = 1; r <= h; ++r) {
    std::uint8_t* const out = m + static_cast<std::size_t>(r) * wp;
    const std::uint8_t* const above = out + wp;
    std::copy(out, out + wp, here);
    for (std::size_t x = 1; x + 1 < wp; ++x) {
      const unsigned side_e = here[x + 1] & kPassable, side_w = here[x - 1] & kPassable;
      const unsigned side_n = above[x] & kPassable, side_s = below[x] & kPassable;
      const auto diagonal = [](unsigned target, unsigned side_a, unsigned side_b) {
        return (target >> 1) & side_a & side_b;  // kEnterable is bit 1
      };
      unsigned bits = diagonal(above[x + 1], side_e, side_n) |
                      (diagonal(above[x - 1], side_w, side_n) << 1) |
                      (diagonal(below[x + 1], side_e, side_s) << 2) |
                      (diagonal(below[x - 1], side_w, side_s) << 3);
      out[x] = static_cast<std::uint8_t>((here[x] & kEnterable) != 0 ? bits : 0u);
    }
    // A legal move into a passable cell outside the window (straight: the cell itself; diagonal:
    // also both sides). Only cells next to the ring can have one.
    const auto leavesWindow = [&](std::size_t x) {
      const auto outside = [](unsigned c) { return (c & kOutside) != 0; };
      const bool side_e = (here[x + 1] & kPassable) != 0, side_w = (here[x - 1] & kPassable) != 0;
      const bool side_n = (above[x] & kPassable) != 0, side_s = (below[x] & kPassable) != 0;
      return outside(here[x + 1]) || outside(here[x - 1]) || outside(above[x]) ||
             outside(below[x]) || (outside(above[x + 1]) && side_e && side_n) ||
             (outside(above[x - 1]) && side_w && side_n) ||
             (outside(below[x + 1]) && side_e && side_s) ||
             (outside(below[x - 1]) && side_w && side_s);
    };
    const auto markBorderCell = [&](std::size_t x) {
      if ((here[x] & kEnterable) != 0 && leavesWindow(x)) out[x] |= kTouchesOutside;
    };
    if (r == 1 || r == h) {
      for (std::size_t x = 1; x + 1 < wp; ++x) markBorderCell(x);
    } else if (w > 0) {
      markBorderCell(1);
      markBorderCell(static_cast<std::size_t>(w));
    }
    out[0] = 0;
    out[wp - 1] = 0;
    std::swap(below, here);
  }
  std::fill(m, m + wp, std::uint8_t{0});
  std::fill(m + (static_cast<std::size_t>(h) + 1) * wp, m + (static_cast<std::size_t>(h) + 2) * wp,
            std::uint8_t{0});
}

}  // namespace haptic_exploration
