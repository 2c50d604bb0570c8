#pragma once
// A periodic callback on ROS time that does not poll the clock.
//
// roscpp's ros::Timer on sim time has its timer thread look at the clock every millisecond of
// wall time (TimerManager::threadFunc), so a process holding any ros::Timer wakes that thread
// 1000 times a second whatever the periods (docs/ros.md measures what that costs at the
// camera's real rate). On sim time this timer reads the /clock messages instead, in the thread
// that receives them (roscpp's poll thread, which wakes for each one anyway to update
// ros::Time), and queues a tick in the node handle's callback queue only when one is due; on
// system time (the robot) it is a ros::Timer, which sleeps until it is due.

#include <ros/callback_queue_interface.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>

#include <functional>
#include <memory>
#include <mutex>

namespace haptic_exploration::nodes {

class RosTimeTimer {
 public:
  /// Called with the ROS time of the tick. On sim time that is the /clock message that made it
  /// due, which ros::Time::now() may not show yet (roscpp applies /clock on a thread of its own):
  /// what the tick stamps (the explorer's status, which the simulator's lockstep waits for) must
  /// use this time, or a tick can stamp an older time than the one it answers.
  using Callback = std::function<void(ros::Time now)>;

  RosTimeTimer();
  /// Stops the timer: no tick runs after this returns.
  ~RosTimeTimer();
  // The subscription calls back into this object.
  RosTimeTimer(const RosTimeTimer&) = delete;
  RosTimeTimer& operator=(const RosTimeTimer&) = delete;

  /// Calls `callback` every `period` of ROS time from now on, in `nh`'s callback queue (the
  /// queue a ros::Timer of `nh` would use). Ticks that fall due while the queue is busy wait in
  /// it, as ros::Timer's do; a clock that passes two due times at once queues two ticks, and
  /// after a leap of more than two periods one tick runs and the period starts over from that
  /// clock, as it does when sim time goes back (a restarted simulator or bag). Call once.
  void start(ros::NodeHandle& nh, ros::Duration period, Callback callback);

  /// No tick runs after this returns (one that is running finishes first, so not from inside a
  /// tick).
  void stop();

 private:
  struct Shared;
  class Tick;
  class ReadAtOnce;

  void onClock(const rosgraph_msgs::Clock::ConstPtr& msg);

  ros::Duration period_;
  std::shared_ptr<Shared> shared_;  // the callback, shared with the ticks in the node's queue
  ros::CallbackQueueInterface* node_queue_ = nullptr;
  std::unique_ptr<ReadAtOnce> read_at_once_;
  ros::Timer timer_;           // system time
  ros::Subscriber clock_sub_;  // sim time
  ros::Time last_clock_, next_due_;
};

}  // namespace haptic_exploration::nodes
