// force_learner: the GP of Sec. 4.3 on the map as the mapper and the haptic fuser send it.
// Training samples (eq. 11) are haptic cells that look like obstacles (p_geom = 0) with their
// fused force; every apparent obstacle gets mu_F (eq. 12) and I_predict (eq. 13), published as
// changed tiles (~prediction_updates). The training set is rebuilt from the two maps, so saving
// and reloading the elevation and haptic maps restores the learner too.

#include <ros/ros.h>

#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <pluginlib/class_list_macros.hpp>
#include <set>

#include "node_settings.hpp"
#include "nodelet_base.hpp"
#include "tile_publisher.hpp"
#include "time_jump.hpp"

namespace haptic_exploration::nodes {

class ForceLearnerNode {
 public:
  ForceLearnerNode(ros::NodeHandle nh, ros::NodeHandle pnh, ForceLearnerSettings config)
      : nh_(nh),
        pnh_(pnh),
        config_(std::move(config)),
        predictor_(config_.predictor),
        disc_(histogramDiscOffsets(config_.histogram)),
        tiles_(pnh_, "prediction_updates", config_.map_frame, config_.tile_size,
               config_.full_update_period_s) {
    map_sub_ = nh_.subscribe("elevation_mapper/map_updates", 10, &ForceLearnerNode::onMap, this);
    haptic_sub_ =
        nh_.subscribe("haptic_fuser/haptic_updates", 10, &ForceLearnerNode::onHaptic, this);
    timer_ = nh_.createTimer(ros::Duration(1.0 / config_.update_rate_Hz),
                             [this](const ros::TimerEvent&) { publish(); });
  }

 private:
  void onMap(const ElevationMapUpdate::ConstPtr& msg) {
    if (!apply(geometry_, *msg)) return;
    if (msg->full) {
      // Cells that vanished from the map (reset, reload) are no longer obstacles.
      for (const auto& [cell, tile] : obstacle_cells_) predictor_.removeObstacle(cell);
      obstacle_cells_.clear();
      tiles_.requestFull();
    }
    for (const ElevationTile& t : msg->tiles) updateObstacles(t);
    trainFrom(msg->tiles, /*from_haptic=*/false);
  }

  void onHaptic(const ElevationMapUpdate::ConstPtr& msg) {
    if (!apply(haptic_, *msg)) return;
    trainFrom(msg->tiles, /*from_haptic=*/true);
  }

  bool apply(TileMirror& mirror, const ElevationMapUpdate& msg) {
    try {
      mirror.apply(msg);
      return true;
    } catch (const std::invalid_argument& e) {
      ROS_WARN_THROTTLE(5.0, "force_learner: malformed tile update: %s", e.what());
      return false;
    }
  }

  std::optional<Eigen::VectorXd> descriptorAt(CellIndex c) const {
    if (config_.predictor.descriptor == DescriptorKind::kAb) {
      Rgb8 rgb;
      if (std::isnan(geometry_.value(c, &ElevationTile::elevation_m)) || !geometry_.color(c, rgb)) {
        return std::nullopt;
      }
      return Eigen::VectorXd(abDescriptor(rgb));
    }
    const auto h = histogramDescriptor(c, disc_, [&](CellIndex q) -> std::optional<Rgb8> {
      Rgb8 rgb;
      if (std::isnan(geometry_.value(q, &ElevationTile::elevation_m)) || !geometry_.color(q, rgb)) {
        return std::nullopt;
      }
      return rgb;
    });
    if (!h) return std::nullopt;
    return Eigen::VectorXd(*h);
  }

  bool isObstacle(CellIndex c) const { return geometry_.value(c, &ElevationTile::p_geom) == 0.0f; }

  void updateObstacles(const ElevationTile& t) {
    for (int dy = 0; dy < t.size; ++dy) {
      for (int dx = 0; dx < t.size; ++dx) {
        const CellIndex c{t.x0 + dx, t.y0 + dy};
        const auto d = isObstacle(c) ? descriptorAt(c) : std::nullopt;
        if (d) {
          predictor_.setObstacle(c, *d);
          obstacle_cells_[c] = tileOrigin(c, tiles_.tileSize());
          tiles_.markDirty(c);
        } else if (obstacle_cells_.erase(c) > 0) {
          predictor_.removeObstacle(c);
          tiles_.markDirty(c);
        }
      }
    }
  }

  // eq. (11): a haptic cell that looks like an obstacle is a training sample with its fused force.
  void trainFrom(const std::vector<ElevationTile>& changed, bool from_haptic) {
    bool trained = false;
    for (const ElevationTile& t : changed) {
      for (int dy = 0; dy < t.size; ++dy) {
        for (int dx = 0; dx < t.size; ++dx) {
          const CellIndex c{t.x0 + dx, t.y0 + dy};
          const float force = from_haptic ? t.haptic_force_n.empty()
                                                ? std::numeric_limits<float>::quiet_NaN()
                                                : t.haptic_force_n[std::size_t(dy) * t.size + dx]
                                          : haptic_.value(c, &ElevationTile::haptic_force_n);
          if (std::isnan(force) || !isObstacle(c)) continue;
          const auto previous = trained_force_.find(c);
          if (previous != trained_force_.end() && previous->second == force) continue;
          const auto d = descriptorAt(c);
          if (!d) continue;
          try {
            predictor_.addOrUpdateTraining(c, *d, force);
            trained_force_[c] = force;
            trained = true;
          } catch (const std::exception& e) {
            ROS_WARN_THROTTLE(5.0, "force_learner: sample at (%d, %d) not learnt: %s", c.x, c.y,
                              e.what());
          }
        }
      }
    }
    if (trained) {
      ROS_INFO_THROTTLE(5.0,
                        "force_learner: %zu training samples, %zu apparent obstacles "
                        "(%zu distinct descriptors)",
                        predictor_.trainingSize(), predictor_.obstacleCount(),
                        predictor_.distinctDescriptorCount());
      tiles_.requestFull();  // every prediction moved
    }
  }

  void publish() {
    // A simulator restart sends the ROS clock back: forget the training set.
    if (time_jump_.jumpedBack(ros::Time::now())) {
      ROS_WARN("force_learner: time jumped back, forgetting the training set");
      predictor_ = ForcePredictor(config_.predictor);
      geometry_.clear();
      haptic_.clear();
      obstacle_cells_.clear();
      trained_force_.clear();
      tiles_.reset();
    }
    const int n = tiles_.tileSize();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    auto finite = [nan](double v) { return std::isfinite(v) ? static_cast<float>(v) : nan; };
    auto encode = [&](CellIndex origin) -> std::optional<ElevationTile> {
      ElevationTile tile;
      tile.x0 = origin.x;
      tile.y0 = origin.y;
      tile.size = static_cast<std::uint16_t>(n);
      tile.predicted_force_n.assign(std::size_t(n) * n, nan);
      tile.entropy_nat = tile.predicted_force_n;
      if (!predictor_.learned()) return tile;  // nothing learnt: every obstacle untraversable
      for (int dy = 0, i = 0; dy < n; ++dy) {
        for (int dx = 0; dx < n; ++dx, ++i) {
          if (const auto p = predictor_.prediction(CellIndex{origin.x + dx, origin.y + dy})) {
            tile.predicted_force_n[std::size_t(i)] = finite(p->mean_N);
            tile.entropy_nat[std::size_t(i)] = finite(p->entropy_nat);
          }
        }
      }
      return tile;
    };
    auto all_tiles = [&] {
      std::set<CellIndex, bool (*)(CellIndex, CellIndex)> origins(
          [](CellIndex a, CellIndex b) { return a < b; });
      for (const auto& entry : obstacle_cells_) origins.insert(entry.second);
      return std::vector<CellIndex>(origins.begin(), origins.end());
    };
    tiles_.publish(ros::Time::now(), geometry_.resolution(), encode, all_tiles);
  }

  struct Less {
    bool operator()(CellIndex a, CellIndex b) const { return a < b; }
  };

  ros::NodeHandle nh_, pnh_;
  ForceLearnerSettings config_;
  ForcePredictor predictor_;
  std::vector<CellIndex> disc_;
  TileMirror geometry_;
  TileMirror haptic_;
  std::map<CellIndex, CellIndex, Less> obstacle_cells_;  ///< obstacle cell -> its tile
  std::map<CellIndex, float, Less> trained_force_;       ///< training cell -> force learnt
  TileUpdatePublisher tiles_;
  ros::Subscriber map_sub_, haptic_sub_;
  ros::Timer timer_;
  TimeJumpDetector time_jump_;
};

class ForceLearner : public SettingsNodelet<ForceLearnerSettings, ForceLearnerNode> {};

}  // namespace haptic_exploration::nodes

PLUGINLIB_EXPORT_CLASS(haptic_exploration::nodes::ForceLearner, nodelet::Nodelet)
