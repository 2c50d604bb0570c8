#pragma once
// The camera as a node receives it, either realsense2_camera output (`camera_input`):
//   cloud  camera/depth/color/points (PointCloud2 with packed rgb), held in a
//          tf2_ros::MessageFilter until map <- its frame is known;
//   depth  camera/aligned_depth_to_color/image_raw (16UC1 mm or 32FC1 m, held by the same
//          filter), camera/color/image_raw and camera/aligned_depth_to_color/camera_info,
//          matched by message_filters' ApproximateTime policy and back-projected with the
//          camera_info intrinsics (projectDepthImage): no pointcloud filter on the camera host.
// Either way the node gets one coloured cloud in the sensor frame and its pose in the map, with
// the depth edges out (DepthEdgeFilter: flying pixels, stereo mismatches): always on the depth
// path, on the cloud path when the cloud is organised (realsense2_camera's
// ordered_pc:=true); an unorganised cloud is mapped as it comes, with one warning.

#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/synchronizer.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/message_filter.h>

#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <string>

#include "haptic_exploration/map/colored_point_cloud.hpp"
#include "haptic_exploration/map/depth_edge_filter.hpp"

namespace haptic_exploration::nodes {

/// One camera frame: the cloud in the sensor frame, where the sensor was, and when.
struct CameraFrame {
  const ColoredPointCloud& cloud_sensor;
  Eigen::Isometry3d T_map_sensor;
  ros::Time stamp;
  std::string frame_id;
};

class CameraInput {
 public:
  using FrameCallback = std::function<void(const CameraFrame&)>;

  /// @param mode "cloud" or "depth" (@throw std::invalid_argument otherwise)
  /// @param node the node's name for log lines
  /// @param sensor_model the map's noise model and depth_edge_sigmas, for the depth edges
  CameraInput(ros::NodeHandle nh, tf2_ros::Buffer& tf, const std::string& map_frame,
              const std::string& mode, int queue_size, std::string node,
              const ElevationMapParams& sensor_model, FrameCallback on_frame);
  CameraInput(const CameraInput&) = delete;
  CameraInput& operator=(const CameraInput&) = delete;

  /// Messages that arrived but gave no usable frame (conversion errors, no valid point, no
  /// transform): what diagnostics count.
  std::size_t droppedFrames() const { return dropped_; }
  std::size_t frames() const { return frames_; }

 private:
  using Image = sensor_msgs::Image;
  using Info = sensor_msgs::CameraInfo;
  using SyncPolicy = message_filters::sync_policies::ApproximateTime<Image, Image, Info>;

  void onCloud(const sensor_msgs::PointCloud2ConstPtr& msg);
  void onDepth(const sensor_msgs::ImageConstPtr& depth, const sensor_msgs::ImageConstPtr& color,
               const sensor_msgs::CameraInfoConstPtr& info);
  void deliver(const std::string& frame_id, ros::Time stamp);
  void drop(const std::string& why);

  tf2_ros::Buffer& tf_;
  std::string map_frame_;
  std::string node_;
  FrameCallback on_frame_;
  ColoredPointCloud cloud_;  // reused: no allocation per frame once sized
  DepthEdgeFilter depth_edges_;
  std::vector<float> depth_m_;  // the depth image being filtered

  message_filters::Subscriber<sensor_msgs::PointCloud2> cloud_sub_;
  std::unique_ptr<tf2_ros::MessageFilter<sensor_msgs::PointCloud2>> cloud_filter_;
  message_filters::Subscriber<Image> depth_sub_, color_sub_;
  message_filters::Subscriber<Info> info_sub_;
  std::unique_ptr<tf2_ros::MessageFilter<Image>> depth_filter_;
  std::unique_ptr<message_filters::Synchronizer<SyncPolicy>> sync_;

  bool warned_colourless_ = false;
  bool warned_unorganised_ = false;
  std::size_t frames_ = 0;
  std::size_t dropped_ = 0;
};

}  // namespace haptic_exploration::nodes
