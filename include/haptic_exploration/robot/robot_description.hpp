#pragma once
// The robot's frames as one set of numbers: where the D435 and the haptic bumper sit on the
// hexapod's trunk. The ROS stack publishes them on /tf_static (robot_frames nodelet) and the
// bumper's moving frame from its joint angle; the simulator builds its camera and bumper from
// the same struct (config/robot.yaml), so a simulated and a real mount cannot disagree.
//
// Frames (REP-103/105): base_link (trunk centre, x forward, z up) -> camera_link (the D435's
// body frame, x forward, as realsense2_camera names it; the driver publishes camera_link ->
// its optical frames itself) and base_link -> bumper_link (the centre of the bumper plate's
// front face, x forward = the pushing direction).

#include <Eigen/Geometry>
#include <string>

#include "haptic_exploration/common/field_list.hpp"

namespace haptic_exploration {

/// A fixed transform parent -> child as static_transform_publisher takes it: translation, then
/// roll about x, pitch about y, yaw about z (R = Rz(yaw) Ry(pitch) Rx(roll)).
struct MountPose {
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
  double roll_rad = 0.0;
  double pitch_rad = 0.0;  ///< > 0 tilts the child's x below the parent's horizon
  double yaw_rad = 0.0;

  Eigen::Isometry3d transform() const;
  /// Empty if valid (finite, |angles| <= pi), else a message naming the first bad field.
  std::string validate() const;
};

template <class V>
void visitFields(V& v, MountPose& p) {
  v("x_m", p.x_m);
  v("y_m", p.y_m);
  v("z_m", p.z_m);
  v("roll_rad", p.roll_rad);
  v("pitch_rad", p.pitch_rad);
  v("yaw_rad", p.yaw_rad);
}

struct RobotDescription {
  std::string base_frame = "base_link";
  std::string camera_frame = "camera_link";  ///< realsense2_camera's camera_link
  std::string bumper_frame = "bumper_link";
  std::string bumper_joint = "bumper_hinge";  ///< its name in /bumper/joint_states
  /// base_link above the floor when the robot stands [m] (the hexapod's trunk centre).
  double base_height_m = 0.12;
  /// base_link -> camera_link: 12 cm ahead of the trunk centre, 25 cm above the floor, tilted
  /// 15 deg down (0.2618 rad) to see the ground from 0.4 m on.
  MountPose camera_mount{0.12, 0.0, 0.13, 0.0, 0.2617993877991494, 0.0};
  /// base_link -> bumper_link with the hinge at its preset angle (0): the plate's front face,
  /// ahead of the trunk, 9 cm above the floor.
  MountPose bumper_mount{0.19, 0.0, -0.03, 0.0, 0.0, 0.0};
  /// Hinge-to-plate lever arm [m]: the parallelogram moves the plate back by L sin(angle), and
  /// torque = F L, so 0.165 m gives Table 4's slope (0.17 N m -> 1.05 N).
  double bumper_arm_length_m = 0.165;

  Eigen::Isometry3d T_base_camera_link() const { return camera_mount.transform(); }
  /// base_link -> bumper_link at hinge angle `angle_rad` (> 0: plate pushed back). The
  /// parallelogram keeps the plate's orientation: a translation of -L sin(angle) along x.
  Eigen::Isometry3d T_base_bumper(double angle_rad) const;
  /// The camera's height above the floor when the robot stands [m].
  double cameraHeightAboveFloor() const;
  /// Empty if valid, else a message naming the first bad field ("camera_mount/z_m ...").
  std::string validate() const;
};

/// camera_link (x forward, y left, z up) -> an optical frame of realsense2_camera (REP-103:
/// z forward, x right, y down), as the driver publishes it.
Eigen::Isometry3d T_camera_link_optical();

/// The config keys of RobotDescription (config/robot.yaml).
template <class V>
void visitFields(V& v, RobotDescription& d) {
  v("base_frame", d.base_frame);
  v("camera_frame", d.camera_frame);
  v("bumper_frame", d.bumper_frame);
  v("bumper_joint", d.bumper_joint);
  v("base_height_m", d.base_height_m);
  visitNamespace(v, "camera_mount", d.camera_mount);
  visitNamespace(v, "bumper_mount", d.bumper_mount);
  v("bumper_arm_length_m", d.bumper_arm_length_m);
}

}  // namespace haptic_exploration
