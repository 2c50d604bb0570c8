# hexapod_sim parameters (private namespace). Generated from the core's config structs by
# `rosrun haptic_exploration config_dump config`: the structs' defaults (Table 3 of the
# paper where it gives one) and the simulated mission's values of test/ros/config_specs.hpp.
# Edit freely: unknown keys are warned about and invalid values stop the node and the
# mission tool naming the key.
cmd_vel_timeout_s: 0.5
step_s: 0.005
odom_frame: "odom"
optical_frame: "camera_color_optical_frame"
lockstep_topic: "explorer/status"
max_lead_s: 0.2
lockstep_timeout_s: 5.0
sim:
  physics_step_s: 0.0033333333333333335
  bumper_rate_Hz: 300.0
  odometry_rate_Hz: 200.0
  robot_model: fast  # fast | multibody
  bumper_torque_noise_Nm: 0.005
  odom_scale_drift: 0.0
  odom_yaw_drift_rad_per_m: 0.0
  odom_noise_m: 0.0
  robot_mass_kg: 2.0
  traction_coefficient: 0.7
  velocity_time_constant_s: 0.08
  max_speed_mps: 0.3
  max_yaw_rate_radps: 1.0
  gait_cycle_s: 0.8
  bumper_kp_Nm_per_rad: 25.0
  bumper_kd_Nms_per_rad: 0.15
  bumper_torque_limit_Nm: 3.0
  bumper_max_deflection_deg: 25.0
  include_robot_in_scene: false
camera:
  width: 320
  height: 240
  horizontal_fov_deg: 87.0
  vertical_fov_deg: 58.0
  min_range_m: 0.2
  max_range_m: 4.0
  rate_Hz: 5.0
  near_clip_m: 0.01
  lighting_enabled: true
  ambient: 0.85
  diffuse: 0.15
  noise:
    enabled: true
    sigma_base_m: 0.001
    sigma_range2_per_m: 0.0036
    mismatch_fraction: 0.01
    mismatch_max_px: 1.75
    focal_baseline_px_m: 16.85
    edge_relative_jump: 0.1
    edge_flying_fraction: 0.6
    edge_hole_fraction: 0.3
    hole_blobs: 60
    hole_max_radius_width_fraction: 0.0125
    dark_luminance_max: 25
    dark_invalid_fraction: 0.9
