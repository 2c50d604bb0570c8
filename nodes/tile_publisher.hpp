#pragma once
// Publishes a map's changed tiles as ElevationMapUpdate: remembers which tiles changed since the
// last publication, numbers the updates, and sends everything (full = true) periodically and
// whenever a subscriber connects, so late joiners and lossy links converge.

#include <ros/node_handle.h>
#include <ros/publisher.h>

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "map_tiles.hpp"

namespace haptic_exploration::nodes {

class TileUpdatePublisher {
 public:
  /// Advertises `topic` on nh. full_period_s: seconds (ROS time) between full updates, 0 = only
  /// when a subscriber connects or requestFull() is called (TCPROS does not lose messages; a
  /// periodic full update of a 100 m map would cost more than all the changes).
  /// A dirty tile is sent only when it differs from the copy last sent by more than `tolerance`.
  TileUpdatePublisher(ros::NodeHandle& nh, const std::string& topic, std::string frame_id,
                      int tile_size, double full_period_s, TileTolerance tolerance = {});

  int tileSize() const { return tile_size_; }
  void markDirty(CellIndex cell) { dirty_.insert(tileOrigin(cell, tile_size_)); }
  void markDirtyBox(CellIndex min, CellIndex max);
  void requestFull() { full_pending_ = true; }
  /// Forgets the dirty tiles and the full-update clock (after a reset; the next update is full).
  void reset();

  /// Publishes the dirty tiles (or, when a full update is due, every tile of all_tiles()).
  /// encode(CellIndex origin) -> std::optional<ElevationTile> (nullopt: nothing to send there).
  /// Returns the message sent, or nullptr when nothing was due.
  template <class Encode, class AllTiles>
  ElevationMapUpdate::ConstPtr publish(ros::Time stamp, double resolution_m, Encode&& encode,
                                       AllTiles&& all_tiles) {
    const ros::Time now = ros::Time::now();
    const bool full = full_pending_ || now < last_full_ ||
                      (full_period_s_ > 0.0 && (now - last_full_).toSec() >= full_period_s_);
    if (!full && dirty_.empty()) return nullptr;
    auto update = makeUpdate(stamp, resolution_m, full);
    const std::vector<CellIndex> origins =
        full ? std::vector<CellIndex>(all_tiles())
             : std::vector<CellIndex>(dirty_.begin(), dirty_.end());
    if (full) sent_.clear();
    for (const CellIndex origin : origins) {
      std::optional<ElevationTile> tile = encode(origin);
      if (!tile) continue;
      auto it = sent_.find(origin);
      if (it != sent_.end() && !significantlyDifferent(it->second, *tile, tolerance_)) continue;
      if (it == sent_.end()) {
        sent_.emplace(origin, *tile);
      } else {
        it->second = *tile;
      }
      update->tiles.push_back(std::move(*tile));
    }
    dirty_.clear();
    if (!full && update->tiles.empty()) {  // only insignificant changes: nothing sent
      --sequence_;
      return nullptr;
    }
    if (full) {
      full_pending_ = false;
      last_full_ = now;
    }
    publisher_.publish(update);
    return update;
  }

 private:
  struct Less {
    bool operator()(CellIndex a, CellIndex b) const { return a < b; }
  };
  boost::shared_ptr<ElevationMapUpdate> makeUpdate(ros::Time stamp, double resolution_m, bool full);

  ros::Publisher publisher_;
  std::string frame_id_;
  int tile_size_;
  double full_period_s_;
  TileTolerance tolerance_;
  std::set<CellIndex, Less> dirty_;
  std::map<CellIndex, ElevationTile, Less> sent_;  ///< what the receivers hold
  bool full_pending_ = true;
  ros::Time last_full_;
  std::uint32_t sequence_ = 0;
};

}  // namespace haptic_exploration::nodes
