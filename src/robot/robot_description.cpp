#include "haptic_exploration/robot/robot_description.hpp"

#include <cmath>

namespace haptic_exploration {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string checkFrame(const char* key, const std::string& frame) {
  if (frame.empty()) return std::string(key) + " must not be empty";
  if (frame.front() == '/') return std::string(key) + " must not start with '/' (tf2 frames)";
  return {};
}

}  // namespace

Eigen::Isometry3d MountPose::transform() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(x_m, y_m, z_m);
  return T;
}

std::string MountPose::validate() const {
  const std::pair<const char*, double> lengths[] = {{"x_m", x_m}, {"y_m", y_m}, {"z_m", z_m}};
  for (const auto& [key, value] : lengths) {
    if (!(std::isfinite(value) && std::abs(value) <= 10.0)) {
      return std::string(key) + " must be finite and within 10 m of the parent frame";
    }
  }
  const std::pair<const char*, double> angles[] = {
      {"roll_rad", roll_rad}, {"pitch_rad", pitch_rad}, {"yaw_rad", yaw_rad}};
  for (const auto& [key, value] : angles) {
    if (!(std::isfinite(value) && std::abs(value) <= kPi)) {
      return std::string(key) + " must be finite and in [-pi, pi]";
    }
  }
  return {};
}

Eigen::Isometry3d RobotDescription::T_base_bumper(double angle_rad) const {
  Eigen::Isometry3d T = bumper_mount.transform();
  T.translate(Eigen::Vector3d(-bumper_arm_length_m * std::sin(angle_rad), 0.0, 0.0));
  return T;
}

double RobotDescription::cameraHeightAboveFloor() const { return base_height_m + camera_mount.z_m; }

std::string RobotDescription::validate() const {
  for (const auto& [key, frame] :
       {std::pair<const char*, const std::string&>{"base_frame", base_frame},
        {"camera_frame", camera_frame},
        {"bumper_frame", bumper_frame}}) {
    if (std::string m = checkFrame(key, frame); !m.empty()) return m;
  }
  if (base_frame == camera_frame || base_frame == bumper_frame || camera_frame == bumper_frame) {
    return "base_frame, camera_frame and bumper_frame must differ";
  }
  if (bumper_joint.empty()) return "bumper_joint must not be empty";
  if (!(std::isfinite(base_height_m) && base_height_m > 0.0 && base_height_m < 2.0)) {
    return "base_height_m must be in (0, 2)";
  }
  if (std::string m = camera_mount.validate(); !m.empty()) return "camera_mount/" + m;
  if (std::string m = bumper_mount.validate(); !m.empty()) return "bumper_mount/" + m;
  if (!(cameraHeightAboveFloor() > 0.0)) {
    return "camera_mount/z_m puts the camera below the floor (base_height_m + z_m <= 0)";
  }
  if (!(std::isfinite(bumper_arm_length_m) && bumper_arm_length_m > 0.0 &&
        bumper_arm_length_m <= 0.5)) {
    return "bumper_arm_length_m must be in (0, 0.5]";
  }
  return {};
}

Eigen::Isometry3d T_camera_link_optical() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  // Columns: the optical x (right), y (down), z (forward) in camera_link (x forward, y left).
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return T;
}

}  // namespace haptic_exploration
