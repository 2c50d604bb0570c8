// Runs under rostest (ros_time_timer.test) with /use_sim_time set: this process publishes
// /clock and checks which clock messages fire a RosTimeTimer and with which time.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>

#include <vector>

#include "ros_time_timer.hpp"
#include "spin_until.hpp"

namespace haptic_exploration {
namespace {

class RosTimeTimerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    ASSERT_TRUE(spinUntil([&] { return clock_pub_.getNumSubscribers() > 0; }, 10.0))
        << "roscpp's own /clock subscription never connected";
  }

  /// Publishes one clock and returns the tick times it caused.
  std::vector<ros::Time> clockAt(double t_s) {
    ticks_.clear();
    rosgraph_msgs::Clock clock;
    clock.clock = ros::Time(t_s);
    clock_pub_.publish(clock);
    // The timer's callback and roscpp's clock both follow the message; wait for the latter.
    spinUntil([&] { return ros::Time::now() == clock.clock; }, 5.0, 0.01);
    spinUntil([] { return false; }, 0.1, 0.01);
    return ticks_;
  }

  void startTimer(double period_s) {
    timer_.start(nh_, ros::Duration(period_s), [this](ros::Time now) { ticks_.push_back(now); });
    spinUntil([] { return false; }, 0.3, 0.01);  // the timer's subscription connects
  }

  ros::NodeHandle nh_;
  ros::Publisher clock_pub_;
  nodes::RosTimeTimer timer_;
  std::vector<ros::Time> ticks_;
};

using Ticks = std::vector<ros::Time>;

ros::Time at(double t_s) { return ros::Time(t_s); }

TEST_F(RosTimeTimerTest, FiresOnTheFirstClockAtOrPastItsDueTimeWithThatClocksTime) {
  ASSERT_TRUE(ros::Time::isSimTime());
  clockAt(1.0);
  startTimer(0.1);  // due at 1.1
  EXPECT_EQ(clockAt(1.05), Ticks{});
  EXPECT_EQ(clockAt(1.1), Ticks{at(1.1)});
  EXPECT_EQ(clockAt(1.15), Ticks{});
  EXPECT_EQ(clockAt(1.23), Ticks{at(1.23)});  // late, but the next is due at 1.3 all the same
  EXPECT_EQ(clockAt(1.3), Ticks{at(1.3)});
  // A clock that passes two due times (it skipped a period): two ticks, back to back.
  EXPECT_EQ(clockAt(1.5), Ticks({at(1.5), at(1.5)}));
  EXPECT_EQ(clockAt(1.55), Ticks{});
  EXPECT_EQ(clockAt(1.6), Ticks{at(1.6)});
  // A leap of more than two periods: one tick, and the period starts from that clock.
  EXPECT_EQ(clockAt(2.05), Ticks{at(2.05)});
  EXPECT_EQ(clockAt(2.1), Ticks{});
  EXPECT_EQ(clockAt(2.15), Ticks{at(2.15)});
  // Sim time going back (a restarted simulator): a whole period from the new clock.
  EXPECT_EQ(clockAt(0.02), Ticks{});
  EXPECT_EQ(clockAt(0.1), Ticks{});
  EXPECT_EQ(clockAt(0.12), Ticks{at(0.12)});
}

}  // namespace
}  // namespace haptic_exploration

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "ros_time_timer_probe");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
