// The Explorer's look-around: one full circle at the configured rate, held time not counted,
// the goal it started at reported once when it ends.
#include "haptic_exploration/exploration/detail/look_around.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace haptic_exploration::detail {
namespace {

TEST(LookAround, AFullCircleAtHalfARadianPerSecondTakesFourPiSeconds) {
  LookAround turn(0.5);
  ASSERT_TRUE(turn.start(10.0, std::nullopt));
  EXPECT_TRUE(turn.active());
  EXPECT_DOUBLE_EQ(turn.endS(), 10.0 + 4.0 * M_PI);  // 2 pi / 0.5 rad/s
  EXPECT_TRUE(turn.step(10.0).turning);
  EXPECT_TRUE(turn.step(10.0 + 4.0 * M_PI - 1e-6).turning);
  const LookAround::Step end = turn.step(10.0 + 4.0 * M_PI);
  EXPECT_FALSE(end.turning);
  EXPECT_TRUE(end.ended);
  EXPECT_FALSE(end.visited_goal.has_value());  // started away from a goal
  EXPECT_FALSE(turn.active());
  // Reported once: later steps are empty.
  const LookAround::Step after = turn.step(30.0);
  EXPECT_FALSE(after.turning);
  EXPECT_FALSE(after.ended);
}

TEST(LookAround, ReportsTheGoalItStartedAtWhenItEnds) {
  LookAround turn(1.0);
  ASSERT_TRUE(turn.start(0.0, CellIndex{4, -2}));
  const LookAround::Step end = turn.step(2.0 * M_PI);
  ASSERT_TRUE(end.ended);
  ASSERT_TRUE(end.visited_goal.has_value());
  EXPECT_EQ(*end.visited_goal, (CellIndex{4, -2}));
}

TEST(LookAround, HeldTimeDoesNotCountAndCancelReportsNothing) {
  LookAround turn(1.0);
  turn.start(0.0, CellIndex{1, 1});
  turn.hold(5.0);  // paused for 5 s
  EXPECT_TRUE(turn.step(2.0 * M_PI + 4.9).turning);
  EXPECT_TRUE(turn.step(2.0 * M_PI + 5.0).ended);
  turn.start(100.0, CellIndex{1, 1});
  turn.cancel();
  EXPECT_FALSE(turn.active());
  const LookAround::Step s = turn.step(200.0);
  EXPECT_FALSE(s.ended);
  EXPECT_FALSE(s.visited_goal.has_value());
}

TEST(LookAround, StartingAgainRestartsTheCircle) {
  LookAround turn(1.0);
  turn.start(0.0, std::nullopt);
  turn.start(3.0, CellIndex{2, 0});
  EXPECT_TRUE(turn.step(2.0 * M_PI + 1.0).turning);
  EXPECT_EQ(turn.step(2.0 * M_PI + 3.0).visited_goal, (CellIndex{2, 0}));
}

TEST(LookAround, ZeroRateDisablesItAndBadRatesThrow) {
  LookAround off(0.0);
  EXPECT_FALSE(off.start(0.0, CellIndex{0, 0}));
  EXPECT_FALSE(off.active());
  EXPECT_FALSE(off.step(1.0).turning);
  EXPECT_THROW(LookAround(-0.1), std::invalid_argument);
  EXPECT_THROW(LookAround(std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace haptic_exploration::detail
