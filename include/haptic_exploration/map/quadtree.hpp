#pragma once
// A sparse, growing quadtree over integer cell indices whose leaves are compact tiles of cells:
// the memory-efficient grid of Bayer & Faigl (2020) that the paper's M_2.5D is built on (Sec. 4.1).
//
// Why this shape: a hash map costs a hash + probe per point and ~2x memory per entry; a dense
// grid wastes memory on what was never seen and cannot grow. Here a tile covers kTile x kTile
// cells (8 x 8 by default) and exists only once one of its cells is observed. A tile is a 64-bit
// observed mask plus one contiguous array holding *only the observed cells*, in mask order: the
// cell of bit b sits at popcount(mask & ((1 << b) - 1)) (a bitmap-indexed node, as in HAMTs).
// A single RGB-D frame observes tiles only partly (frustum edges, the sparser far rows), and a
// dense tile would pay for every unobserved slot; the compact tile pays 16 bytes a cell plus
// < 8 spare slots. The tree above the tiles is tiny (one 16-byte node per 2 x 2 children) and
// its root grows towards wherever new cells appear, so the depth is ~log2 of the explored extent
// in tiles, not of the whole index range.

#include <algorithm>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "haptic_exploration/common/cell_index.hpp"

namespace haptic_exploration {

namespace quadtree_detail {
/// Population count, with the instruction where the target has one and SWAR otherwise (a libgcc
/// call on baseline x86-64 would cost more than the whole lookup).
inline int popcount64(std::uint64_t x) {
#if defined(__POPCNT__) || defined(__aarch64__) || defined(__ARM_NEON)
  return __builtin_popcountll(x);
#else
  x = x - ((x >> 1) & 0x5555555555555555ull);
  x = (x & 0x3333333333333333ull) + ((x >> 2) & 0x3333333333333333ull);
  x = (x + (x >> 4)) & 0x0F0F0F0F0F0F0F0Full;
  return static_cast<int>((x * 0x0101010101010101ull) >> 56);
#endif
}
inline int countTrailingZeros64(std::uint64_t x) {
  assert(x != 0);
  return __builtin_ctzll(x);
}
}  // namespace quadtree_detail

/// Sparse quadtree of `Cell`s indexed by CellIndex.
///
/// Representable cells: |x|, |y| < kIndexLimit = 2^20 (at 0.05 m cells, +-52 km). insert() throws
/// std::invalid_argument outside that range; find()/contains()/erase() report "not there".
/// References and pointers to cells are valid until the next insert() or erase() (cells of a
/// tile are kept compact and move when a neighbour is added).
/// Iteration order depends only on the set of cells, never on the insertion order.
/// Not thread-safe for concurrent writers; const methods may run concurrently with each other.
template <class Cell, int kTileLog2 = 3>
class Quadtree {
  static_assert(kTileLog2 >= 1 && kTileLog2 <= 3, "tiles of 2x2 .. 8x8 cells (mask is one word)");
  static_assert(std::is_trivially_copyable<Cell>::value,
                "cells are moved with memmove inside a tile");

 public:
  static constexpr int kIndexLimit = 1 << 20;
  static constexpr int kTileSize = 1 << kTileLog2;
  static constexpr int kTileCells = kTileSize * kTileSize;
  /// Cell arrays grow in steps of this many cells (< kCapacityStep spare slots per tile).
  static constexpr int kCapacityStep = kTileCells >= 8 ? 8 : kTileCells;
  /// Bytes a heap block costs beyond its payload (glibc malloc header), counted in memoryBytes().
  static constexpr std::size_t kHeapBlockOverhead = 16;

  Quadtree() = default;
  Quadtree(const Quadtree& other)
      : nodes_(other.nodes_),
        root_(other.root_),
        root_level_(other.root_level_),
        root_origin_(other.root_origin_),
        size_(other.size_) {
    tiles_.reserve(other.tiles_.size());
    for (const Tile& t : other.tiles_) tiles_.push_back(t.clone());
  }
  Quadtree& operator=(const Quadtree& other) {
    if (this != &other) {
      Quadtree copy(other);
      swap(copy);
    }
    return *this;
  }
  Quadtree(Quadtree&& other) noexcept { swap(other); }
  Quadtree& operator=(Quadtree&& other) noexcept {
    swap(other);
    return *this;
  }

  void swap(Quadtree& other) noexcept {
    nodes_.swap(other.nodes_);
    tiles_.swap(other.tiles_);
    std::swap(root_, other.root_);
    std::swap(root_level_, other.root_level_);
    std::swap(root_origin_, other.root_origin_);
    std::swap(size_, other.size_);
    std::swap(cache_key_, other.cache_key_);
    std::swap(cache_tile_, other.cache_tile_);  // tiles live in the swapped vector buffers
  }

  /// True if c lies in the representable index range.
  static constexpr bool representable(CellIndex c) {
    return c.x > -kIndexLimit && c.x < kIndexLimit && c.y > -kIndexLimit && c.y < kIndexLimit;
  }

  /// The observed cell at c, or nullptr (also for unrepresentable c).
  Cell* find(CellIndex c) {
    if (!representable(c)) return nullptr;
    const CellIndex key = tileKey(c);
    Tile* t = (cache_tile_ != nullptr && key == cache_key_) ? cache_tile_ : lookupAndCache(key);
    return t == nullptr ? nullptr : t->find(bitOf(c));
  }
  const Cell* find(CellIndex c) const {
    if (!representable(c)) return nullptr;
    const Tile* t = lookupTile(tileKey(c));
    return t == nullptr ? nullptr : t->find(bitOf(c));
  }
  bool contains(CellIndex c) const { return find(c) != nullptr; }

  /// The cell at c, created default-constructed (and marked observed) if absent.
  /// @throw std::invalid_argument if c is not representable().
  Cell& insert(CellIndex c) {
    bool inserted = false;
    return insert(c, inserted);
  }
  /// As insert(c); `inserted` tells whether the cell was created by this call. The fast path
  /// (the tile of the previous call, cell already observed) is a few instructions, no branch
  /// into the tree: integrate() hits runs of neighbouring cells.
  Cell& insert(CellIndex c, bool& inserted) {
    if (!representable(c)) throwUnrepresentable(c);
    const CellIndex key = tileKey(c);
    Tile* t = (cache_tile_ != nullptr && key == cache_key_) ? cache_tile_ : createAndCache(key);
    const int bit = bitOf(c);
    const std::uint64_t m = std::uint64_t{1} << bit;
    const int rank = quadtree_detail::popcount64(t->mask & (m - 1));
    if ((t->mask & m) != 0) {
      inserted = false;
      return t->cells[rank];
    }
    inserted = true;
    ++size_;
    return t->insertAt(m, rank);
  }

  /// Marks c unobserved; returns false if it was not observed. The tile stays allocated (it is
  /// likely to be observed again soon).
  bool erase(CellIndex c) {
    if (!representable(c)) return false;
    Tile* t = const_cast<Tile*>(lookupTile(tileKey(c)));
    if (t == nullptr || !t->eraseBit(bitOf(c))) return false;
    --size_;
    return true;
  }

  /// Calls f(CellIndex, const Cell&) for every observed cell, in a fixed order (Z-order of the
  /// tiles, row-major within a tile) that depends only on the set of cells.
  template <class F>
  void forEach(F&& f) const {
    if (root_ < 0) return;
    visit(root_, root_level_, root_origin_, CellIndex{-kIndexLimit, -kIndexLimit},
          CellIndex{kIndexLimit, kIndexLimit}, f);
  }
  /// As forEach, restricted to cells with min.x <= x <= max.x and min.y <= y <= max.y.
  template <class F>
  void forEachInBox(CellIndex min, CellIndex max, F&& f) const {
    if (root_ < 0 || min.x > max.x || min.y > max.y) return;
    visit(root_, root_level_, root_origin_, min, max, f);
  }

  /// Number of observed cells.
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  /// Number of allocated tiles.
  std::size_t tileCount() const { return tiles_.size(); }

  /// Heap + object bytes held: cell arrays (with heap headers), tile and node vectors.
  std::size_t memoryBytes() const {
    std::size_t bytes = sizeof(*this) + nodes_.capacity() * sizeof(Node) +
                        tiles_.capacity() * sizeof(Tile) +
                        (nodes_.capacity() > 0 ? kHeapBlockOverhead : 0) +
                        (tiles_.capacity() > 0 ? kHeapBlockOverhead : 0);
    for (const Tile& t : tiles_)
      bytes += static_cast<std::size_t>(t.capacity) * sizeof(Cell) + kHeapBlockOverhead;
    return bytes;
  }

  void clear() {
    std::vector<Node>().swap(nodes_);
    std::vector<Tile>().swap(tiles_);
    root_ = -1;
    root_level_ = 1;
    root_origin_ = {};
    size_ = 0;
    cache_tile_ = nullptr;
  }

 private:
  struct Tile {
    std::uint64_t mask = 0;         // bit b = row * kTileSize + col set: that cell is observed
    std::unique_ptr<Cell[]> cells;  // the observed cells, in bit order
    std::uint32_t capacity = 0;

    Cell* find(int bit) {
      const std::uint64_t m = std::uint64_t{1} << bit;
      if ((mask & m) == 0) return nullptr;
      return &cells[quadtree_detail::popcount64(mask & (m - 1))];
    }
    const Cell* find(int bit) const { return const_cast<Tile*>(this)->find(bit); }

    // Rare path (a new cell): grow by kCapacityStep if full, shift the tail up by one slot.
    Cell& insertAt(std::uint64_t m, int rank) {
      const int n = quadtree_detail::popcount64(mask);
      if (static_cast<std::uint32_t>(n) == capacity) {
        const std::uint32_t grown = capacity + kCapacityStep;
        std::unique_ptr<Cell[]> bigger(new Cell[grown]);
        if (n > 0) std::memcpy(bigger.get(), cells.get(), sizeof(Cell) * n);
        cells = std::move(bigger);
        capacity = grown;
      }
      if (rank < n) std::memmove(&cells[rank + 1], &cells[rank], sizeof(Cell) * (n - rank));
      cells[rank] = Cell{};
      mask |= m;
      return cells[rank];
    }

    bool eraseBit(int bit) {
      const std::uint64_t m = std::uint64_t{1} << bit;
      if ((mask & m) == 0) return false;
      const int n = quadtree_detail::popcount64(mask);
      const int rank = quadtree_detail::popcount64(mask & (m - 1));
      if (rank + 1 < n) std::memmove(&cells[rank], &cells[rank + 1], sizeof(Cell) * (n - rank - 1));
      mask &= ~m;
      return true;
    }

    Tile clone() const {
      Tile t;
      t.mask = mask;
      t.capacity = capacity;
      if (capacity > 0) {
        t.cells.reset(new Cell[capacity]);
        std::memcpy(t.cells.get(), cells.get(), sizeof(Cell) * capacity);
      }
      return t;
    }
  };
  // Children: for level-1 nodes indices into tiles_, above that indices into nodes_; -1 = none.
  // Child q covers the quadrant (q & 1, q >> 1) of the node's square.
  struct Node {
    std::int32_t child[4] = {-1, -1, -1, -1};
  };

  // Tile keys: tile coordinates (floor division by the tile size, also for negative indices)
  // shifted by kKeyOffset into [0, 2^21). Nodes cover squares aligned to their size in key space,
  // so the tree shape (and the iteration order) depends only on the set of tiles. The offset has
  // alternating bits (0x155555): the map origin sits >= 1/3 of a square away from the boundary of
  // any aligned square, so a map of extent E tiles around it needs only ~log2(3E) levels.
  static constexpr int kKeyOffset = 0x155555;
  static constexpr int kMaxLevel = 21;
  static_assert(kKeyOffset - (kIndexLimit >> kTileLog2) > 0 &&
                    kKeyOffset + (kIndexLimit >> kTileLog2) < (1 << kMaxLevel),
                "keys fit [0, 2^21)");
  static CellIndex tileKey(CellIndex c) {
    return {(c.x >> kTileLog2) + kKeyOffset, (c.y >> kTileLog2) + kKeyOffset};
  }
  static int bitOf(CellIndex c) {
    constexpr int m = kTileSize - 1;
    return ((c.y & m) << kTileLog2) | (c.x & m);
  }

  [[noreturn]] static void throwUnrepresentable(CellIndex c) {
    throw std::invalid_argument("Quadtree::insert: cell (" + std::to_string(c.x) + ", " +
                                std::to_string(c.y) + ") outside the representable range |i| < " +
                                std::to_string(kIndexLimit));
  }

  bool rootCovers(CellIndex key) const {
    return key.x >= root_origin_.x && key.y >= root_origin_.y &&
           ((key.x - root_origin_.x) >> root_level_) == 0 &&
           ((key.y - root_origin_.y) >> root_level_) == 0;
  }

  const Tile* lookupTile(CellIndex key) const {
    if (root_ < 0 || !rootCovers(key)) return nullptr;
    std::int32_t n = root_;
    for (int level = root_level_; level > 1; --level) {
      const int s = level - 1;
      n = nodes_[n].child[((key.x >> s) & 1) | (((key.y >> s) & 1) << 1)];
      if (n < 0) return nullptr;
    }
    const std::int32_t t = nodes_[n].child[(key.x & 1) | ((key.y & 1) << 1)];
    return t < 0 ? nullptr : &tiles_[t];
  }

  Tile* lookupAndCache(CellIndex key) {
    Tile* t = const_cast<Tile*>(lookupTile(key));
    if (t != nullptr) {
      cache_key_ = key;
      cache_tile_ = t;
    }
    return t;
  }

  // Tree walk (and allocation when absent). Out of line: the cached fast path stays small.
  __attribute__((noinline)) Tile* createAndCache(CellIndex key) {
    if (root_ < 0) {
      nodes_.emplace_back();
      root_ = 0;
      root_level_ = 1;
      root_origin_ = {key.x & ~1, key.y & ~1};
    }
    while (!rootCovers(key)) growRoot();
    std::int32_t n = root_;
    for (int level = root_level_; level > 1; --level) {
      const int s = level - 1;
      const int q = ((key.x >> s) & 1) | (((key.y >> s) & 1) << 1);
      if (nodes_[n].child[q] < 0) {
        const auto fresh = static_cast<std::int32_t>(nodes_.size());
        nodes_.emplace_back();  // may reallocate: index, never hold a Node&
        nodes_[n].child[q] = fresh;
      }
      n = nodes_[n].child[q];
    }
    const int q = (key.x & 1) | ((key.y & 1) << 1);
    if (nodes_[n].child[q] < 0) {
      nodes_[n].child[q] = static_cast<std::int32_t>(tiles_.size());
      tiles_.emplace_back();  // may move the tiles: the cache is refreshed below
    }
    cache_key_ = key;
    cache_tile_ = &tiles_[nodes_[n].child[q]];
    return cache_tile_;
  }

  // Doubles the root square: the old root becomes one quadrant of the aligned square twice its
  // size. Repeated until the root covers the new key (at most kMaxLevel levels in all).
  void growRoot() {
    const int s = root_level_;
    Node fresh;
    fresh.child[((root_origin_.x >> s) & 1) | (((root_origin_.y >> s) & 1) << 1)] = root_;
    ++root_level_;
    assert(root_level_ <= kMaxLevel);
    const int mask = ~((1 << root_level_) - 1);
    root_origin_ = {root_origin_.x & mask, root_origin_.y & mask};
    root_ = static_cast<std::int32_t>(nodes_.size());
    nodes_.push_back(fresh);
  }

  template <class F>
  void visit(std::int32_t n, int level, CellIndex origin, CellIndex min, CellIndex max,
             F& f) const {
    // Prune against the box, in cells.
    const long span_cells = (1L << level) * kTileSize;
    const long x0 = static_cast<long>(origin.x - kKeyOffset) * kTileSize;
    const long y0 = static_cast<long>(origin.y - kKeyOffset) * kTileSize;
    if (x0 > max.x || y0 > max.y || x0 + span_cells <= min.x || y0 + span_cells <= min.y) return;
    const int half = 1 << (level - 1);
    for (int q = 0; q < 4; ++q) {
      const std::int32_t child = nodes_[n].child[q];
      if (child < 0) continue;
      const CellIndex child_origin{origin.x + (q & 1) * half, origin.y + (q >> 1) * half};
      if (level > 1) {
        visit(child, level - 1, child_origin, min, max, f);
      } else {
        visitTile(tiles_[child], child_origin, min, max, f);
      }
    }
  }

  template <class F>
  static void visitTile(const Tile& t, CellIndex key, CellIndex min, CellIndex max, F& f) {
    std::uint64_t mask = t.mask;
    const int x0 = (key.x - kKeyOffset) * kTileSize;
    const int y0 = (key.y - kKeyOffset) * kTileSize;
    for (int rank = 0; mask != 0; ++rank) {
      const int bit = quadtree_detail::countTrailingZeros64(mask);
      mask &= mask - 1;
      const CellIndex c{x0 + (bit & (kTileSize - 1)), y0 + (bit >> kTileLog2)};
      if (c.x < min.x || c.x > max.x || c.y < min.y || c.y > max.y) continue;
      f(c, t.cells[rank]);
    }
  }

  std::vector<Node> nodes_;
  std::vector<Tile> tiles_;
  std::int32_t root_ = -1;
  int root_level_ = 1;     // the root covers 2^root_level_ x 2^root_level_ tiles
  CellIndex root_origin_;  // lowest tile key covered by the root, a multiple of 2^root_level_
  std::size_t size_ = 0;
  CellIndex cache_key_;
  Tile* cache_tile_ = nullptr;
};

}  // namespace haptic_exploration
