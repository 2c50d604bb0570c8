// haptic_fuser: bumper servo torque (/bumper/joint_states effort) -> calibrated force
// (Table 4 calibration, bumper/force) -> per-cell Kalman fusion (eq. 9) at the bumper pose from
// tf. Publishes the fused haptic layers as changed tiles (~haptic_updates); ~save, ~load and
// ~reset the haptic map. Warns when the bumper stops talking (learning then pauses).

#include <geometry_msgs/WrenchStamped.h>
#include <haptic_exploration/LoadFile.h>
#include <haptic_exploration/SaveFile.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <memory>
#include <optional>
#include <pluginlib/class_list_macros.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "conversions.hpp"
#include "haptic_exploration/common/atomic_file.hpp"
#include "haptic_exploration/haptic/bumper_calibration.hpp"
#include "node_settings.hpp"
#include "nodelet_base.hpp"
#include "ros_time_timer.hpp"
#include "sensor_diagnostics.hpp"
#include "service_reply.hpp"
#include "tile_publisher.hpp"
#include "time_jump.hpp"

namespace haptic_exploration::nodes {

class HapticFuserNode {
  const std::string name_;      // nodeName(): first in each log line
  CallbackGuard guard_{name_};  // no exception leaves a callback

 public:
  /// @throw std::invalid_argument for a bad calibration table.
  HapticFuserNode(ros::NodeHandle nh, ros::NodeHandle pnh, HapticFuserSettings config)
      : name_(nodeName(pnh)),
        nh_(nh),
        pnh_(pnh),
        config_(std::move(config)),
        calibration_(config_.calibration.build()),
        haptic_(config_.haptic),
        tiles_(pnh_, "haptic_updates", config_.map_frame, config_.tile_size,
               config_.full_update_period_s),
        tf_listener_(tf_buffer_),
        diagnostics_(nh_, pnh_, pnh_.getNamespace()),  // names "<node>: <task>"
        joint_diagnostic_("bumper joint states", config_.diagnostics.min_bumper_rate_Hz,
                          config_.diagnostics.max_stamp_age_s, config_.diagnostics.max_future_s) {
    diagnostics_.setHardwareID("haptic_exploration");
    joint_diagnostic_.addTo(diagnostics_);
    guard_.addTo(diagnostics_);
    diagnostics_.add("bumper pose", [this](diagnostic_updater::DiagnosticStatusWrapper& s) {
      std::string error;
      if (tf_buffer_.canTransform(config_.map_frame, config_.robot.bumper_frame, ros::Time(0),
                                  &error)) {
        s.summaryf(diagnostic_msgs::DiagnosticStatus::OK, "%s <- %s known",
                   config_.map_frame.c_str(), config_.robot.bumper_frame.c_str());
      } else {
        s.summaryf(diagnostic_msgs::DiagnosticStatus::ERROR, "no transform %s <- %s: %s",
                   config_.map_frame.c_str(), config_.robot.bumper_frame.c_str(), error.c_str());
      }
      s.add("haptic cells", haptic_.size());
      s.add("readings dropped (no transform)", dropped_without_tf_);
    });
    force_pub_ = nh_.advertise<geometry_msgs::WrenchStamped>("bumper/force", 300);  // 1 s at 300 Hz
    joint_sub_ = subscribeGuarded(nh_, "bumper/joint_states", 300, guard_,
                                  &HapticFuserNode::onJointState, this);
    save_srv_ = pnh_.advertiseService("save", &HapticFuserNode::onSave, this);
    load_srv_ = pnh_.advertiseService("load", &HapticFuserNode::onLoad, this);
    reset_srv_ = pnh_.advertiseService("reset", &HapticFuserNode::onReset, this);
    update_timer_.start(nh_, ros::Duration(1.0 / config_.update_rate_Hz), [this](ros::Time now) {
      guard_.run("publishUpdate", [&] { publishUpdate(now); });
    });
    // Bumper silence is a wall-clock matter: a stopped simulator stops sim time too.
    watchdog_ = nh_.createWallTimer(ros::WallDuration(config_.bumper_timeout_s),
                                    [this](const ros::WallTimerEvent&) {
                                      guard_.run("checkBumper", [this] { checkBumper(); });
                                    });
  }

 private:
  // Every reading gives a force at once; its fusion waits until tf knows map <- bumper at its
  // stamp (JointState carries no frame, so tf2_ros::MessageFilter cannot do the waiting).
  void onJointState(const sensor_msgs::JointState::ConstPtr& msg) {
    joint_diagnostic_.tick(msg->header.stamp);
    const ros::Time now = ros::Time::now();
    if (!joint_diagnostic_.acceptStamp(msg->header.stamp, now)) {
      // Queued, it would wait for a transform that never comes and hold up every reading
      // behind it.
      NODE_WARN_THROTTLE(5.0, name_, "%s: reading stamped %.3f s dropped, %.1f s ahead of ROS time",
                         joint_sub_.getTopic().c_str(), msg->header.stamp.toSec(),
                         (msg->header.stamp - now).toSec());
      return;
    }
    const auto it = std::find(msg->name.begin(), msg->name.end(), config_.robot.bumper_joint);
    const auto i = static_cast<std::size_t>(it - msg->name.begin());
    if (it == msg->name.end()) {
      NODE_WARN_THROTTLE(30.0, name_, "%s: a message without the joint '%s' (robot/bumper_joint)",
                         joint_sub_.getTopic().c_str(), config_.robot.bumper_joint.c_str());
      return;
    }
    last_reading_wall_ = ros::WallTime::now();
    if (i >= msg->effort.size() || !std::isfinite(msg->effort[i])) {
      joint_diagnostic_.countBad();
      NODE_WARN_THROTTLE(10.0, name_, "%s: no finite effort for '%s' (reading dropped)",
                         joint_sub_.getTopic().c_str(), config_.robot.bumper_joint.c_str());
      return;
    }
    // Far beyond the calibration's last torque (Table 4: 10 N m, the "rigid" limit) no servo
    // reads: a driver fault, not a push.
    const double effort = msg->effort[i];
    if (effort > kMaxEffortOverCalibration * calibration_.maxTorqueNm()) {
      joint_diagnostic_.countBad();
      NODE_WARN_THROTTLE(10.0, name_,
                         "%s: effort %g N m for '%s' is beyond %g x the calibration's last torque "
                         "(%g N m): reading dropped",
                         joint_sub_.getTopic().c_str(), effort, config_.robot.bumper_joint.c_str(),
                         kMaxEffortOverCalibration, calibration_.maxTorqueNm());
      return;
    }
    // A torque pulling the plate forward is no push: the force is then 0.
    const double force = calibration_.force(std::max(0.0, effort));
    geometry_msgs::WrenchStamped wrench;
    wrench.header.stamp = msg->header.stamp;
    wrench.header.frame_id = config_.robot.bumper_frame;
    wrench.wrench.force.x = force;  // the force needed to push on, along the bumper's x
    force_pub_.publish(wrench);
    if (force >= config_.min_contact_force_N) pending_.push_back({msg->header.stamp, force});
    fusePending();
  }

  void fusePending() {
    while (!pending_.empty()) {
      const auto [stamp, force] = pending_.front();
      if (!tf_buffer_.canTransform(config_.map_frame, config_.robot.bumper_frame, stamp)) {
        const ros::Time newest = pending_.back().first;
        if ((newest - stamp).toSec() < kMaxWait_s) return;  // wait for tf to catch up
        ++dropped_without_tf_;
        NODE_WARN_THROTTLE(5.0, name_, "reading dropped, no transform %s <- %s at %.3f s",
                           config_.map_frame.c_str(), config_.robot.bumper_frame.c_str(),
                           stamp.toSec());
      } else {
        const Eigen::Isometry3d T_map_bumper = toIsometry(
            tf_buffer_.lookupTransform(config_.map_frame, config_.robot.bumper_frame, stamp)
                .transform);
        haptic_.addReading(T_map_bumper, force, stamp.toSec());
      }
      pending_.pop_front();
    }
  }

  void publishUpdate(ros::Time now) {
    diagnostics_.update();  // at its ~diagnostic_period (1 s)
    // A simulator restart sends the ROS clock back: start over with an empty haptic map.
    if (time_jump_.jumpedBack(now)) {
      NODE_WARN(name_, "time jumped back to %.3f s, clearing the haptic map", now.toSec());
      haptic_.clear();
      tiles_.reset();
      pending_.clear();
      tf_buffer_.clear();
    }
    for (const CellIndex c : haptic_.takeChangedCells()) tiles_.markDirty(c);
    const int n = tiles_.tileSize();
    auto haptic_value = [&](double HapticCell::*field) {
      return [this, field](CellIndex c) {
        const HapticCell* cell = haptic_.find(c);
        return cell ? static_cast<float>(cell->*field) : std::numeric_limits<float>::quiet_NaN();
      };
    };
    TileEncoder encoder(n);
    encoder.cellLayer(&ElevationTile::haptic_force_n, haptic_value(&HapticCell::force_N))
        .cellLayer(&ElevationTile::haptic_variance_n2, haptic_value(&HapticCell::variance));
    auto encode = [&](CellIndex origin) -> std::optional<ElevationTile> {
      ElevationTile tile = encoder.encode(origin);
      const bool any = std::any_of(tile.haptic_force_n.begin(), tile.haptic_force_n.end(),
                                   [](float f) { return !std::isnan(f); });
      return any ? std::optional<ElevationTile>(std::move(tile)) : std::nullopt;
    };
    auto all_tiles = [&] {
      std::set<std::pair<int, int>> origins;
      haptic_.forEachCell([&](CellIndex c, const HapticCell&) {
        const CellIndex o = tileOrigin(c, n);
        origins.insert({o.y, o.x});
      });
      std::vector<CellIndex> out;
      for (const auto& [y, x] : origins) out.push_back(CellIndex{x, y});
      return out;
    };
    tiles_.publish(now, config_.haptic.cell_size_m, encode, all_tiles);
  }

  void checkBumper() {
    const double silent_s = (ros::WallTime::now() - last_reading_wall_).toSec();
    if (silent_s > config_.bumper_timeout_s) {
      NODE_WARN_THROTTLE(10.0, name_,
                         "no bumper reading for %.1f s (wall): haptic "
                         "learning is paused until the bumper is back",
                         silent_s);
    }
  }

  bool onSave(SaveFile::Request& req, SaveFile::Response& res) {
    return replyWith(res, [&] {
      std::ostringstream text;
      haptic_.save(text);
      writeFileAtomically(req.path, text.str());  // the old file survives any failure
      return std::to_string(haptic_.size()) + " cells written to " + req.path;
    });
  }

  bool onLoad(LoadFile::Request& req, LoadFile::Response& res) {
    return replyWith(res, [&] {
      // Names the path; refuses a directory, an empty file or content after the last cell.
      haptic_ = HapticMap::loadFile(req.path, config_.haptic);  // untouched if this throws
      tiles_.requestFull();
      return std::to_string(haptic_.size()) + " cells read from " + req.path;
    });
  }

  bool onReset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    haptic_.clear();
    tiles_.reset();
    res.success = true;
    res.message = "haptic map cleared";
    return true;
  }

  ros::NodeHandle nh_, pnh_;
  HapticFuserSettings config_;
  BumperCalibration calibration_;
  HapticMap haptic_;
  TileUpdatePublisher tiles_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  diagnostic_updater::Updater diagnostics_;
  SensorDiagnostic joint_diagnostic_;
  std::size_t dropped_without_tf_ = 0;
  ros::Subscriber joint_sub_;
  static constexpr double kMaxWait_s = 1.0;  ///< how long a reading may wait for its transform
  static constexpr double kMaxEffortOverCalibration = 10.0;  ///< efforts beyond are faults
  std::deque<std::pair<ros::Time, double>> pending_;
  ros::Publisher force_pub_;
  ros::ServiceServer save_srv_, load_srv_, reset_srv_;
  RosTimeTimer update_timer_;
  ros::WallTimer watchdog_;
  ros::WallTime last_reading_wall_ = ros::WallTime::now();
  TimeJumpDetector time_jump_;
};

class HapticFuser : public SettingsNodelet<HapticFuserSettings, HapticFuserNode> {};

}  // namespace haptic_exploration::nodes

PLUGINLIB_EXPORT_CLASS(haptic_exploration::nodes::HapticFuser, nodelet::Nodelet)
