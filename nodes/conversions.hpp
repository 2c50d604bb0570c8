#pragma once
// Free functions between ROS messages and the core's plain types: what every node calls before
// and after the core. No algorithm here, only layout changes (cartographer_ros' msg_conversion).

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Transform.h>
#include <haptic_exploration/MissionStatus.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Header.h>
#include <visualization_msgs/MarkerArray.h>

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "haptic_exploration/common/grid_layer.hpp"
#include "haptic_exploration/exploration/exploration_strategy.hpp"
#include "haptic_exploration/map/colored_point_cloud.hpp"

namespace haptic_exploration {
struct ExplorerStatus;
}

namespace haptic_exploration::nodes {

/// A PointCloud2 with float32 fields "x", "y", "z" (any order, any offsets, organized or not)
/// and optionally an "rgb" or "rgba" field (packed 0x00RRGGBB as float32 or uint32, as PCL and
/// realsense2_camera write it) becomes a ColoredPointCloud in the message's frame. Every point is
/// kept, NaNs included, in row-major order; without a colour field all colours are black.
/// @throw std::invalid_argument naming the field or size that is missing, of the wrong type,
///        big-endian, or inconsistent with the data length (a malformed message is never read
///        out of bounds).
ColoredPointCloud fromPointCloud2(const sensor_msgs::PointCloud2& msg);

/// The cloud as an XYZRGB PointCloud2 (float32 x, y, z, packed float32 rgb; PCL's layout).
/// With width * height == cloud.size() the message is organized as width x height, otherwise it
/// is one row. is_dense is false when any point is NaN.
/// @throw std::invalid_argument if width * height != cloud.size() for a non-zero width.
sensor_msgs::PointCloud2 toPointCloud2(const ColoredPointCloud& cloud,
                                       const std_msgs::Header& header, std::uint32_t width = 0,
                                       std::uint32_t height = 1);

/// Eigen <-> geometry_msgs through tf2_eigen (quaternions are normalised on the way in).
Eigen::Isometry3d toIsometry(const geometry_msgs::Transform& msg);
Eigen::Isometry3d toIsometry(const geometry_msgs::Pose& msg);
geometry_msgs::Transform toTransformMsg(const Eigen::Isometry3d& T);
geometry_msgs::Pose toPoseMsg(const Eigen::Isometry3d& T);

/// Occupancy values of nav_msgs/OccupancyGrid: 0 free ... 100 occupied, -1 unknown.
constexpr std::int8_t kOccupancyUnknown = -1;

/// A per-cell traversability layer ([0, 1], 1 = traversable, NaN = unknown) as an OccupancyGrid
/// whose occupancy is round(100 * (1 - traversability)); the grid's origin is the map-frame
/// corner of cell layer.origin() at height origin_z_m. Values outside [0, 1] are clamped.
/// @throw std::invalid_argument if resolution_m is not positive.
nav_msgs::OccupancyGrid toOccupancyGrid(const GridLayer<float>& traversability, double resolution_m,
                                        const std_msgs::Header& header, double origin_z_m = 0.0);

/// The inverse of toOccupancyGrid (to 1/100 resolution): traversability = 1 - occupancy / 100,
/// NaN for unknown cells. The grid's origin must be axis-aligned and on the cell lattice.
/// @throw std::invalid_argument if the origin is rotated or not a multiple of the resolution, or
///        data.size() != width * height.
GridLayer<float> fromOccupancyGrid(const nav_msgs::OccupancyGrid& msg);

/// A planar path [m, map frame] as nav_msgs/Path: one pose per waypoint at z = 0 with the
/// identity orientation, each stamped with `header`.
nav_msgs::Path toPathMsg(const std::vector<Eigen::Vector2d>& path_map,
                         const std_msgs::Header& header);
/// The waypoints of a Path (x, y of each pose), the inverse of toPathMsg.
std::vector<Eigen::Vector2d> fromPathMsg(const nav_msgs::Path& msg);

/// A planar goal [m, map frame] as a PoseStamped at z = 0 with the identity orientation.
geometry_msgs::PoseStamped toPoseStampedMsg(const Eigen::Vector2d& point_map,
                                            const std_msgs::Header& header);

/// Goal candidates for rviz: a DELETEALL marker, then one SPHERE_LIST in namespace `ns` with a
/// point at each candidate's cell centre (z = 0.05 m, 0.08 m spheres), cyan, grey when
/// blacklisted. @throw std::invalid_argument if resolution_m is not positive.
visualization_msgs::MarkerArray toCandidateMarkers(const std::vector<GoalCandidate>& candidates,
                                                   double resolution_m, const std::string& ns,
                                                   const std_msgs::Header& header);
/// The cells and blacklist flags of toCandidateMarkers' sphere list (cost and value are not in
/// the markers). @throw std::invalid_argument if the array is not of that layout.
std::vector<GoalCandidate> fromCandidateMarkers(const visualization_msgs::MarkerArray& msg,
                                                double resolution_m);

/// What the node knows beside the explorer's own status.
struct StatusContext {
  double mission_time_s = 0.0;  ///< since the node started or was reset
  std::size_t candidate_goals = 0;
  double camera_silent_s = 0.0;  ///< since the last cloud
  double bumper_silent_s = 0.0;  ///< since the last bumper force
};

/// The explorer's status as a MissionStatus message (msg/MissionStatus.msg documents the fields).
MissionStatus toMissionStatus(const ExplorerStatus& status, const StatusContext& context,
                              const std_msgs::Header& header);

}  // namespace haptic_exploration::nodes
