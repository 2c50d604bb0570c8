#pragma once
// A sparse, growing quadtree over integer cell indices whose leaves are dense tiles of cells:
// the memory-efficient grid of Bayer & Faigl (2020) that the paper's M_2.5D is built on (Sec. 4.1).
//
// Why this shape: a hash map costs a hash + probe per point and ~2x memory per entry; a dense
// grid wastes memory on what was never seen and cannot grow. Here only tiles (kTile x kTile cells,
// 8 x 8 by default) that hold an observed cell are allocated, a tile is one contiguous block (one
// cache-line run per row), and the tree above the tiles is tiny (one 16-byte node per 2 x 2
// children). The root grows (re-roots) towards wherever new cells appear, so the tree depth is
// log2 of the explored extent in tiles, not of the whole index range.

#include <cassert>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "haptic_exploration/map/cell_index.hpp"

namespace haptic_exploration {

/// Sparse quadtree of `Cell`s indexed by CellIndex.
///
/// Representable cells: |x|, |y| < kIndexLimit = 2^20 (at 0.05 m cells, +-52 km). insert() throws
/// std::invalid_argument outside that range; find()/contains() return "not there".
/// References and pointers to cells stay valid until clear() or destruction (tiles never move).
/// Not thread-safe for concurrent writers; const methods may run concurrently with each other.
template <class Cell, int kTileLog2 = 3>
class Quadtree {
  static_assert(kTileLog2 >= 1 && kTileLog2 <= 3, "tiles of 2x2 .. 8x8 cells (mask is one word)");

 public:
  static constexpr int kIndexLimit = 1 << 20;
  static constexpr int kTileSize = 1 << kTileLog2;
  static constexpr int kTileCells = kTileSize * kTileSize;
  /// Bytes a heap block costs beyond its payload (glibc malloc header), counted in memoryBytes().
  static constexpr std::size_t kHeapBlockOverhead = 16;

  Quadtree() = default;
  Quadtree(const Quadtree& other) { *this = other; }
  Quadtree& operator=(const Quadtree& other) {
    if (this == &other) return *this;
    nodes_ = other.nodes_;
    tiles_.clear();
    tiles_.reserve(other.tiles_.size());
    for (const auto& t : other.tiles_) tiles_.push_back(std::make_unique<Tile>(*t));
    root_ = other.root_;
    root_level_ = other.root_level_;
    root_origin_ = other.root_origin_;
    size_ = other.size_;
    cache_tile_ = nullptr;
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
    std::swap(cache_tile_, other.cache_tile_);
  }

  /// True if c lies in the representable index range.
  static constexpr bool representable(CellIndex c) {
    return c.x > -kIndexLimit && c.x < kIndexLimit && c.y > -kIndexLimit && c.y < kIndexLimit;
  }

  /// The observed cell at c, or nullptr (also for unrepresentable c).
  Cell* find(CellIndex c) {
    if (!representable(c)) return nullptr;
    Tile* t = tileFor(c, false);
    if (t == nullptr) return nullptr;
    const int bit = bitOf(c);
    return t->observed(bit) ? &t->cells[bit] : nullptr;
  }
  const Cell* find(CellIndex c) const {
    if (!representable(c)) return nullptr;
    const Tile* t = lookupTile(tileKey(c));
    if (t == nullptr) return nullptr;
    const int bit = bitOf(c);
    return t->observed(bit) ? &t->cells[bit] : nullptr;
  }
  bool contains(CellIndex c) const { return find(c) != nullptr; }

  /// The cell at c, created default-constructed (and marked observed) if absent.
  /// @throw std::invalid_argument if c is not representable().
  Cell& insert(CellIndex c) {
    bool inserted = false;
    return insert(c, inserted);
  }
  /// As insert(c); `inserted` tells whether the cell was created by this call.
  Cell& insert(CellIndex c, bool& inserted) {
    if (!representable(c)) {
      throw std::invalid_argument("Quadtree::insert: cell (" + std::to_string(c.x) + ", " +
                                  std::to_string(c.y) + ") outside the representable range |i| < " +
                                  std::to_string(kIndexLimit));
    }
    Tile* t = tileFor(c, true);
    const int bit = bitOf(c);
    inserted = !t->observed(bit);
    if (inserted) {
      t->setObserved(bit);
      ++size_;
    }
    return t->cells[bit];
  }

  /// Marks c unobserved and resets it to Cell{}; returns false if it was not observed. The tile
  /// stays allocated (it is likely to be observed again soon).
  bool erase(CellIndex c) {
    if (!representable(c)) return false;
    Tile* t = tileFor(c, false);
    if (t == nullptr) return false;
    const int bit = bitOf(c);
    if (!t->observed(bit)) return false;
    t->mask &= ~(std::uint64_t{1} << bit);
    t->cells[bit] = Cell{};
    --size_;
    return true;
  }

  /// Calls f(CellIndex, const Cell&) for every observed cell, in a fixed (tree, then row-major
  /// within a tile) order that depends only on the set of cells, not on insertion order.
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

  /// Heap + object bytes held: tiles (with their heap headers), tree nodes, bookkeeping.
  std::size_t memoryBytes() const {
    return sizeof(*this) + nodes_.capacity() * sizeof(Node) +
           tiles_.capacity() * sizeof(std::unique_ptr<Tile>) +
           tiles_.size() * (sizeof(Tile) + kHeapBlockOverhead) +
           (nodes_.capacity() > 0 ? kHeapBlockOverhead : 0) +
           (tiles_.capacity() > 0 ? kHeapBlockOverhead : 0);
  }

  void clear() {
    nodes_.clear();
    nodes_.shrink_to_fit();
    tiles_.clear();
    tiles_.shrink_to_fit();
    root_ = -1;
    root_level_ = 1;
    root_origin_ = {};
    size_ = 0;
    cache_tile_ = nullptr;
  }

 private:
  struct Tile {
    std::uint64_t mask = 0;  // bit i set = cells[i] observed (i = row * kTileSize + col)
    Cell cells[kTileCells]{};
    bool observed(int bit) const { return (mask >> bit) & 1u; }
    void setObserved(int bit) { mask |= std::uint64_t{1} << bit; }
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
                kKeyOffset + (kIndexLimit >> kTileLog2) < (1 << kMaxLevel), "keys fit [0, 2^21)");
  static CellIndex tileKey(CellIndex c) {
    return {(c.x >> kTileLog2) + kKeyOffset, (c.y >> kTileLog2) + kKeyOffset};
  }
  static int bitOf(CellIndex c) {
    constexpr int m = kTileSize - 1;
    return ((c.y & m) << kTileLog2) | (c.x & m);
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
    return t < 0 ? nullptr : tiles_[t].get();
  }

  // The tile holding cell c; with create, allocates it (and grows the tree) when absent.
  // The last tile touched is cached: integrate() hits runs of neighbouring cells.
  Tile* tileFor(CellIndex c, bool create) {
    const CellIndex key = tileKey(c);
    if (cache_tile_ != nullptr && key == cache_key_) return cache_tile_;
    Tile* t = create ? createTile(key) : const_cast<Tile*>(lookupTile(key));
    if (t != nullptr) {
      cache_key_ = key;
      cache_tile_ = t;
    }
    return t;
  }

  Tile* createTile(CellIndex key) {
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
      tiles_.push_back(std::make_unique<Tile>());
    }
    return tiles_[nodes_[n].child[q]].get();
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
    // origin and extent in tiles at this level; prune against the box in cells.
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
        visitTile(*tiles_[child], child_origin, min, max, f);
      }
    }
  }

  template <class F>
  static void visitTile(const Tile& t, CellIndex key, CellIndex min, CellIndex max, F& f) {
    std::uint64_t mask = t.mask;
    const int x0 = (key.x - kKeyOffset) * kTileSize;
    const int y0 = (key.y - kKeyOffset) * kTileSize;
    while (mask != 0) {
      const int bit = __builtin_ctzll(mask);
      mask &= mask - 1;
      const CellIndex c{x0 + (bit & (kTileSize - 1)), y0 + (bit >> kTileLog2)};
      if (c.x < min.x || c.x > max.x || c.y < min.y || c.y > max.y) continue;
      f(c, t.cells[bit]);
    }
  }

  std::vector<Node> nodes_;
  std::vector<std::unique_ptr<Tile>> tiles_;
  std::int32_t root_ = -1;
  int root_level_ = 1;     // the root covers 2^root_level_ x 2^root_level_ tiles
  CellIndex root_origin_;  // lowest tile key covered by the root, a multiple of 2^root_level_
  std::size_t size_ = 0;
  CellIndex cache_key_;
  Tile* cache_tile_ = nullptr;
};

}  // namespace haptic_exploration
