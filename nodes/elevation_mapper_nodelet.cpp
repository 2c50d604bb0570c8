// elevation_mapper: the camera (camera_input.hpp: realsense's cloud, or its aligned depth +
// colour + camera_info) + tf -> ElevationMap (Sec. 4.1) and p_geom (eq. 5-6). Frames wait in a
// tf2_ros::MessageFilter until map <- sensor frame is known (dropped with a throttled warning
// otherwise). Publishes the changed tiles (~map_updates), and, merged with the
// haptic fuser's and force learner's tiles, the per-layer PointCloud2 (~map_cloud) and the
// eq. (4) traversability grid (~traversability). Services ~save_map, ~load_map, ~reset_map.

#include <haptic_exploration/ElevationMapperConfig.h>
#include <haptic_exploration/LoadFile.h>
#include <haptic_exploration/SaveFile.h>
#include <message_filters/subscriber.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/message_filter.h>
#include <tf2_ros/transform_listener.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <pluginlib/class_list_macros.hpp>

#include "camera_input.hpp"
#include "conversions.hpp"
#include "map_view.hpp"
#include "node_settings.hpp"
#include "nodelet_base.hpp"
#include "occupancy_grid_publisher.hpp"
#include "ros_time_timer.hpp"
#include "sensor_diagnostics.hpp"
#include "service_reply.hpp"
#include "tile_publisher.hpp"
#include "time_jump.hpp"

namespace haptic_exploration::nodes {

class ElevationMapperNode {
  const std::string name_;      // nodeName(): first in each log line
  CallbackGuard guard_{name_};  // no exception leaves a callback

 public:
  ElevationMapperNode(ros::NodeHandle nh, ros::NodeHandle pnh, ElevationMapperSettings config)
      : name_(nodeName(pnh)),
        nh_(nh),
        pnh_(pnh),
        config_(std::move(config)),
        map_(config_.map),
        view_(config_.thresholds.f_trav_N),
        tiles_(pnh_, "map_updates", config_.map_frame, config_.tile_size,
               config_.full_update_period_s),
        tf_listener_(tf_buffer_),
        traversability_(pnh_, "traversability"),
        diagnostics_(nh_, pnh_, pnh_.getNamespace()),  // names "<node>: <task>"
        camera_diagnostic_("camera", config_.diagnostics.min_camera_rate_Hz,
                           config_.diagnostics.max_stamp_age_s, config_.diagnostics.max_future_s),
        reconfigure_(pnh_) {
    diagnostics_.setHardwareID("haptic_exploration");
    camera_diagnostic_.addTo(diagnostics_);
    guard_.addTo(diagnostics_);
    diagnostics_.add("map", [this](diagnostic_updater::DiagnosticStatusWrapper& s) {
      s.summaryf(diagnostic_msgs::DiagnosticStatus::OK, "%zu cells observed", map_.observedCells());
      s.add("camera frames", camera_->frames());
      s.add("camera frames dropped", camera_->droppedFrames());
    });
    cloud_pub_ = pnh_.advertise<sensor_msgs::PointCloud2>("map_cloud", 1);
    haptic_sub_ = subscribeGuarded(nh_, "haptic_fuser/haptic_updates", 10, guard_,
                                   &ElevationMapperNode::onHaptic, this);
    prediction_sub_ = subscribeGuarded(nh_, "force_learner/prediction_updates", 10, guard_,
                                       &ElevationMapperNode::onPrediction, this);
    camera_ = std::make_unique<CameraInput>(
        nh_, tf_buffer_, config_.map_frame, config_.camera_input, config_.cloud_queue_size, name_,
        config_.map,
        [this](const CameraFrame& f) { guard_.run("camera frame", [&] { onCameraFrame(f); }); });
    save_srv_ = pnh_.advertiseService("save_map", &ElevationMapperNode::onSave, this);
    load_srv_ = pnh_.advertiseService("load_map", &ElevationMapperNode::onLoad, this);
    reset_srv_ = pnh_.advertiseService("reset_map", &ElevationMapperNode::onReset, this);
    update_timer_.start(nh_, ros::Duration(1.0 / config_.update_rate_Hz), [this](ros::Time now) {
      guard_.run("publishUpdate", [&] { publishUpdate(now); });
    });
    view_timer_.start(nh_, ros::Duration(1.0 / config_.view_rate_Hz),
                      [this](ros::Time) { guard_.run("publishView", [this] { publishView(); }); });
    reconfigure_.start(config_, tunables(), [this](DynamicConfig& c) {
      config_.thresholds.t_trav_m = c.t_trav_m;
      config_.thresholds.f_trav_N = c.f_trav_N;
      config_.handOver();
      view_.setTraversableForce(c.f_trav_N);
      tiles_.requestFull();  // p_geom of every cell depends on t_trav
    });
  }

  using DynamicConfig = haptic_exploration::ElevationMapperConfig;
  /// The dynamic_reconfigure parameters (cfg/ElevationMapper.cfg) and the fields they set.
  static std::vector<Tunable<ElevationMapperSettings, DynamicConfig>> tunables() {
    return {{"t_trav_m", &DynamicConfig::t_trav_m,
             [](ElevationMapperSettings& s) -> double& { return s.thresholds.t_trav_m; }},
            {"f_trav_N", &DynamicConfig::f_trav_N,
             [](ElevationMapperSettings& s) -> double& { return s.thresholds.f_trav_N; }}};
  }

 private:
  void onCameraFrame(const CameraFrame& frame) {
    camera_diagnostic_.tick(frame.stamp);
    IntegrationStats stats;
    try {
      stats = map_.integrate(frame.T_map_sensor, frame.cloud_sensor, frame.stamp.toSec());
    } catch (const std::exception& e) {
      NODE_WARN_THROTTLE(5.0, name_, "cloud dropped: %s", e.what());
      return;
    }
    last_stamp_ = frame.stamp;
    if (stats.changed()) {
      // A changed height changes its neighbours' p_geom (eq. 5): one ring more.
      tiles_.markDirtyBox(CellIndex{stats.changed_min.x - 1, stats.changed_min.y - 1},
                          CellIndex{stats.changed_max.x + 1, stats.changed_max.y + 1});
    }
  }

  void publishUpdate(ros::Time now) {
    diagnostics_.update();  // at its ~diagnostic_period (1 s)
    // A simulator restart sends the ROS clock back: start over with an empty map.
    if (time_jump_.jumpedBack(now)) {
      NODE_WARN(name_, "time jumped back to %.3f s, clearing the map", now.toSec());
      clearMap();
    }
    const int n = tiles_.tileSize();
    auto encode = [&](CellIndex origin) -> std::optional<ElevationTile> {
      const CellIndex last{origin.x + n - 1, origin.y + n - 1};
      const GridLayer<float> elevation = map_.elevationLayer(origin, last);
      if (std::all_of(elevation.data().begin(), elevation.data().end(),
                      [](float h) { return std::isnan(h); })) {
        return std::nullopt;  // never observed: not worth a byte
      }
      const GridLayer<float> variance = map_.varianceLayer(origin, last);
      const GridLayer<Rgb8> colors = map_.colorLayer(origin, last);
      // Neighbours just outside the tile are read from the map: p_geom is exact at its border.
      const GridLayer<std::int8_t> p_geom =
          geometricTraversability(map_, origin, last, config_.traversability);
      TileEncoder encoder(n);
      encoder.floatLayer(&ElevationTile::elevation_m, &elevation)
          .floatLayer(&ElevationTile::variance_m2, &variance)
          .colorLayer(&colors)
          .geomLayer(&ElevationTile::p_geom, &p_geom);
      return encoder.encode(origin);
    };
    auto all_tiles = [&] {
      CellIndex min, max;
      return map_.bounds(min, max) ? tilesInBox(min, max, n) : std::vector<CellIndex>();
    };
    const auto update = tiles_.publish(last_stamp_, map_.resolution(), encode, all_tiles);
    if (update) view_.geometry.apply(*update);
  }

  void publishView() {
    std_msgs::Header header;
    header.frame_id = config_.map_frame;
    header.stamp = last_stamp_;
    if (cloud_pub_.getNumSubscribers() > 0) {
      cloud_pub_.publish(boost::make_shared<sensor_msgs::PointCloud2>(view_.toCloud(header)));
    }
    traversability_.publish(view_.toOccupancyGrid(header));
  }

  void onHaptic(const ElevationMapUpdate::ConstPtr& msg) { applyOrWarn(view_.haptic, *msg); }
  void onPrediction(const ElevationMapUpdate::ConstPtr& msg) {
    applyOrWarn(view_.prediction, *msg);
  }
  void applyOrWarn(TileMirror& mirror, const ElevationMapUpdate& msg) {
    try {
      mirror.apply(msg);
    } catch (const std::invalid_argument& e) {
      NODE_WARN_THROTTLE(5.0, name_, "malformed tile update: %s", e.what());
    }
  }

  void clearMap() {
    map_.clear();
    view_.clear();
    tiles_.reset();
    tf_buffer_.clear();
  }

  bool onSave(SaveFile::Request& req, SaveFile::Response& res) {
    return replyWith(res, [&] {
      map_.save(req.path);
      return std::to_string(map_.observedCells()) + " cells written to " + req.path;
    });
  }

  bool onLoad(LoadFile::Request& req, LoadFile::Response& res) {
    return replyWith(res, [&] {
      map_.load(req.path);  // the map is untouched if this throws
      tiles_.requestFull();
      return std::to_string(map_.observedCells()) + " cells read from " + req.path;
    });
  }

  bool onReset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    clearMap();
    res.success = true;
    res.message = "map cleared";
    return true;
  }

  ros::NodeHandle nh_, pnh_;
  ElevationMapperSettings config_;
  ElevationMap map_;
  MapView view_;
  TileUpdatePublisher tiles_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  OccupancyGridPublisher traversability_;
  diagnostic_updater::Updater diagnostics_;
  SensorDiagnostic camera_diagnostic_;
  std::unique_ptr<CameraInput> camera_;
  Reconfigure<DynamicConfig> reconfigure_;
  ros::Publisher cloud_pub_;
  ros::Subscriber haptic_sub_, prediction_sub_;
  ros::ServiceServer save_srv_, load_srv_, reset_srv_;
  RosTimeTimer update_timer_, view_timer_;
  TimeJumpDetector time_jump_;
  ros::Time last_stamp_;
};

class ElevationMapper : public SettingsNodelet<ElevationMapperSettings, ElevationMapperNode> {
  void readExtra(ParamReader& reader, ElevationMapperSettings& settings) override {
    readTunables(reader, settings, ElevationMapperNode::tunables());
  }
};

}  // namespace haptic_exploration::nodes

PLUGINLIB_EXPORT_CLASS(haptic_exploration::nodes::ElevationMapper, nodelet::Nodelet)
