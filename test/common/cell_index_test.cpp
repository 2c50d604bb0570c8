#include "haptic_exploration/common/cell_index.hpp"

#include <gtest/gtest.h>

#include <unordered_set>

namespace haptic_exploration {
namespace {

TEST(CellIndex, EqualityAndRowMajorOrder) {
  EXPECT_EQ((CellIndex{1, 2}), (CellIndex{1, 2}));
  EXPECT_NE((CellIndex{1, 2}), (CellIndex{2, 1}));
  EXPECT_TRUE((CellIndex{5, 0}) < (CellIndex{0, 1}));
  EXPECT_TRUE((CellIndex{0, 1}) < (CellIndex{1, 1}));
}

TEST(CellIndex, HashSeparatesNegativeAndPositiveCoordinates) {
  std::unordered_set<CellIndex, CellIndexHash> cells;
  for (int x = -3; x <= 3; ++x)
    for (int y = -3; y <= 3; ++y) cells.insert({x, y});
  EXPECT_EQ(cells.size(), 49u);
}

}  // namespace
}  // namespace haptic_exploration
