#include "haptic_exploration/map/quadtree.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

namespace haptic_exploration {
namespace {

using Tree = Quadtree<int, 3>;

std::vector<std::pair<CellIndex, int>> collect(const Tree& tree) {
  std::vector<std::pair<CellIndex, int>> out;
  tree.forEach([&](CellIndex c, const int& v) { out.emplace_back(c, v); });
  return out;
}

TEST(Quadtree, InsertedCellsAreFoundAndOthersAreNot) {
  Tree tree;
  tree.insert({3, 4}) = 7;
  tree.insert({-1, -1}) = 8;
  ASSERT_NE(tree.find({3, 4}), nullptr);
  EXPECT_EQ(*tree.find({3, 4}), 7);
  EXPECT_EQ(*tree.find({-1, -1}), 8);
  EXPECT_EQ(tree.find({4, 3}), nullptr);  // same tile, not observed
  EXPECT_EQ(tree.find({1000, -1000}), nullptr);
  EXPECT_TRUE(tree.contains({-1, -1}));
  EXPECT_FALSE(tree.contains({0, 0}));
  EXPECT_EQ(tree.size(), 2u);
}

TEST(Quadtree, GrowsInEveryDirectionAndMatchesASetReference) {
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> coord(-5000, 5000);
  Tree tree;
  std::set<CellIndex> reference;
  for (int i = 0; i < 20000; ++i) {
    const CellIndex c{coord(rng), coord(rng)};
    bool inserted = false;
    int& v = tree.insert(c, inserted);
    EXPECT_EQ(inserted, reference.insert(c).second);
    v = c.x * 3 + c.y;
  }
  EXPECT_EQ(tree.size(), reference.size());
  const auto cells = collect(tree);
  ASSERT_EQ(cells.size(), reference.size());
  std::set<CellIndex> visited;
  for (const auto& [c, v] : cells) {
    EXPECT_EQ(v, c.x * 3 + c.y);
    visited.insert(c);
  }
  EXPECT_EQ(visited, reference);
  for (int i = 0; i < 2000; ++i) {
    const CellIndex c{coord(rng), coord(rng)};
    EXPECT_EQ(tree.contains(c), reference.count(c) == 1);
  }
}

TEST(Quadtree, ReachesTheCornersOfTheIndexRange) {
  Tree tree;
  const int m = Tree::kIndexLimit - 1;
  for (const CellIndex c : {CellIndex{m, m}, CellIndex{-m, -m}, CellIndex{m, -m}, CellIndex{-m, m}})
    tree.insert(c) = 1;
  EXPECT_EQ(tree.size(), 4u);
  EXPECT_TRUE(tree.contains({-m, m}));
  EXPECT_EQ(collect(tree).size(), 4u);
}

TEST(Quadtree, UnrepresentableCellsThrowOnInsertAndAreAbsentOnFind) {
  Tree tree;
  EXPECT_THROW(tree.insert({Tree::kIndexLimit, 0}), std::invalid_argument);
  EXPECT_THROW(tree.insert({0, -Tree::kIndexLimit}), std::invalid_argument);
  EXPECT_THROW(tree.insert({std::numeric_limits<int>::min(), 0}), std::invalid_argument);
  EXPECT_EQ(tree.find({std::numeric_limits<int>::max(), 0}), nullptr);
  EXPECT_FALSE(tree.erase({std::numeric_limits<int>::max(), 0}));
  EXPECT_EQ(tree.size(), 0u);
}

TEST(Quadtree, AllocatesOneTilePerObservedTile) {
  Tree tree;
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) tree.insert({x, y});
  EXPECT_EQ(tree.tileCount(), 1u);
  tree.insert({8, 0});
  tree.insert({-1, 0});
  EXPECT_EQ(tree.tileCount(), 3u);
  const std::size_t before = tree.memoryBytes();
  tree.insert({9, 1});  // same tile as (8, 0): no new memory
  EXPECT_EQ(tree.memoryBytes(), before);
}

TEST(Quadtree, BoxIterationEqualsBruteForce) {
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> coord(-100, 100);
  Tree tree;
  std::set<CellIndex> reference;
  for (int i = 0; i < 3000; ++i) {
    const CellIndex c{coord(rng), coord(rng)};
    tree.insert(c);
    reference.insert(c);
  }
  for (int trial = 0; trial < 50; ++trial) {
    CellIndex a{coord(rng), coord(rng)}, b{coord(rng), coord(rng)};
    const CellIndex lo{std::min(a.x, b.x), std::min(a.y, b.y)};
    const CellIndex hi{std::max(a.x, b.x), std::max(a.y, b.y)};
    std::set<CellIndex> expected, got;
    for (const CellIndex c : reference)
      if (c.x >= lo.x && c.x <= hi.x && c.y >= lo.y && c.y <= hi.y) expected.insert(c);
    tree.forEachInBox(lo, hi, [&](CellIndex c, const int&) { EXPECT_TRUE(got.insert(c).second); });
    EXPECT_EQ(got, expected);
  }
  int visits = 0;
  tree.forEachInBox({5, 5}, {4, 4}, [&](CellIndex, const int&) { ++visits; });
  EXPECT_EQ(visits, 0);
}

TEST(Quadtree, IterationOrderDoesNotDependOnInsertionOrder) {
  std::vector<CellIndex> cells;
  for (int i = -40; i < 40; i += 3)
    for (int j = -40; j < 40; j += 5) cells.push_back({i, j});
  Tree forward, shuffled;
  for (const auto c : cells) forward.insert(c) = c.x - c.y;
  std::mt19937 rng(42);
  std::shuffle(cells.begin(), cells.end(), rng);
  for (const auto c : cells) shuffled.insert(c) = c.x - c.y;
  const auto a = collect(forward), b = collect(shuffled);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].first, b[i].first);
    EXPECT_EQ(a[i].second, b[i].second);
  }
}

TEST(Quadtree, EraseCopyAndClear) {
  Tree tree;
  tree.insert({1, 1}) = 5;
  tree.insert({-20, 3}) = 6;
  Tree copy = tree;
  EXPECT_TRUE(tree.erase({1, 1}));
  EXPECT_FALSE(tree.erase({1, 1}));
  EXPECT_EQ(tree.size(), 1u);
  EXPECT_EQ(tree.find({1, 1}), nullptr);
  ASSERT_NE(copy.find({1, 1}), nullptr);  // the copy is independent
  EXPECT_EQ(*copy.find({1, 1}), 5);
  bool inserted = false;
  EXPECT_EQ(tree.insert({1, 1}, inserted), 0);  // re-insert after erase gives a default cell
  EXPECT_TRUE(inserted);
  tree.clear();
  EXPECT_EQ(tree.size(), 0u);
  EXPECT_EQ(tree.tileCount(), 0u);
  EXPECT_TRUE(collect(tree).empty());
  tree.insert({7, 7}) = 1;
  EXPECT_EQ(tree.size(), 1u);
}

TEST(Quadtree, CachedTileDoesNotLeakAcrossMoves) {
  Tree a;
  a.insert({0, 0}) = 1;
  Tree b = std::move(a);
  b.insert({1, 0}) = 2;
  EXPECT_EQ(*b.find({0, 0}), 1);
  EXPECT_EQ(*b.find({1, 0}), 2);
}

}  // namespace
}  // namespace haptic_exploration
