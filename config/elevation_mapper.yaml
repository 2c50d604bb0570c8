# elevation_mapper parameters (private namespace). Generated from the core's config structs by
# `rosrun haptic_exploration config_dump config`: the structs' defaults (Table 3 of the
# paper where it gives one) and the simulated mission's values of test/ros/config_specs.hpp.
# Edit freely: unknown keys are warned about and invalid values stop the node and the
# mission tool naming the key.
map_frame: "map"
tile_size: 16
update_rate_Hz: 2.0
view_rate_Hz: 1.0
full_update_period_s: 0.0
cloud_queue_size: 5
diagnostics:
  min_camera_rate_Hz: 2.0
  min_bumper_rate_Hz: 20.0
  max_stamp_age_s: 2.0
  max_future_s: 5.0
map:
  cell_size_m: 0.05  # Table 3: d_nu
  min_range_m: 0.15
  max_range_m: 4.0
  max_extent_m: 100.0
  noise_sigma_base_m: 0.001
  noise_sigma_range2_per_m: 0.005
  depth_edge_sigmas: 4.0
  min_variance_m2: 1.0e-06
  outlier_gate_sigmas: 3.0
  rejection_variance_growth: 10.0
  top_band_sigmas: 3.0
  color_min_weight: 0.0625
  carving_enabled: true
  carving_every_n_clouds: 5
  carving_resolution_m: 0.1
  carving_ray_stride: 31
  carving_margin_m: 0.03
traversability:
  unknown_neighbours: ignore  # ignore | obstacle
