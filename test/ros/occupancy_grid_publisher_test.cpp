#include "occupancy_grid_publisher.hpp"

#include <gtest/gtest.h>

namespace hn = haptic_exploration::nodes;

namespace {

nav_msgs::OccupancyGrid grid4x3() {
  nav_msgs::OccupancyGrid g;
  g.header.frame_id = "map";
  g.info.width = 4;
  g.info.height = 3;
  g.info.resolution = 0.05f;
  g.info.origin.orientation.w = 1.0;
  g.data.assign(12, -1);
  return g;
}

}  // namespace

TEST(GridUpdate, TheSmallestChangedRectangle) {
  const nav_msgs::OccupancyGrid a = grid4x3();
  nav_msgs::OccupancyGrid b = a;
  b.data[1 * 4 + 1] = 100;  // (1, 1)
  b.data[2 * 4 + 2] = 0;    // (2, 2)
  const auto u = hn::gridUpdate(a, b);
  ASSERT_TRUE(u.has_value());
  EXPECT_EQ(u->x, 1);
  EXPECT_EQ(u->y, 1);
  EXPECT_EQ(u->width, 2u);
  EXPECT_EQ(u->height, 2u);
  EXPECT_EQ(u->data, (std::vector<std::int8_t>{100, -1, -1, 0}));
}

TEST(GridUpdate, UnchangedIsAnEmptyUpdate) {
  const nav_msgs::OccupancyGrid a = grid4x3();
  const auto u = hn::gridUpdate(a, a);
  ASSERT_TRUE(u.has_value());
  EXPECT_EQ(u->width, 0u);
}

TEST(GridUpdate, ANewExtentOrOriginNeedsTheWholeGrid) {
  const nav_msgs::OccupancyGrid a = grid4x3();
  nav_msgs::OccupancyGrid wider = a;
  wider.info.width = 5;
  wider.data.assign(15, -1);
  EXPECT_FALSE(hn::gridUpdate(a, wider).has_value());
  nav_msgs::OccupancyGrid moved = a;
  moved.info.origin.position.x = -0.05;
  EXPECT_FALSE(hn::gridUpdate(a, moved).has_value());
}
