#include "tile_publisher.hpp"

#include <ros/single_subscriber_publisher.h>

namespace haptic_exploration::nodes {

TileUpdatePublisher::TileUpdatePublisher(ros::NodeHandle& nh, const std::string& topic,
                                         std::string frame_id, int tile_size, double full_period_s,
                                         TileTolerance tolerance)
    : frame_id_(std::move(frame_id)),
      tile_size_(tile_size),
      full_period_s_(full_period_s),
      tolerance_(tolerance) {
  publisher_ = nh.advertise<ElevationMapUpdate>(
      topic, 10, [this](const ros::SingleSubscriberPublisher&) { full_pending_ = true; });
}

void TileUpdatePublisher::markDirtyBox(CellIndex min, CellIndex max) {
  for (const CellIndex origin : tilesInBox(min, max, tile_size_)) dirty_.insert(origin);
}

void TileUpdatePublisher::reset() {
  dirty_.clear();
  sent_.clear();
  full_pending_ = true;
  last_full_ = ros::Time();
}

boost::shared_ptr<ElevationMapUpdate> TileUpdatePublisher::makeUpdate(ros::Time stamp,
                                                                      double resolution_m,
                                                                      bool full) {
  auto update = boost::make_shared<ElevationMapUpdate>();
  update->header.frame_id = frame_id_;
  update->header.stamp = stamp;
  update->resolution_m = resolution_m;
  update->tile_size = static_cast<std::uint16_t>(tile_size_);
  update->sequence = sequence_++;
  update->full = full;
  return update;
}

}  // namespace haptic_exploration::nodes
