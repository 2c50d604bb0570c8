#pragma once
// A periodic callback on ROS time that does not poll the clock.
//
// roscpp's ros::Timer on sim time has its timer thread look at the clock every millisecond of
// wall time (TimerManager::threadFunc), so a process holding any ros::Timer wakes that thread
// 1000 times a second whatever the periods (docs/ros.md measures what that costs at the
// camera's real rate). On sim time this timer is driven by the /clock messages themselves, in
// the node handle's callback queue, and fires on the first one at or past its due time; on
// system time (the robot) it is a ros::Timer, which sleeps until it is due.

#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>

#include <functional>
#include <utility>

namespace haptic_exploration::nodes {

class RosTimeTimer {
 public:
  /// Called with the ROS time of the tick. On sim time that is the /clock message that fired
  /// it, which ros::Time::now() may not show yet (roscpp applies /clock on a thread of its own):
  /// what the tick stamps (the explorer's status, which the simulator's lockstep waits for) must
  /// use this time, or a tick can stamp an older time than the one it answers.
  using Callback = std::function<void(ros::Time now)>;

  RosTimeTimer() = default;
  // The subscription and the timer call back into this object.
  RosTimeTimer(const RosTimeTimer&) = delete;
  RosTimeTimer& operator=(const RosTimeTimer&) = delete;

  /// Calls `callback` every `period` of ROS time from now on, in `nh`'s callback queue (the
  /// queue a ros::Timer of `nh` would use), with ros::Timer's catching up: a tick or two that fell
  /// due while the queue was busy fire at once, and after a leap of more than two periods one
  /// tick fires and the period starts over from that clock, as it does when sim time goes back
  /// (a restarted simulator or bag).
  void start(ros::NodeHandle& nh, ros::Duration period, Callback callback) {
    period_ = period;
    callback_ = std::move(callback);
    if (!ros::Time::isSimTime()) {
      timer_ =
          nh.createTimer(period_, [this](const ros::TimerEvent& e) { callback_(e.current_real); });
      return;
    }
    last_clock_ = ros::Time::now();
    next_due_ = last_clock_ + period_;
    // Only the latest clock matters: a callback queue that is busy drops the older ones.
    clock_sub_ =
        nh.subscribe("/clock", 1, &RosTimeTimer::onClock, this, ros::TransportHints().tcpNoDelay());
  }

 private:
  void onClock(const rosgraph_msgs::Clock::ConstPtr& msg) {
    const ros::Time now = msg->clock;
    if (now < last_clock_) next_due_ = now + period_;
    last_clock_ = now;
    // Ticks that fell due while the queue was busy fire now, back to back, as ros::Timer's
    // queued callbacks do; a leap of more than two periods gives one tick.
    while (now >= next_due_) {
      callback_(now);
      next_due_ += period_;
      if (next_due_ + period_ < now) next_due_ = now + period_;
    }
  }

  ros::Duration period_;
  Callback callback_;
  ros::Timer timer_;           // system time
  ros::Subscriber clock_sub_;  // sim time
  ros::Time last_clock_, next_due_;
};

}  // namespace haptic_exploration::nodes
