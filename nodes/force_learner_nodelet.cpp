// force_learner: the GP of Sec. 4.3 on the map as the mapper and the haptic fuser send it.
// The received tiles are turned back into the dense layers the mapper cut them from (heights,
// colours, p_geom) plus the haptic cells, and handed to the core's TrainingSet: the same eq. (11)
// training (which cells train, the body's descriptor, the training-force clamp, depressions
// excluded) and the same eq. (12-13) obstacle set as the explorer's TerrainModel. Every apparent
// obstacle gets mu_F (eq. 12) and I_predict (eq. 13), published as changed tiles
// (~prediction_updates). The training set is rebuilt from the two maps, so saving and reloading
// the elevation and haptic maps restores the learner too.

#include <ros/ros.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <pluginlib/class_list_macros.hpp>
#include <set>
#include <vector>

#include "haptic_exploration/learning/training_set.hpp"
#include "haptic_exploration/map/geometric_traversability.hpp"
#include "node_settings.hpp"
#include "nodelet_base.hpp"
#include "ros_time_timer.hpp"
#include "tile_publisher.hpp"
#include "time_jump.hpp"

namespace haptic_exploration::nodes {
namespace {

/// The mapper's colour layer over [min, max] (black where no tile carries one).
GridLayer<Rgb8> colorLayer(const TileMirror& mirror, CellIndex min, CellIndex max) {
  GridLayer<Rgb8> out(min, max.x - min.x + 1, max.y - min.y + 1);
  mirror.forEachTile([&](const ElevationTile& t) {
    if (t.rgb.empty()) return;
    for (int dy = 0, i = 0; dy < t.size; ++dy) {
      for (int dx = 0; dx < t.size; ++dx, ++i) {
        const CellIndex c{t.x0 + dx, t.y0 + dy};
        const std::size_t k = 3 * std::size_t(i);
        if (out.contains(c)) out[c] = Rgb8{t.rgb[k], t.rgb[k + 1], t.rgb[k + 2]};
      }
    }
  });
  return out;
}

/// The core's p_geom layer back from the tiles' float form (TileEncoder::geomLayer's inverse:
/// NaN -> unknown, 0 -> obstacle, 1 -> traversable).
GridLayer<std::int8_t> geometricLayer(const TileMirror& mirror, CellIndex min, CellIndex max) {
  const GridLayer<float> p_geom = mirror.layer(&ElevationTile::p_geom, min, max);
  GridLayer<std::int8_t> out(min, p_geom.width(), p_geom.height(), kGeomUnknown);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const float v = p_geom.data()[i];
    if (!std::isnan(v)) out.data()[i] = v == 0.0f ? kGeomObstacle : kGeomTraversable;
  }
  return out;
}

/// Every cell with a fused force in the haptic fuser's tiles.
std::vector<HapticSample> hapticCells(const TileMirror& mirror) {
  std::vector<HapticSample> out;
  mirror.forEachTile([&](const ElevationTile& t) {
    if (t.haptic_force_n.empty()) return;
    for (int dy = 0, i = 0; dy < t.size; ++dy) {
      for (int dx = 0; dx < t.size; ++dx, ++i) {
        // NaN = never touched; a fused force is >= 0 (anything else is not a measurement).
        const float f = t.haptic_force_n[std::size_t(i)];
        if (std::isfinite(f) && f >= 0.0f) {
          out.push_back(HapticSample{CellIndex{t.x0 + dx, t.y0 + dy}, f});
        }
      }
    }
  });
  return out;
}

}  // namespace

class ForceLearnerNode {
  const std::string name_;      // nodeName(): first in each log line
  CallbackGuard guard_{name_};  // no exception leaves a callback

 public:
  ForceLearnerNode(ros::NodeHandle nh, ros::NodeHandle pnh, ForceLearnerSettings config)
      : name_(nodeName(pnh)),
        nh_(nh),
        pnh_(pnh),
        config_(std::move(config)),
        predictor_(config_.predictor),
        training_(trainingParams(config_)),
        tiles_(pnh_, "prediction_updates", config_.map_frame, config_.tile_size,
               config_.full_update_period_s) {
    map_sub_ = subscribeGuarded(nh_, "elevation_mapper/map_updates", 10, guard_,
                                &ForceLearnerNode::onMap, this);
    haptic_sub_ = subscribeGuarded(nh_, "haptic_fuser/haptic_updates", 10, guard_,
                                   &ForceLearnerNode::onHaptic, this);
    timer_.start(nh_, ros::Duration(1.0 / config_.update_rate_Hz),
                 [this](ros::Time now) { guard_.run("publish", [&] { publish(now); }); });
  }

 private:
  static TrainingSetParams trainingParams(const ForceLearnerSettings& c) {
    return TrainingSetParams{c.predictor.descriptor, c.histogram, c.max_training_force_N};
  }

  void onMap(const ElevationMapUpdate::ConstPtr& msg) {
    if (!apply(geometry_, *msg)) return;
    if (msg->full) tiles_.requestFull();  // a reset or reload upstream: resend everything
    inputs_changed_ = true;
  }

  void onHaptic(const ElevationMapUpdate::ConstPtr& msg) {
    if (!apply(haptic_, *msg)) return;
    inputs_changed_ = true;
  }

  bool apply(TileMirror& mirror, const ElevationMapUpdate& msg) {
    try {
      mirror.apply(msg);
      return true;
    } catch (const std::invalid_argument& e) {
      NODE_WARN_THROTTLE(5.0, name_, "malformed tile update: %s", e.what());
      return false;
    }
  }

  // One learning step on everything received: the tiles back to dense layers, then the core.
  void learn() {
    inputs_changed_ = false;
    // No tiles (the mapper was reset): empty layers, so every prediction goes.
    GridLayer<float> elevation;
    GridLayer<Rgb8> color;
    GridLayer<std::int8_t> geometric;
    CellIndex min, max;
    if (geometry_.bounds(min, max)) {
      elevation = geometry_.layer(&ElevationTile::elevation_m, min, max);
      color = colorLayer(geometry_, min, max);
      geometric = geometricLayer(geometry_, min, max);
    }
    const GridLayer<std::uint8_t> depression =
        depressionLayer(elevation, geometric, config_.thresholds.t_trav_m);
    const TrainingMapView view{elevation, color, geometric, depression};
    std::size_t trained = 0;
    try {
      trained = training_.update(view, hapticCells(haptic_), predictor_);
    } catch (const std::exception& e) {
      NODE_WARN_THROTTLE(5.0, name_, "training step failed: %s", e.what());
    }
    // Predictions live on the obstacle and training cells: the tiles holding them before or
    // now may have changed (the publisher drops the ones that did not, within its tolerance).
    std::set<CellIndex, Less> origins;
    predictor_.forEachPrediction([&](CellIndex c, const ForcePrediction&) {
      origins.insert(tileOrigin(c, tiles_.tileSize()));
    });
    for (const CellIndex o : prediction_tiles_) tiles_.markDirty(o);
    for (const CellIndex o : origins) tiles_.markDirty(o);
    prediction_tiles_ = std::move(origins);
    if (trained > 0) {
      NODE_INFO_THROTTLE(5.0, name_,
                         "%zu training samples, %zu apparent obstacles "
                         "(%zu distinct descriptors)",
                         predictor_.trainingSize(), predictor_.obstacleCount(),
                         predictor_.distinctDescriptorCount());
    }
  }

  void publish(ros::Time now) {
    // A simulator restart sends the ROS clock back: forget the training set.
    if (time_jump_.jumpedBack(now)) {
      NODE_WARN(name_, "time jumped back, forgetting the training set");
      predictor_ = ForcePredictor(config_.predictor);
      training_.clear();
      geometry_.clear();
      haptic_.clear();
      prediction_tiles_.clear();
      inputs_changed_ = false;
      tiles_.reset();
    }
    if (inputs_changed_) learn();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    // Nothing learnt yet: every cell NaN (each obstacle untraversable).
    auto predicted = [this, nan](double ForcePrediction::*field) {
      return [this, nan, field](CellIndex c) {
        const auto p = predictor_.learned() ? predictor_.prediction(c) : std::nullopt;
        return p && std::isfinite((*p).*field) ? static_cast<float>((*p).*field) : nan;
      };
    };
    TileEncoder encoder(tiles_.tileSize());
    encoder.cellLayer(&ElevationTile::predicted_force_n, predicted(&ForcePrediction::mean_N))
        .cellLayer(&ElevationTile::entropy_nat, predicted(&ForcePrediction::entropy_nat));
    auto encode = [&](CellIndex origin) -> std::optional<ElevationTile> {
      return encoder.encode(origin);
    };
    auto all_tiles = [&] {
      return std::vector<CellIndex>(prediction_tiles_.begin(), prediction_tiles_.end());
    };
    tiles_.publish(now, geometry_.resolution(), encode, all_tiles);
  }

  struct Less {
    bool operator()(CellIndex a, CellIndex b) const { return a < b; }
  };

  ros::NodeHandle nh_, pnh_;
  ForceLearnerSettings config_;
  ForcePredictor predictor_;
  TrainingSet training_;  ///< eq. (11)-(13) exactly as the explorer's TerrainModel
  TileMirror geometry_;
  TileMirror haptic_;
  bool inputs_changed_ = false;                 ///< tiles arrived since the last learning step
  std::set<CellIndex, Less> prediction_tiles_;  ///< tiles holding an obstacle or training cell
  TileUpdatePublisher tiles_;
  ros::Subscriber map_sub_, haptic_sub_;
  RosTimeTimer timer_;
  TimeJumpDetector time_jump_;
};

class ForceLearner : public SettingsNodelet<ForceLearnerSettings, ForceLearnerNode> {};

}  // namespace haptic_exploration::nodes

PLUGINLIB_EXPORT_CLASS(haptic_exploration::nodes::ForceLearner, nodelet::Nodelet)
