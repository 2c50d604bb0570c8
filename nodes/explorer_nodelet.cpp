// explorer: the escape-mission facade (haptic_exploration::Explorer: terrain model, Alg. 2,
// reflexes, path following) between the sensors and cmd_vel. Camera frames (camera_input.hpp:
// cloud or aligned depth) wait for tf in a tf2_ros::MessageFilter; calibrated bumper forces come
// from the haptic_fuser (bumper/force).
// Publishes cmd_vel, ~status, ~path, ~goal, ~candidates, and the facade's layers as changed tiles
// (~map_updates) plus ~map_cloud / ~traversability for rviz. Services ~start ~pause ~resume
// ~stop ~reset ~return_home (and move_base_simple/goal: drive to an operator's goal, then
// pause), ~save_map ~load_map (the elevation map), ~save_state ~load_state (map, haptic
// cells and training set: a restarted stack resumes). t_trav, F_trav and I_thr are applied live
// from dynamic_reconfigure. A camera that stops (no cloud for camera_timeout_s, wall clock)
// stops the robot; a bumper that stops pauses learning; both show in ~status.

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <geometry_msgs/WrenchStamped.h>
#include <haptic_exploration/ExplorerConfig.h>
#include <haptic_exploration/LoadFile.h>
#include <haptic_exploration/MissionStatus.h>
#include <haptic_exploration/SaveFile.h>
#include <message_filters/subscriber.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/message_filter.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <optional>
#include <pluginlib/class_list_macros.hpp>
#include <string>
#include <tuple>
#include <utility>

#include "camera_input.hpp"
#include "command_gate.hpp"
#include "conversions.hpp"
#include "map_view.hpp"
#include "mission_reporter.hpp"
#include "node_settings.hpp"
#include "nodelet_base.hpp"
#include "occupancy_grid_publisher.hpp"
#include "ros_time_timer.hpp"
#include "sensor_diagnostics.hpp"
#include "service_reply.hpp"
#include "tile_publisher.hpp"
#include "time_jump.hpp"

namespace haptic_exploration::nodes {

class ExplorerNode {
  const std::string name_;      // nodeName(): first in each log line
  CallbackGuard guard_{name_};  // no exception leaves a callback

 public:
  ExplorerNode(ros::NodeHandle nh, ros::NodeHandle pnh, ExplorerSettings config)
      : name_(nodeName(pnh)),
        nh_(nh),
        pnh_(pnh),
        config_(std::move(config)),
        explorer_(withLearning(config_)),
        tiles_(pnh_, "map_updates", config_.map_frame, config_.tile_size,
               config_.full_update_period_s),
        tf_listener_(tf_buffer_),
        traversability_(pnh_, "traversability"),
        diagnostics_(nh_, pnh_, pnh_.getNamespace()),  // names "<node>: <task>"
        camera_diagnostic_("camera", config_.diagnostics.min_camera_rate_Hz,
                           config_.diagnostics.max_stamp_age_s, config_.diagnostics.max_future_s),
        force_diagnostic_("bumper force", config_.diagnostics.min_bumper_rate_Hz,
                          config_.diagnostics.max_stamp_age_s, config_.diagnostics.max_future_s),
        reconfigure_(pnh_) {
    applyStartMode();
    startDiagnostics();
    cmd_pub_ = nh_.advertise<geometry_msgs::Twist>("cmd_vel", 10);
    status_pub_ = pnh_.advertise<MissionStatus>("status", 10);
    path_pub_ = pnh_.advertise<nav_msgs::Path>("path", 1, true);
    goal_pub_ = pnh_.advertise<geometry_msgs::PoseStamped>("goal", 1, true);
    candidates_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("candidates", 1, true);
    cloud_pub_ = pnh_.advertise<sensor_msgs::PointCloud2>("map_cloud", 1);
    camera_ = std::make_unique<CameraInput>(
        nh_, tf_buffer_, config_.map_frame, config_.camera_input, config_.cloud_queue_size, name_,
        config_.explorer.terrain.map,
        [this](const CameraFrame& f) { guard_.run("camera frame", [&] { onCameraFrame(f); }); });
    force_sub_.subscribe(nh_, "bumper/force", 100);
    force_filter_ = std::make_unique<tf2_ros::MessageFilter<geometry_msgs::WrenchStamped>>(
        force_sub_, tf_buffer_, config_.map_frame, 300, nh_);
    force_filter_->registerCallback([this](const geometry_msgs::WrenchStamped::ConstPtr& msg) {
      guard_.run("bumper/force", [&] { onForce(msg); });
    });
    // rviz's "2D Nav Goal" (and move_base's simple goal topic): drive there, then pause.
    goal_sub_ = subscribeGuarded(nh_, "move_base_simple/goal", 1, guard_,
                                 &ExplorerNode::onOperatorGoal, this);
    auto trigger = [this](const char* name, void (ExplorerNode::*action)()) {
      return pnh_.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
          name,
          [this, name, action](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
            (this->*action)();
            res.success = true;
            res.message = std::string(name) + ": " + toString(explorer_.status().state);
            return true;
          });
    };
    services_ = {trigger("start", &ExplorerNode::start),
                 trigger("pause", &ExplorerNode::pause),
                 trigger("resume", &ExplorerNode::start),
                 trigger("stop", &ExplorerNode::stop),
                 trigger("reset", &ExplorerNode::reset),
                 pnh_.advertiseService("return_home", &ExplorerNode::onReturnHome, this),
                 pnh_.advertiseService("save_map", &ExplorerNode::onSave, this),
                 pnh_.advertiseService("load_map", &ExplorerNode::onLoad, this),
                 pnh_.advertiseService("save_state", &ExplorerNode::onSaveState, this),
                 pnh_.advertiseService("load_state", &ExplorerNode::onLoadState, this)};
    control_timer_.start(nh_, ros::Duration(1.0 / config_.control_rate_Hz),
                         [this](ros::Time now) { guard_.run("control", [&] { control(now); }); });
    map_timer_.start(nh_, ros::Duration(1.0 / config_.map_rate_Hz),
                     [this](ros::Time now) { guard_.run("publishMap", [&] { publishMap(now); }); });
    startReconfigure();
  }

  // A node shut down before its mission ended still leaves its report ("shutdown").
  ~ExplorerNode() {
    if (reporter_) reporter_->finishOnShutdown(explorer_);
  }

  /// With a reporter (~report/dir set) the node records the mission, writes the report when it
  /// ends and then shuts ROS down, which ends the launch (the explorer is required there).
  void setReporter(std::unique_ptr<MissionReporter> reporter) { reporter_ = std::move(reporter); }

  using DynamicConfig = haptic_exploration::ExplorerConfig;
  /// The dynamic_reconfigure parameters (cfg/Explorer.cfg) and the fields they set.
  static std::vector<Tunable<ExplorerSettings, DynamicConfig>> tunables() {
    return {{"t_trav_m", &DynamicConfig::t_trav_m,
             [](ExplorerSettings& s) -> double& { return s.explorer.thresholds.t_trav_m; }},
            {"f_trav_N", &DynamicConfig::f_trav_N,
             [](ExplorerSettings& s) -> double& { return s.explorer.thresholds.f_trav_N; }},
            {"i_thr_nat", &DynamicConfig::i_thr_nat,
             [](ExplorerSettings& s) -> double& { return s.explorer.thresholds.i_thr_nat; }},
            {"max_linear_mps", &DynamicConfig::max_linear_mps,
             [](ExplorerSettings& s) -> double& { return s.max_linear_mps; }},
            {"max_angular_radps", &DynamicConfig::max_angular_radps,
             [](ExplorerSettings& s) -> double& { return s.max_angular_radps; }}};
  }

 private:
  static ExplorerParams withLearning(const ExplorerSettings& c) {
    ExplorerParams p = c.explorer;
    p.terrain.learning_enabled = c.learning;
    return p;
  }

  void startDiagnostics() {
    diagnostics_.setHardwareID("haptic_exploration");
    camera_diagnostic_.addTo(diagnostics_);
    guard_.addTo(diagnostics_);
    force_diagnostic_.addTo(diagnostics_);
    diagnostics_.add("robot pose", [this](diagnostic_updater::DiagnosticStatusWrapper& s) {
      std::string error;
      if (tf_buffer_.canTransform(config_.map_frame, config_.robot.base_frame, ros::Time(0),
                                  &error)) {
        s.summaryf(diagnostic_msgs::DiagnosticStatus::OK, "%s <- %s known",
                   config_.map_frame.c_str(), config_.robot.base_frame.c_str());
      } else {
        s.summaryf(diagnostic_msgs::DiagnosticStatus::ERROR, "no transform %s <- %s: %s",
                   config_.map_frame.c_str(), config_.robot.base_frame.c_str(), error.c_str());
      }
    });
    diagnostics_.add("mission", [this](diagnostic_updater::DiagnosticStatusWrapper& s) {
      const ExplorerStatus& st = explorer_.status();
      const bool sensors_ok = st.camera_alive && st.bumper_alive;
      s.summaryf(sensors_ok ? diagnostic_msgs::DiagnosticStatus::OK
                            : diagnostic_msgs::DiagnosticStatus::WARN,
                 "%s%s", toString(st.state),
                 !st.camera_alive   ? ", camera stopped: standing still"
                 : !st.bumper_alive ? ", bumper stopped: learning paused"
                                    : "");
      s.add("observed area [m^2]", st.observed_area_m2);
      s.add("haptic readings", st.haptic_readings);
      s.add("haptic cells", st.haptic_cells);
      s.add("training samples", st.training_samples);
      s.add("decisions", st.decisions);
      s.add("camera frames dropped", camera_->droppedFrames());
    });
  }

  bool onReturnHome(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    std::optional<Eigen::Vector2d> home = explorer_.startPosition();
    if (config_.home_xy_m.size() == 2) {
      home = Eigen::Vector2d(config_.home_xy_m[0], config_.home_xy_m[1]);
    }
    res.success = false;
    res.message = "return_home: the mission has not started, so there is no start pose";
    if (home) std::tie(res.success, res.message) = goTo(*home, "return_home");
    return true;
  }

  void onOperatorGoal(const geometry_msgs::PoseStamped::ConstPtr& msg) {
    try {
      const Eigen::Isometry3d T_map_goal =
          transformAt(msg->header.frame_id, ros::Time(0)) * toIsometry(msg->pose);
      const auto [ok, message] = goTo(T_map_goal.translation().head<2>(), "move_base_simple/goal");
      if (!ok) NODE_WARN(name_, "%s", message.c_str());
    } catch (const std::exception& e) {
      NODE_WARN(name_, "move_base_simple/goal ignored: %s", e.what());
    }
  }

  // The information gain's line of sight starts at the camera: its height above the floor is
  // base_height_m plus the camera's height in base_link as tf has it (the mount robot_frames
  // publishes, or a URDF's), once per node.
  void takeCameraHeightFromTf(const CameraFrame& frame) {
    try {
      const Eigen::Isometry3d T_base_sensor = toIsometry(
          tf_buffer_.lookupTransform(config_.robot.base_frame, frame.frame_id, frame.stamp)
              .transform);
      const double height = config_.robot.base_height_m + T_base_sensor.translation().z();
      const double configured = config_.explorer.terrain.information_gain.camera_height_m;
      camera_height_from_tf_ = true;
      if (std::abs(height - configured) > 0.005) {
        explorer_.setCameraHeight(height);
        config_.explorer.terrain.information_gain.camera_height_m = height;  // kept by ~reset
        NODE_INFO(name_, "camera %.3f m above the floor from tf (robot description: %.3f m)",
                  height, configured);
      }
    } catch (const std::exception& e) {
      NODE_WARN_THROTTLE(10.0, name_, "camera height not from tf yet: %s", e.what());
    }
  }

  // The facade drives there with the mission's planner; ~status says how it goes.
  std::pair<bool, std::string> goTo(const Eigen::Vector2d& goal, const char* what) {
    try {
      explorer_.goTo(goal);
      const std::string message = std::string(what) + ": " + explorer_.status().detail;
      NODE_INFO(name_, "%s", message.c_str());
      return {true, message};
    } catch (const std::exception& e) {
      return {false, std::string(what) + " refused: " + e.what()};
    }
  }

  // A new facade waits for ~start unless autostart; a replay's never drives.
  void applyStartMode() {
    if (!config_.autostart) explorer_.pause();
    if (config_.replay) explorer_.setPassive(true);
  }

  void start() { explorer_.resume(); }
  void pause() { explorer_.pause(); }
  void stop() {
    explorer_.stop();
    publishCommand(geometry_msgs::Twist());
  }
  // Through the gate: while not running, one zero and then silence.
  void publishCommand(const geometry_msgs::Twist& twist) {
    const bool driving = explorer_.status().state == ExplorerState::kRunning;
    if (const auto out = command_gate_.next(driving, twist)) cmd_pub_.publish(*out);
  }
  void reset() {
    explorer_ = haptic_exploration::Explorer(
        withLearning(config_));  // thresholds changed at run time apply here
    applyStartMode();
    tiles_.reset();
    view_.clear();
    start_stamp_ = ros::Time();
    if (reporter_) reporter_->reset();
  }

  void startReconfigure() {
    reconfigure_.start(config_, tunables(), [this](DynamicConfig& c) {
      config_.max_linear_mps = c.max_linear_mps;  // live: the node clamps cmd_vel
      config_.max_angular_radps = c.max_angular_radps;
      const MissionThresholds old = explorer_.thresholds();
      if (old.t_trav_m == c.t_trav_m && old.f_trav_N == c.f_trav_N &&
          old.i_thr_nat == c.i_thr_nat) {
        return;
      }
      try {
        // Live: the map, the haptic cells and the training set stay; the layers and the goal
        // are recomputed with the new values.
        const MissionThresholds applied{c.t_trav_m, c.f_trav_N, c.i_thr_nat};
        explorer_.setThresholds(applied);
        config_.explorer = withThresholds(config_.explorer, applied);  // a ~reset starts here
        NODE_INFO(name_, "t_trav %.3f m, F_trav %.2f N, I_thr %.3f nat applied", c.t_trav_m,
                  c.f_trav_N, c.i_thr_nat);
      } catch (const std::invalid_argument& e) {
        NODE_WARN(name_,
                  "thresholds refused (%s); keeping t_trav %.3f m, F_trav %.2f N, "
                  "I_thr %.3f nat",
                  e.what(), old.t_trav_m, old.f_trav_N, old.i_thr_nat);
        c.t_trav_m = old.t_trav_m;  // dynamic_reconfigure shows the values in force
        c.f_trav_N = old.f_trav_N;
        c.i_thr_nat = old.i_thr_nat;
      }
    });
  }

  // A frame with at least one valid point: the camera is alive (an all-invalid cloud is not).
  void onCameraFrame(const CameraFrame& frame) {
    last_cloud_wall_ = ros::WallTime::now();
    camera_diagnostic_.tick(frame.stamp);
    if (!camera_height_from_tf_) takeCameraHeightFromTf(frame);
    try {
      explorer_.addCloud(frame.T_map_sensor, frame.cloud_sensor, frame.stamp.toSec());
      if (reporter_) reporter_->countCloud();
    } catch (const std::exception& e) {
      NODE_WARN_THROTTLE(5.0, name_, "cloud dropped: %s", e.what());
    }
  }

  void onForce(const geometry_msgs::WrenchStamped::ConstPtr& msg) {
    if (!force_diagnostic_.acceptStamp(msg->header.stamp, ros::Time::now())) {
      NODE_WARN_THROTTLE(5.0, name_,
                         "bumper/force stamped %.3f s dropped: %.1f s ahead of ROS time",
                         msg->header.stamp.toSec(), (msg->header.stamp - ros::Time::now()).toSec());
      return;
    }
    try {
      explorer_.addBumperForce(transformAt(msg->header.frame_id, msg->header.stamp),
                               msg->wrench.force.x, msg->header.stamp.toSec());
      last_force_wall_ = ros::WallTime::now();
      force_diagnostic_.tick(msg->header.stamp);
      if (reporter_) reporter_->countForce();
    } catch (const std::exception& e) {
      NODE_WARN_THROTTLE(5.0, name_, "bumper force dropped: %s", e.what());
    }
  }

  Eigen::Isometry3d transformAt(const std::string& frame, ros::Time stamp) const {
    return toIsometry(tf_buffer_.lookupTransform(config_.map_frame, frame, stamp).transform);
  }

  // A simulator restart sends the ROS clock back: the mission starts over with an empty map.
  // (Message stamps are not watched: when the stack lags a fast simulation they arrive late.)
  void checkTime(ros::Time stamp) {
    if (time_jump_.jumpedBack(stamp)) {
      NODE_WARN(name_, "time jumped back to %.3f s, resetting the mission", stamp.toSec());
      reset();
      tf_buffer_.clear();
    }
  }

  void control(ros::Time now) {
    if (now.isZero()) return;  // no /clock yet
    checkTime(now);
    if (start_stamp_.isZero()) start_stamp_ = now;
    watchSensors();
    geometry_msgs::Twist twist;
    std::optional<Eigen::Vector2d> robot_map;
    try {
      const Eigen::Isometry3d T_map_base = transformAt(config_.robot.base_frame, ros::Time(0));
      robot_map = T_map_base.translation().head<2>();
      const VelocityCommand cmd = explorer_.update(T_map_base, now.toSec());
      twist.linear.x = std::clamp(cmd.vx_mps, -config_.max_linear_mps, config_.max_linear_mps);
      twist.linear.y = std::clamp(cmd.vy_mps, -config_.max_linear_mps, config_.max_linear_mps);
      twist.angular.z =
          std::clamp(cmd.yaw_rate_rps, -config_.max_angular_radps, config_.max_angular_radps);
    } catch (const tf2::TransformException& e) {
      NODE_WARN_THROTTLE(5.0, name_, "no robot pose (%s): standing still", e.what());
    }
    publishCommand(twist);
    publishStatus(now);
    diagnostics_.update();  // at its ~diagnostic_period (1 s)
    if (explorer_.status().decisions != published_decisions_) {
      published_decisions_ = explorer_.status().decisions;
      publishDecision(now);
    }
    if (reporter_ && !reporter_->written() &&
        reporter_->update(explorer_, robot_map, now.toSec())) {
      cmd_pub_.publish(geometry_msgs::Twist());
      ros::requestShutdown();  // the mission is over: the launch ends with this required node
    }
  }

  // Sensor liveness on the wall clock (a simulation that runs slower or faster than real time
  // must not look like a dead sensor), handed to the facade, which defines what follows.
  void watchSensors() {
    const ros::WallTime wall = ros::WallTime::now();
    camera_silent_s_ = (wall - last_cloud_wall_).toSec();
    bumper_silent_s_ = (wall - last_force_wall_).toSec();
    SensorHealth health;
    health.camera_alive = camera_silent_s_ <= config_.camera_timeout_s;
    health.bumper_alive = bumper_silent_s_ <= config_.bumper_timeout_s;
    const SensorHealth before = explorer_.sensorHealth();
    if (!health.camera_alive) {
      NODE_WARN_THROTTLE(10.0, name_,
                         "no cloud for %.0f s (wall): standing still until clouds "
                         "come back",
                         camera_silent_s_);
    } else if (!before.camera_alive) {
      NODE_INFO(name_, "clouds are back, moving on");
    }
    if (!health.bumper_alive) {
      NODE_WARN_THROTTLE(10.0, name_,
                         "no bumper force for %.0f s (wall): learning pauses, "
                         "exploration goes on",
                         bumper_silent_s_);
    } else if (!before.bumper_alive) {
      NODE_INFO(name_, "bumper forces are back, learning resumes");
    }
    explorer_.setSensorHealth(health);
  }

  void publishStatus(ros::Time now) {
    std_msgs::Header header;
    header.stamp = now;
    header.frame_id = config_.map_frame;
    StatusContext context;
    context.mission_time_s = (now - start_stamp_).toSec();
    context.candidate_goals = explorer_.lastDecision().candidates.size();
    context.camera_silent_s = camera_silent_s_;
    context.bumper_silent_s = bumper_silent_s_;
    status_pub_.publish(toMissionStatus(explorer_.status(), context, header));
  }

  void publishDecision(ros::Time now) {
    std_msgs::Header header;
    header.stamp = now;
    header.frame_id = config_.map_frame;
    path_pub_.publish(toPathMsg(explorer_.path(), header));
    const ExplorerStatus& s = explorer_.status();
    if (s.has_goal) goal_pub_.publish(toPoseStampedMsg(s.goal_map, header));
    const ExplorationDecision& decision = explorer_.lastDecision();
    candidates_pub_.publish(toCandidateMarkers(
        decision.candidates, explorer_.terrain().layersWithoutInformationGain().resolution_m,
        toString(decision.reason), header));
  }

  // Tiles are cut from the facade's dense layers; the publisher sends those that changed.
  void publishMap(ros::Time now) {
    // The tiles carry no information-gain layer: reading the layers without it spares the
    // field's computation after every map change (the explorer computes it when it decides).
    const TerrainLayers& L = explorer_.terrain().layersWithoutInformationGain();
    if (L.elevation.empty()) return;
    const int n = config_.tile_size;
    const CellIndex lo = L.elevation.origin();
    const CellIndex hi{lo.x + L.elevation.width() - 1, lo.y + L.elevation.height() - 1};
    GridLayer<float> traversable(L.traversable.origin(), L.traversable.width(),
                                 L.traversable.height());
    for (std::size_t i = 0; i < traversable.size(); ++i) {
      traversable.data()[i] = static_cast<float>(L.traversable.data()[i]);
    }
    TileEncoder encoder(n);
    encoder.floatLayer(&ElevationTile::elevation_m, &L.elevation)
        .colorLayer(&L.color)
        .geomLayer(&ElevationTile::p_geom, &L.geometric)
        .floatLayer(&ElevationTile::traversability, &traversable)
        .floatLayer(&ElevationTile::predicted_force_n, &L.predicted_force)
        .floatLayer(&ElevationTile::entropy_nat, &L.predicted_entropy)
        .floatLayer(&ElevationTile::haptic_force_n, &L.haptic_force);
    std::map<CellIndex, ElevationTile, Less> tiles;
    for (const CellIndex origin : tilesInBox(lo, hi, n)) {
      ElevationTile tile = encoder.encode(origin);
      if (std::all_of(tile.elevation_m.begin(), tile.elevation_m.end(),
                      [](float h) { return std::isnan(h); })) {
        continue;
      }
      tiles_.markDirty(origin);  // the publisher sends it only if it changed significantly
      tiles.emplace(origin, std::move(tile));
    }
    auto encode = [&](CellIndex origin) -> std::optional<ElevationTile> {
      const auto it = tiles.find(origin);
      return it == tiles.end() ? std::nullopt : std::optional<ElevationTile>(it->second);
    };
    auto all_tiles = [&] {
      std::vector<CellIndex> origins;
      for (const auto& kv : tiles) origins.push_back(kv.first);
      return origins;
    };
    const auto update = tiles_.publish(now, L.resolution_m, encode, all_tiles);
    if (update) view_.geometry.apply(*update);
    std_msgs::Header header;
    header.stamp = now;
    header.frame_id = config_.map_frame;
    if (cloud_pub_.getNumSubscribers() > 0) {
      cloud_pub_.publish(boost::make_shared<sensor_msgs::PointCloud2>(view_.toCloud(header)));
    }
    traversability_.publish(view_.toOccupancyGrid(header));
  }

  // ~save_map / ~load_map are ~save_state / ~load_state: the explorer's map never changes
  // without its haptic cells and training set, so a map alone is neither written nor read (the
  // map file is still the elevation_mapper's format, so its ~load_map reads it).
  bool onSave(SaveFile::Request& req, SaveFile::Response& res) { return onSaveState(req, res); }

  bool onLoad(LoadFile::Request& req, LoadFile::Response& res) { return onLoadState(req, res); }

  bool onSaveState(SaveFile::Request& req, SaveFile::Response& res) {
    return replyWith(res, [&] {
      explorer_.saveState(req.path);
      return "map written to " + req.path + ", haptic cells and training set to " +
             TerrainModel::hapticStatePath(req.path);
    });
  }

  bool onLoadState(LoadFile::Request& req, LoadFile::Response& res) {
    return replyWith(res, [&] {
      explorer_.loadState(req.path);  // nothing is replaced if this throws
      tiles_.requestFull();
      const ExplorerStatus& s = explorer_.status();
      return "resumed from " + req.path + ": " + std::to_string(s.haptic_cells) +
             " haptic cells, " + std::to_string(s.training_samples) + " training samples";
    });
  }

  struct Less {
    bool operator()(CellIndex a, CellIndex b) const { return a < b; }
  };

  ros::NodeHandle nh_, pnh_;
  ExplorerSettings config_;
  haptic_exploration::Explorer explorer_;
  TileUpdatePublisher tiles_;
  MapView view_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  OccupancyGridPublisher traversability_;
  diagnostic_updater::Updater diagnostics_;
  SensorDiagnostic camera_diagnostic_, force_diagnostic_;
  std::unique_ptr<CameraInput> camera_;
  message_filters::Subscriber<geometry_msgs::WrenchStamped> force_sub_;
  ros::Subscriber goal_sub_;
  bool camera_height_from_tf_ = false;
  std::unique_ptr<tf2_ros::MessageFilter<geometry_msgs::WrenchStamped>> force_filter_;
  Reconfigure<DynamicConfig> reconfigure_;
  CommandGate command_gate_;
  ros::Publisher cmd_pub_, status_pub_, path_pub_, goal_pub_, candidates_pub_, cloud_pub_;
  std::vector<ros::ServiceServer> services_;
  RosTimeTimer control_timer_, map_timer_;
  TimeJumpDetector time_jump_;
  ros::Time start_stamp_;
  ros::WallTime last_cloud_wall_ = ros::WallTime::now();
  ros::WallTime last_force_wall_ = ros::WallTime::now();
  double camera_silent_s_ = 0.0;
  double bumper_silent_s_ = 0.0;
  std::size_t published_decisions_ = 0;
  std::unique_ptr<MissionReporter> reporter_;
};

class Explorer : public SettingsNodelet<ExplorerSettings, ExplorerNode> {
  void readExtra(ParamReader& reader, ExplorerSettings& settings) override {
    readTunables(reader, settings, ExplorerNode::tunables());
    reporter_ =
        MissionReporter::fromParams(reader, settings.learning, nodeName(getPrivateNodeHandle()));
  }
  void started(ExplorerNode& node) override { node.setReporter(std::move(reporter_)); }
  std::unique_ptr<MissionReporter> reporter_;
};

}  // namespace haptic_exploration::nodes

PLUGINLIB_EXPORT_CLASS(haptic_exploration::nodes::Explorer, nodelet::Nodelet)
