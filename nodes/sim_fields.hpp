#pragma once
// Field lists of the simulator's config structs: one place that names every YAML key of
// config/hexapod_sim.yaml (read by ParamReader, compared to the defaults by the config test).

#include "haptic_exploration/sim/rgbd_camera.hpp"
#include "haptic_exploration/sim/simulator.hpp"
#include "parameters.hpp"

namespace haptic_exploration::sim {

template <class V>
void visitFields(V& v, SimulatorParams& p) {
  v("physics_step_s", p.physics_step_s);
  v("bumper_rate_hz", p.bumper_rate_hz);
  v("odometry_rate_hz", p.odometry_rate_hz);
  v("real_time_factor", p.real_time_factor);
  v("seed", p.seed);
  v.enumeration("robot_model", p.robot_model,
                {{"fast", RobotModel::kFast}, {"multibody", RobotModel::kMultibody}});
  v("bumper_torque_noise_Nm", p.bumper_torque_noise_Nm);
  v("odom_scale_drift", p.odom_scale_drift);
  v("odom_yaw_drift_rad_per_m", p.odom_yaw_drift_rad_per_m);
  v("odom_noise_m", p.odom_noise_m);
  v("robot_mass_kg", p.robot_mass_kg);
  v("trunk_height_m", p.trunk_height_m);
  v("traction_coefficient", p.traction_coefficient);
  v("velocity_time_constant_s", p.velocity_time_constant_s);
  v("max_speed_mps", p.max_speed_mps);
  v("max_yaw_rate_rps", p.max_yaw_rate_rps);
  v("gait_cycle_s", p.gait_cycle_s);
  v("bumper_arm_length_m", p.bumper_arm_length_m);
  v("bumper_kp_Nm_per_rad", p.bumper_kp_Nm_per_rad);
  v("bumper_kd_Nms_per_rad", p.bumper_kd_Nms_per_rad);
  v("bumper_torque_limit_Nm", p.bumper_torque_limit_Nm);
  v("bumper_max_deflection_deg", p.bumper_max_deflection_deg);
  v("camera_height_m", p.camera_height_m);
  v("camera_forward_m", p.camera_forward_m);
  v("camera_pitch_down_deg", p.camera_pitch_down_deg);
  v("include_robot_in_scene", p.include_robot_in_scene);
}

template <class V>
void visitFields(V& v, RgbdCameraParams& p) {
  v("width", p.width);
  v("height", p.height);
  v("horizontal_fov_deg", p.horizontal_fov_deg);
  v("vertical_fov_deg", p.vertical_fov_deg);
  v("min_range_m", p.min_range_m);
  v("max_range_m", p.max_range_m);
  v("rate_hz", p.rate_hz);
  v("depth_noise_coeff_per_m", p.depth_noise_coeff_per_m);
  v("near_clip_m", p.near_clip_m);
  v("lighting_enabled", p.lighting_enabled);
  v("ambient", p.ambient);
  v("diffuse", p.diffuse);
  v("seed", p.seed);
}

}  // namespace haptic_exploration::sim
