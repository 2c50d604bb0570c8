#pragma once
// Integer index of a square grid cell of the 2.5D map (paper Sec. 3: cell nu of M_2.5D).

#include <cstddef>
#include <cstdint>
#include <functional>

namespace haptic_exploration {

/// Index of a grid cell; cell (x, y) covers [x, x+1) * d_nu by [y, y+1) * d_nu in the map frame.
struct CellIndex {
  int x = 0;
  int y = 0;
};

constexpr bool operator==(CellIndex a, CellIndex b) { return a.x == b.x && a.y == b.y; }
constexpr bool operator!=(CellIndex a, CellIndex b) { return !(a == b); }
/// Row-major order (y, then x): a deterministic visiting order for sets of cells.
constexpr bool operator<(CellIndex a, CellIndex b) {
  return a.y < b.y || (a.y == b.y && a.x < b.x);
}

struct CellIndexHash {
  std::size_t operator()(CellIndex c) const noexcept {
    const auto packed = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.x)) << 32) |
                        static_cast<std::uint32_t>(c.y);
    return std::hash<std::uint64_t>{}(packed * 0x9E3779B97F4A7C15ull);
  }
};

}  // namespace haptic_exploration
