#pragma once
// Sim time jumping back (a restarted simulator or bag): nodes drop their state and start over.

#include <ros/time.h>

namespace haptic_exploration::nodes {

class TimeJumpDetector {
 public:
  /// tolerance_s: how far back a stamp may be before it counts as a jump (message reordering).
  explicit TimeJumpDetector(double tolerance_s = 1.0) : tolerance_s_(tolerance_s) {}
  /// True when `stamp` lies more than the tolerance before the latest stamp seen; the latest
  /// stamp then restarts from `stamp`.
  bool jumpedBack(ros::Time stamp) {
    const bool jumped = has_last_ && (last_ - stamp).toSec() > tolerance_s_;
    if (jumped || !has_last_ || stamp > last_) last_ = stamp;
    has_last_ = true;
    return jumped;
  }
  void reset() { has_last_ = false; }

 private:
  double tolerance_s_;
  ros::Time last_;
  bool has_last_ = false;
};

}  // namespace haptic_exploration::nodes
