#include "haptic_exploration/common/grid_layer.hpp"

#include <gtest/gtest.h>

namespace haptic_exploration {
namespace {

TEST(GridLayer, OffsetsAreRowMajorFromTheOrigin) {
  GridLayer<int> layer({-2, 3}, 4, 2, 7);
  EXPECT_EQ(layer.size(), 8u);
  EXPECT_EQ(layer.offset({-2, 3}), 0u);
  EXPECT_EQ(layer.offset({1, 3}), 3u);
  EXPECT_EQ(layer.offset({-2, 4}), 4u);
  EXPECT_EQ(layer.cellAt(5), (CellIndex{-1, 4}));
  EXPECT_EQ((layer[CellIndex{0, 4}]), 7);
}

TEST(GridLayer, ContainsOnlyItsWindow) {
  GridLayer<float> layer({0, 0}, 3, 3);
  EXPECT_TRUE(layer.contains({2, 2}));
  EXPECT_FALSE(layer.contains({3, 0}));
  EXPECT_FALSE(layer.contains({0, -1}));
  EXPECT_FLOAT_EQ(layer.valueOr({-1, 0}, -5.f), -5.f);
}

TEST(GridLayer, NegativeSizeIsRejected) {
  EXPECT_THROW(GridLayer<int>({0, 0}, -1, 2), std::invalid_argument);
}

}  // namespace
}  // namespace haptic_exploration
