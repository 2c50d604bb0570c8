#include "occupancy_grid_publisher.hpp"

#include <algorithm>
#include <cstddef>

namespace haptic_exploration::nodes {

std::optional<map_msgs::OccupancyGridUpdate> gridUpdate(const nav_msgs::OccupancyGrid& previous,
                                                        const nav_msgs::OccupancyGrid& next) {
  const nav_msgs::MapMetaData& a = previous.info;
  const nav_msgs::MapMetaData& b = next.info;
  if (a.width != b.width || a.height != b.height || a.resolution != b.resolution ||
      a.origin.position.x != b.origin.position.x || a.origin.position.y != b.origin.position.y ||
      a.origin.orientation.z != b.origin.orientation.z ||
      a.origin.orientation.w != b.origin.orientation.w ||
      previous.data.size() != next.data.size() ||
      previous.header.frame_id != next.header.frame_id) {
    return std::nullopt;
  }
  const std::size_t width = b.width;
  std::size_t x0 = b.width, y0 = b.height, x1 = 0, y1 = 0;  // inclusive bounds
  for (std::size_t y = 0; y < b.height; ++y) {
    const std::size_t row = y * width;
    for (std::size_t x = 0; x < width; ++x) {
      if (previous.data[row + x] == next.data[row + x]) continue;
      x0 = std::min(x0, x);
      x1 = std::max(x1, x);
      y0 = std::min(y0, y);
      y1 = std::max(y1, y);
    }
  }
  map_msgs::OccupancyGridUpdate update;
  update.header = next.header;
  if (x0 > x1) return update;  // width 0: unchanged
  update.x = static_cast<std::int32_t>(x0);
  update.y = static_cast<std::int32_t>(y0);
  update.width = static_cast<std::uint32_t>(x1 - x0 + 1);
  update.height = static_cast<std::uint32_t>(y1 - y0 + 1);
  update.data.reserve(std::size_t{update.width} * update.height);
  for (std::size_t y = y0; y <= y1; ++y) {
    const auto row = next.data.begin() + static_cast<std::ptrdiff_t>(y * width);
    update.data.insert(update.data.end(), row + static_cast<std::ptrdiff_t>(x0),
                       row + static_cast<std::ptrdiff_t>(x1 + 1));
  }
  return update;
}

OccupancyGridPublisher::OccupancyGridPublisher(ros::NodeHandle& pnh, const std::string& topic) {
  // A new subscriber of either topic gets the whole grid next: the latched one may be older than
  // the updates that follow it.
  const auto request_full = [this](const ros::SingleSubscriberPublisher&) {
    full_requested_ = true;
  };
  grid_pub_ = pnh.advertise<nav_msgs::OccupancyGrid>(
      topic, 1, request_full, ros::SubscriberStatusCallback(), ros::VoidConstPtr(), true);
  update_pub_ = pnh.advertise<map_msgs::OccupancyGridUpdate>(topic + "_updates", 10, request_full);
}

void OccupancyGridPublisher::publish(nav_msgs::OccupancyGrid grid) {
  if (have_last_ && !full_requested_.exchange(false)) {
    if (const auto update = gridUpdate(last_, grid)) {
      if (update->width > 0) update_pub_.publish(*update);
      last_ = std::move(grid);  // what a subscriber holds now
      return;
    }
  }
  grid_pub_.publish(grid);
  last_ = std::move(grid);
  have_last_ = true;
}

}  // namespace haptic_exploration::nodes
