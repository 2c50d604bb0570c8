#pragma once
// ~traversability as costmap_2d publishes its grid: the whole OccupancyGrid (latched) when its
// extent changes or a subscriber connects, and between those only the changed rectangle on
// ~traversability_updates (map_msgs/OccupancyGridUpdate), which rviz's Map display applies.
// A map that grows at its border still sends the whole grid; a probe that changes a few cells
// inside it sends those few.

#include <map_msgs/OccupancyGridUpdate.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>

#include <atomic>
#include <optional>
#include <string>

namespace haptic_exploration::nodes {

/// The smallest rectangle of `next` that differs from `previous`, as an update of `previous`;
/// nullopt when the two grids have different extents, origins or resolutions (then the whole
/// grid must go out), and an update with width 0 when nothing changed.
std::optional<map_msgs::OccupancyGridUpdate> gridUpdate(const nav_msgs::OccupancyGrid& previous,
                                                        const nav_msgs::OccupancyGrid& next);

class OccupancyGridPublisher {
 public:
  /// Advertises `topic` (latched) and `topic`_updates on `pnh`.
  OccupancyGridPublisher(ros::NodeHandle& pnh, const std::string& topic);
  void publish(nav_msgs::OccupancyGrid grid);

 private:
  ros::Publisher grid_pub_, update_pub_;
  nav_msgs::OccupancyGrid last_;  // what subscribers hold
  bool have_last_ = false;
  std::atomic<bool> full_requested_{true};  // set by connect callbacks (spinner threads)
};

}  // namespace haptic_exploration::nodes
