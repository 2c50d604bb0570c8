#include "conversions.hpp"

#include <sensor_msgs/point_cloud2_iterator.h>
#include <std_msgs/ColorRGBA.h>
#include <tf2_eigen/tf2_eigen.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "haptic_exploration/exploration/explorer.hpp"

namespace haptic_exploration::nodes {
namespace {

const sensor_msgs::PointField* findField(const sensor_msgs::PointCloud2& msg,
                                         const std::string& name) {
  for (const auto& field : msg.fields) {
    if (field.name == name) return &field;
  }
  return nullptr;
}

// A field must fit inside one point, or the iterators would read past the buffer's end.
void requireInsidePoint(const sensor_msgs::PointCloud2& msg, const sensor_msgs::PointField& field,
                        std::uint32_t bytes) {
  if (static_cast<std::uint64_t>(field.offset) + bytes > msg.point_step) {
    throw std::invalid_argument("PointCloud2 field '" + field.name + "' at offset " +
                                std::to_string(field.offset) + " does not fit in point_step " +
                                std::to_string(msg.point_step));
  }
}

}  // namespace

ColoredPointCloud fromPointCloud2(const sensor_msgs::PointCloud2& msg) {
  if (msg.is_bigendian) {
    throw std::invalid_argument("PointCloud2 is_bigendian: only little-endian clouds are read");
  }
  for (const char* name : {"x", "y", "z"}) {
    const auto* field = findField(msg, name);
    if (field == nullptr) {
      throw std::invalid_argument(std::string("PointCloud2 has no field '") + name + "'");
    }
    if (field->datatype != sensor_msgs::PointField::FLOAT32 || field->count != 1) {
      throw std::invalid_argument(std::string("PointCloud2 field '") + name +
                                  "' must be one FLOAT32, got datatype " +
                                  std::to_string(field->datatype));
    }
    requireInsidePoint(msg, *field, 4);
  }
  const auto* color_field = findField(msg, "rgb");
  if (color_field == nullptr) color_field = findField(msg, "rgba");
  if (color_field != nullptr) {
    if (color_field->datatype != sensor_msgs::PointField::FLOAT32 &&
        color_field->datatype != sensor_msgs::PointField::UINT32) {
      throw std::invalid_argument("PointCloud2 field '" + color_field->name +
                                  "' must be FLOAT32 or UINT32 packed colour, got datatype " +
                                  std::to_string(color_field->datatype));
    }
    requireInsidePoint(msg, *color_field, 4);
  }
  const std::uint64_t n = static_cast<std::uint64_t>(msg.width) * msg.height;
  // The iterators step by point_step over the whole buffer: rows must not be padded.
  if (msg.height > 0 &&
      static_cast<std::uint64_t>(msg.row_step) != msg.width * std::uint64_t{msg.point_step}) {
    throw std::invalid_argument("PointCloud2 row_step " + std::to_string(msg.row_step) +
                                " != width * point_step " +
                                std::to_string(std::uint64_t{msg.width} * msg.point_step) +
                                " (padded rows are not supported)");
  }
  if (msg.data.size() < n * msg.point_step) {
    throw std::invalid_argument("PointCloud2 data holds " + std::to_string(msg.data.size()) +
                                " bytes, width * height * point_step needs " +
                                std::to_string(n * msg.point_step));
  }

  ColoredPointCloud cloud;
  cloud.resize(static_cast<Eigen::Index>(n));
  if (n == 0) return cloud;
  sensor_msgs::PointCloud2ConstIterator<float> x(msg, "x");
  sensor_msgs::PointCloud2ConstIterator<float> y(msg, "y");
  sensor_msgs::PointCloud2ConstIterator<float> z(msg, "z");
  for (Eigen::Index i = 0; i < cloud.size(); ++i, ++x, ++y, ++z) {
    cloud.points.col(i) << *x, *y, *z;
  }
  if (color_field != nullptr) {
    // Packed 0x00RRGGBB little-endian: bytes b, g, r in memory order.
    sensor_msgs::PointCloud2ConstIterator<std::uint8_t> bgr(msg, color_field->name);
    for (auto& c : cloud.colors) {
      c = Rgb8{bgr[2], bgr[1], bgr[0]};
      ++bgr;
    }
  }
  return cloud;
}

sensor_msgs::PointCloud2 toPointCloud2(const ColoredPointCloud& cloud,
                                       const std_msgs::Header& header, std::uint32_t width,
                                       std::uint32_t height) {
  assert(cloud.colors.size() == static_cast<std::size_t>(cloud.size()));
  const auto n = static_cast<std::uint64_t>(cloud.size());
  if (width == 0) {
    width = static_cast<std::uint32_t>(n);
    height = n == 0 ? 0 : 1;
  } else if (std::uint64_t{width} * height != n) {
    throw std::invalid_argument(
        "toPointCloud2: width * height = " + std::to_string(std::uint64_t{width} * height) +
        " != cloud.size() = " + std::to_string(n));
  }
  sensor_msgs::PointCloud2 msg;
  msg.header = header;
  sensor_msgs::PointCloud2Modifier modifier(msg);
  modifier.setPointCloud2FieldsByString(2, "xyz", "rgb");
  modifier.resize(n);  // sets width = n, height = 1
  msg.width = width;
  msg.height = height;
  msg.row_step = width * msg.point_step;
  msg.is_bigendian = false;

  msg.is_dense = true;
  if (n == 0) return msg;  // the iterators take &data.front(): not on an empty buffer
  bool dense = true;
  sensor_msgs::PointCloud2Iterator<float> x(msg, "x");
  sensor_msgs::PointCloud2Iterator<float> y(msg, "y");
  sensor_msgs::PointCloud2Iterator<float> z(msg, "z");
  sensor_msgs::PointCloud2Iterator<std::uint8_t> bgr(msg, "rgb");
  for (Eigen::Index i = 0; i < cloud.size(); ++i, ++x, ++y, ++z, ++bgr) {
    const Eigen::Vector3f p = cloud.points.col(i);
    *x = p.x();
    *y = p.y();
    *z = p.z();
    dense = dense && p.allFinite();
    const Rgb8 c = cloud.colors[static_cast<std::size_t>(i)];
    bgr[0] = c.b;
    bgr[1] = c.g;
    bgr[2] = c.r;
    bgr[3] = 0;
  }
  msg.is_dense = dense;
  return msg;
}

Eigen::Isometry3d toIsometry(const geometry_msgs::Transform& msg) {
  geometry_msgs::Transform normalised = msg;
  Eigen::Quaterniond q(msg.rotation.w, msg.rotation.x, msg.rotation.y, msg.rotation.z);
  q.normalize();
  normalised.rotation.w = q.w();
  normalised.rotation.x = q.x();
  normalised.rotation.y = q.y();
  normalised.rotation.z = q.z();
  return tf2::transformToEigen(normalised);
}

Eigen::Isometry3d toIsometry(const geometry_msgs::Pose& msg) {
  geometry_msgs::Pose normalised = msg;
  Eigen::Quaterniond q(msg.orientation.w, msg.orientation.x, msg.orientation.y, msg.orientation.z);
  q.normalize();
  normalised.orientation.w = q.w();
  normalised.orientation.x = q.x();
  normalised.orientation.y = q.y();
  normalised.orientation.z = q.z();
  Eigen::Isometry3d T;
  tf2::fromMsg(normalised, T);
  return T;
}

geometry_msgs::Transform toTransformMsg(const Eigen::Isometry3d& T) {
  return tf2::eigenToTransform(T).transform;
}

geometry_msgs::Pose toPoseMsg(const Eigen::Isometry3d& T) { return tf2::toMsg(T); }

nav_msgs::OccupancyGrid toOccupancyGrid(const GridLayer<float>& traversability, double resolution_m,
                                        const std_msgs::Header& header, double origin_z_m) {
  if (!(resolution_m > 0.0)) {
    throw std::invalid_argument("toOccupancyGrid: resolution_m must be > 0, got " +
                                std::to_string(resolution_m));
  }
  nav_msgs::OccupancyGrid msg;
  msg.header = header;
  msg.info.map_load_time = header.stamp;
  msg.info.resolution = static_cast<float>(resolution_m);
  msg.info.width = static_cast<std::uint32_t>(traversability.width());
  msg.info.height = static_cast<std::uint32_t>(traversability.height());
  msg.info.origin.position.x = traversability.origin().x * resolution_m;
  msg.info.origin.position.y = traversability.origin().y * resolution_m;
  msg.info.origin.position.z = origin_z_m;
  msg.info.origin.orientation.w = 1.0;
  // Both are row-major from the origin corner, x fastest: the layout is the same.
  msg.data.resize(traversability.size());
  const auto& values = traversability.data();
  for (std::size_t i = 0; i < values.size(); ++i) {
    const float t = values[i];
    msg.data[i] =
        std::isnan(t)
            ? kOccupancyUnknown
            : static_cast<std::int8_t>(std::lround(100.0f * (1.0f - std::clamp(t, 0.0f, 1.0f))));
  }
  return msg;
}

GridLayer<float> fromOccupancyGrid(const nav_msgs::OccupancyGrid& msg) {
  const auto& o = msg.info.origin;
  if (std::abs(o.orientation.x) > 1e-9 || std::abs(o.orientation.y) > 1e-9 ||
      std::abs(o.orientation.z) > 1e-9) {
    throw std::invalid_argument("fromOccupancyGrid: info.origin is rotated");
  }
  const double res = msg.info.resolution;
  if (!(res > 0.0)) throw std::invalid_argument("fromOccupancyGrid: info.resolution must be > 0");
  const double cx = o.position.x / res;
  const double cy = o.position.y / res;
  if (std::abs(cx - std::round(cx)) > 1e-3 || std::abs(cy - std::round(cy)) > 1e-3) {
    throw std::invalid_argument("fromOccupancyGrid: info.origin is not on the cell lattice");
  }
  if (msg.data.size() != std::size_t{msg.info.width} * msg.info.height) {
    throw std::invalid_argument("fromOccupancyGrid: data.size() " +
                                std::to_string(msg.data.size()) + " != width * height");
  }
  GridLayer<float> layer(
      CellIndex{static_cast<int>(std::lround(cx)), static_cast<int>(std::lround(cy))},
      static_cast<int>(msg.info.width), static_cast<int>(msg.info.height));
  for (std::size_t i = 0; i < msg.data.size(); ++i) {
    const std::int8_t v = msg.data[i];
    layer.data()[i] = v < 0 ? std::numeric_limits<float>::quiet_NaN() : 1.0f - v / 100.0f;
  }
  return layer;
}

nav_msgs::Path toPathMsg(const std::vector<Eigen::Vector2d>& path_map,
                         const std_msgs::Header& header) {
  nav_msgs::Path path;
  path.header = header;
  path.poses.reserve(path_map.size());
  for (const Eigen::Vector2d& p : path_map) path.poses.push_back(toPoseStampedMsg(p, header));
  return path;
}

std::vector<Eigen::Vector2d> fromPathMsg(const nav_msgs::Path& msg) {
  std::vector<Eigen::Vector2d> path;
  path.reserve(msg.poses.size());
  for (const auto& pose : msg.poses) path.emplace_back(pose.pose.position.x, pose.pose.position.y);
  return path;
}

geometry_msgs::PoseStamped toPoseStampedMsg(const Eigen::Vector2d& point_map,
                                            const std_msgs::Header& header) {
  geometry_msgs::PoseStamped pose;
  pose.header = header;
  pose.pose.position.x = point_map.x();
  pose.pose.position.y = point_map.y();
  pose.pose.orientation.w = 1.0;
  return pose;
}

namespace {
constexpr double kCandidateHeight_m = 0.05;
constexpr double kCandidateDiameter_m = 0.08;
std_msgs::ColorRGBA candidateColor(bool blacklisted) {
  std_msgs::ColorRGBA color;
  color.a = 1.0f;
  color.r = blacklisted ? 0.5f : 0.1f;
  color.g = blacklisted ? 0.5f : 0.8f;
  color.b = blacklisted ? 0.5f : 1.0f;
  return color;
}
void requirePositiveResolution(double resolution_m) {
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    throw std::invalid_argument("resolution_m must be a positive number, got " +
                                std::to_string(resolution_m));
  }
}
}  // namespace

visualization_msgs::MarkerArray toCandidateMarkers(const std::vector<GoalCandidate>& candidates,
                                                   double resolution_m, const std::string& ns,
                                                   const std_msgs::Header& header) {
  requirePositiveResolution(resolution_m);
  visualization_msgs::Marker clear;
  clear.action = visualization_msgs::Marker::DELETEALL;
  visualization_msgs::Marker marker;
  marker.header = header;
  marker.ns = ns;
  marker.type = visualization_msgs::Marker::SPHERE_LIST;
  marker.action = visualization_msgs::Marker::ADD;
  marker.pose.orientation.w = 1.0;
  marker.scale.x = marker.scale.y = marker.scale.z = kCandidateDiameter_m;
  marker.points.reserve(candidates.size());
  marker.colors.reserve(candidates.size());
  for (const GoalCandidate& c : candidates) {
    geometry_msgs::Point p;
    p.x = (c.cell.x + 0.5) * resolution_m;
    p.y = (c.cell.y + 0.5) * resolution_m;
    p.z = kCandidateHeight_m;
    marker.points.push_back(p);
    marker.colors.push_back(candidateColor(c.blacklisted));
  }
  visualization_msgs::MarkerArray markers;
  markers.markers = {clear, marker};
  return markers;
}

std::vector<GoalCandidate> fromCandidateMarkers(const visualization_msgs::MarkerArray& msg,
                                                double resolution_m) {
  requirePositiveResolution(resolution_m);
  if (msg.markers.size() != 2 || msg.markers[0].action != visualization_msgs::Marker::DELETEALL ||
      msg.markers[1].type != visualization_msgs::Marker::SPHERE_LIST ||
      msg.markers[1].points.size() != msg.markers[1].colors.size()) {
    throw std::invalid_argument(
        "candidate markers: expected a DELETEALL marker and one SPHERE_LIST with a colour per "
        "point");
  }
  const visualization_msgs::Marker& list = msg.markers[1];
  std::vector<GoalCandidate> candidates(list.points.size());
  for (std::size_t i = 0; i < list.points.size(); ++i) {
    candidates[i].cell = CellIndex{static_cast<int>(std::floor(list.points[i].x / resolution_m)),
                                   static_cast<int>(std::floor(list.points[i].y / resolution_m))};
    candidates[i].blacklisted = list.colors[i].g < 0.7f;
  }
  return candidates;
}

MissionStatus toMissionStatus(const ExplorerStatus& s, const StatusContext& context,
                              const std_msgs::Header& header) {
  MissionStatus msg;
  msg.header = header;
  msg.state = toString(s.state);
  msg.reason = toString(s.reason);
  msg.reflex = toString(s.reflex);
  msg.detail = s.detail;
  msg.running = s.state == ExplorerState::kRunning;
  msg.finished = s.state == ExplorerState::kFinished;
  msg.has_goal = s.has_goal;
  msg.mission_time_s = context.mission_time_s;
  msg.explored_area_m2 = s.observed_area_m2;
  msg.haptic_samples = static_cast<std::uint32_t>(s.haptic_readings);
  msg.haptic_cells = static_cast<std::uint32_t>(s.haptic_cells);
  msg.training_samples = static_cast<std::uint32_t>(s.training_samples);
  msg.decisions = static_cast<std::uint32_t>(s.decisions);
  msg.samplings = static_cast<std::uint32_t>(s.samplings);
  msg.candidate_goals = static_cast<std::uint32_t>(context.candidate_goals);
  msg.camera_alive = s.camera_alive;
  msg.bumper_alive = s.bumper_alive;
  msg.camera_silent_s = context.camera_silent_s;
  msg.bumper_silent_s = context.bumper_silent_s;
  return msg;
}

}  // namespace haptic_exploration::nodes
