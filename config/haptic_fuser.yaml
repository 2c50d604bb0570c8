# haptic_fuser parameters (private namespace). Generated from the core's config structs by
# `rosrun haptic_exploration config_dump config`: the structs' defaults (Table 3 of the
# paper where it gives one) and the simulated mission's values of test/ros/config_specs.hpp.
# Edit freely: unknown keys are warned about and invalid values stop the node and the
# mission tool naming the key.
calibration_kind: "spline"
calibration_torques_Nm: [0.0, 0.17, 0.34, 0.51, 0.6, 0.79, 10.0]
calibration_forces_N: [0.0, 1.05, 2.02, 3.1, 4.09, 6.34, 1.0e+05]
min_contact_force_N: 0.3
map_frame: "map"
tile_size: 16
update_rate_Hz: 2.0
full_update_period_s: 0.0
bumper_timeout_s: 1.0
diagnostics:
  min_camera_rate_Hz: 2.0
  min_bumper_rate_Hz: 20.0
  max_stamp_age_s: 2.0
  max_future_s: 5.0
haptic:
  cell_size_m: 0.05  # Table 3: d_nu
  bumper_width_m: 0.3
  fuser:
    sensor_variance: 0.01  # Table 3: sigma_sensor^2
    initial_variance: 1.0
