#pragma once
// /diagnostics of the stack's nodes (diagnostic_updater, as realsense2_camera and most ROS
// drivers publish them; rqt_runtime_monitor or `rostopic echo /diagnostics` show them): each
// sensor stream is a rate check (WARN below its minimum rate, ERROR with no message in the
// window) and a stamp-age check (WARN when stamps lag ROS time by more than max_stamp_age_s or
// lead it by more than 1 s), so a stale sensor shows there and not only in the log.

#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/update_functions.h>

#include <limits>
#include <string>

#include "haptic_exploration/common/field_list.hpp"

namespace haptic_exploration::nodes {

/// The bounds of every node's sensor checks (~diagnostics/...).
struct DiagnosticsSettings {
  double min_camera_rate_Hz = 2.0;   ///< the map's update rate (Table 2: mapping at 2 Hz)
  double min_bumper_rate_Hz = 20.0;  ///< the bumper servo's readings (simulated: 300 Hz)
  double max_stamp_age_s = 2.0;      ///< a reading older than this on arrival is stale
  /// A reading stamped further ahead of ROS time is dropped (a driver's or a clock's fault):
  /// fused, it would wait for a transform that never comes and hold up the readings behind it.
  double max_future_s = 5.0;
  std::string validate() const {
    if (!(min_camera_rate_Hz > 0.0) || !(min_bumper_rate_Hz > 0.0)) {
      return "min_camera_rate_Hz and min_bumper_rate_Hz must be > 0";
    }
    if (!(max_stamp_age_s > 0.0)) return "max_stamp_age_s must be > 0";
    if (!(max_future_s > 0.0)) return "max_future_s must be > 0";
    return {};
  }
};

template <class V>
void visitFields(V& v, DiagnosticsSettings& d) {
  v("min_camera_rate_Hz", d.min_camera_rate_Hz);
  v("min_bumper_rate_Hz", d.min_bumper_rate_Hz);
  v("max_stamp_age_s", d.max_stamp_age_s);
  v("max_future_s", d.max_future_s);
}

/// One sensor stream: its rate and the age of its stamps, as one diagnostic status.
class SensorDiagnostic {
 public:
  SensorDiagnostic(const std::string& name, double min_rate_Hz, double max_stamp_age_s,
                   double max_future_s = DiagnosticsSettings().max_future_s)
      : min_rate_Hz_(min_rate_Hz),
        max_future_s_(max_future_s),
        rate_(diagnostic_updater::FrequencyStatusParam(&min_rate_Hz_, &max_rate_Hz_, 0.1, 10),
              "rate"),
        age_(diagnostic_updater::TimeStampStatusParam(-1.0, max_stamp_age_s), "stamp age"),
        drops_("dropped",
               [this](diagnostic_updater::DiagnosticStatusWrapper& s) { reportDrops(s); }),
        task_(name) {
    task_.addTask(&rate_);
    task_.addTask(&age_);
    task_.addTask(&drops_);
  }
  SensorDiagnostic(const SensorDiagnostic&) = delete;
  SensorDiagnostic& operator=(const SensorDiagnostic&) = delete;

  /// A message arrived, stamped `stamp`.
  void tick(ros::Time stamp) {
    rate_.tick();
    age_.tick(stamp);
  }
  void addTo(diagnostic_updater::Updater& updater) { updater.add(task_); }

  /// Whether a reading stamped `stamp` may be used at ROS time `now`: one stamped more than
  /// max_future_s ahead is counted as dropped and false is returned (the caller warns, naming
  /// the topic and the stamp).
  bool acceptStamp(ros::Time stamp, ros::Time now) {
    if (now.isZero() || (stamp - now).toSec() <= max_future_s_) return true;
    ++dropped_future_;
    return false;
  }
  /// A reading dropped for its content (NaN, out of range, wrong size ...).
  void countBad() { ++dropped_bad_; }
  std::size_t dropped() const { return dropped_future_ + dropped_bad_; }

 private:
  // WARN while readings are being dropped (since the last report), OK otherwise.
  void reportDrops(diagnostic_updater::DiagnosticStatusWrapper& s) {
    const std::size_t total = dropped();
    if (total > reported_drops_) {
      s.summaryf(diagnostic_msgs::DiagnosticStatus::WARN,
                 "%zu readings dropped since the last report", total - reported_drops_);
    } else {
      s.summary(diagnostic_msgs::DiagnosticStatus::OK, "no reading dropped");
    }
    reported_drops_ = total;
    s.add("dropped: stamped in the future", dropped_future_);
    s.add("dropped: bad content", dropped_bad_);
  }

  double min_rate_Hz_;
  double max_future_s_;
  std::size_t dropped_future_ = 0, dropped_bad_ = 0, reported_drops_ = 0;
  double max_rate_Hz_ = std::numeric_limits<double>::infinity();
  diagnostic_updater::FrequencyStatus rate_;
  diagnostic_updater::TimeStampStatus age_;
  diagnostic_updater::FunctionDiagnosticTask drops_;
  diagnostic_updater::CompositeDiagnosticTask task_;
};

}  // namespace haptic_exploration::nodes
