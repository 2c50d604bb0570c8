#include "camera_input.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "conversions.hpp"
#include "haptic_exploration/common/depth_projection.hpp"
#include "image_conversions.hpp"
#include "node_log.hpp"

namespace haptic_exploration::nodes {
namespace {

bool hasColorField(const sensor_msgs::PointCloud2& msg) {
  for (const auto& f : msg.fields) {
    if (f.name == "rgb" || f.name == "rgba") return true;
  }
  return false;
}

bool anyFinitePoint(const ColoredPointCloud& cloud) {
  for (Eigen::Index i = 0; i < cloud.size(); ++i) {
    if (cloud.points.col(i).allFinite()) return true;
  }
  return false;
}

}  // namespace

CameraInput::CameraInput(ros::NodeHandle nh, tf2_ros::Buffer& tf, const std::string& map_frame,
                         const std::string& mode, int queue_size, std::string node,
                         const ElevationMapParams& sensor_model, FrameCallback on_frame)
    : tf_(tf),
      map_frame_(map_frame),
      node_(std::move(node)),
      on_frame_(std::move(on_frame)),
      depth_edges_(sensor_model) {
  const auto failure = [this](const std::string& frame,
                              tf2_ros::filter_failure_reasons::FilterFailureReason reason) {
    ++dropped_;
    NODE_WARN_THROTTLE(5.0, node_, "dropped a camera frame in '%s': no transform to '%s' (%s)",
                       frame.c_str(), map_frame_.c_str(),
                       reason == tf2_ros::filter_failure_reasons::OutTheBack
                           ? "older than the tf buffer"
                           : "unknown frame or queue full");
  };
  // The subscribers queue as many frames as the tf filter: a node that falls behind (a bag
  // replayed through a busy machine) drops only what it could not have used anyway.
  const auto subscriber_queue = static_cast<std::uint32_t>(std::max(2, queue_size));
  if (mode == "cloud") {
    cloud_sub_.subscribe(nh, "camera/depth/color/points", subscriber_queue);
    cloud_filter_ = std::make_unique<tf2_ros::MessageFilter<sensor_msgs::PointCloud2>>(
        cloud_sub_, tf_, map_frame_, static_cast<std::uint32_t>(queue_size), nh);
    cloud_filter_->registerCallback(&CameraInput::onCloud, this);
    cloud_filter_->registerFailureCallback(
        [failure](const sensor_msgs::PointCloud2ConstPtr& msg,
                  tf2_ros::filter_failure_reasons::FilterFailureReason reason) {
          failure(msg->header.frame_id, reason);
        });
  } else if (mode == "depth") {
    depth_sub_.subscribe(nh, "camera/aligned_depth_to_color/image_raw", subscriber_queue);
    color_sub_.subscribe(nh, "camera/color/image_raw", subscriber_queue);
    info_sub_.subscribe(nh, "camera/aligned_depth_to_color/camera_info", subscriber_queue);
    depth_filter_ = std::make_unique<tf2_ros::MessageFilter<Image>>(
        depth_sub_, tf_, map_frame_, static_cast<std::uint32_t>(queue_size), nh);
    depth_filter_->registerFailureCallback(
        [failure](const sensor_msgs::ImageConstPtr& msg,
                  tf2_ros::filter_failure_reasons::FilterFailureReason reason) {
          failure(msg->header.frame_id, reason);
        });
    // Colour and depth of one realsense frameset carry stamps a few ms apart: approximate
    // matching within the queue; camera_info shares the depth stamp.
    sync_ = std::make_unique<message_filters::Synchronizer<SyncPolicy>>(
        SyncPolicy(static_cast<std::uint32_t>(queue_size) + 5), *depth_filter_, color_sub_,
        info_sub_);
    sync_->registerCallback(&CameraInput::onDepth, this);
  } else {
    throw std::invalid_argument("camera_input must be cloud or depth, got '" + mode + "'");
  }
}

void CameraInput::onCloud(const sensor_msgs::PointCloud2ConstPtr& msg) {
  try {
    cloud_ = fromPointCloud2(*msg);
    if (msg->height > 1) {
      depth_edges_.apply(cloud_, static_cast<int>(msg->width), static_cast<int>(msg->height));
    }
  } catch (const std::exception& e) {
    drop("cloud on " + cloud_sub_.getTopic() + " dropped: " + e.what());
    return;
  }
  if (!warned_colourless_ && !hasColorField(*msg)) {
    warned_colourless_ = true;
    NODE_WARN(node_,
              "the cloud on %s has no rgb field: geometry is mapped, but the force learning needs "
              "colour (realsense2_camera: filters:=pointcloud with the colour stream on)",
              cloud_sub_.getTopic().c_str());
  }
  if (msg->height <= 1 && depth_edges_.enabled() && !warned_unorganised_ && cloud_.size() > 0) {
    warned_unorganised_ = true;
    NODE_WARN(node_,
              "the cloud on %s is unorganised (height 1): its depth edges (flying pixels, stereo "
              "mismatches) cannot be found and are mapped as they come (realsense2_camera: "
              "ordered_pc:=true, or camera_input:=depth)",
              cloud_sub_.getTopic().c_str());
  }
  deliver(msg->header.frame_id, msg->header.stamp);
}

void CameraInput::onDepth(const sensor_msgs::ImageConstPtr& depth,
                          const sensor_msgs::ImageConstPtr& color,
                          const sensor_msgs::CameraInfoConstPtr& info) {
  try {
    const CameraIntrinsics intrinsics = fromCameraInfo(*info);
    if (intrinsics.width != static_cast<int>(depth->width) ||
        intrinsics.height != static_cast<int>(depth->height) || color->width != depth->width ||
        color->height != depth->height) {
      throw std::invalid_argument(
          "depth " + std::to_string(depth->width) + " x " + std::to_string(depth->height) +
          ", colour " + std::to_string(color->width) + " x " + std::to_string(color->height) +
          ", camera_info " + std::to_string(intrinsics.width) + " x " +
          std::to_string(intrinsics.height) + ": the depth must be aligned to colour");
    }
    depth_m_ = fromDepthImage(*depth);
    depth_edges_.apply(depth_m_, intrinsics);
    // Organised: the cloud keeps the image's size, so it is not reallocated frame after frame
    // (the map skips the NaN points of pixels without a return).
    projectDepthImageOrganized(intrinsics, depth_m_, fromColorImage(*color), cloud_);
  } catch (const std::exception& e) {
    drop("depth frame on " + depth_sub_.getTopic() + " dropped: " + e.what());
    return;
  }
  deliver(depth->header.frame_id, depth->header.stamp);
}

void CameraInput::deliver(const std::string& frame_id, ros::Time stamp) {
  if (!anyFinitePoint(cloud_)) {
    drop("a camera frame without one valid point (all NaN, or nothing in range)");
    return;
  }
  Eigen::Isometry3d T_map_sensor;
  try {
    T_map_sensor = toIsometry(tf_.lookupTransform(map_frame_, frame_id, stamp).transform);
  } catch (const tf2::TransformException& e) {
    drop(std::string("camera frame dropped: ") + e.what());
    return;
  }
  ++frames_;
  on_frame_(CameraFrame{cloud_, T_map_sensor, stamp, frame_id});
}

void CameraInput::drop(const std::string& why) {
  ++dropped_;
  NODE_WARN_THROTTLE(5.0, node_, "%s", why.c_str());
}

}  // namespace haptic_exploration::nodes
