# elevation_mapper parameters (private namespace). Generated from the core's config
# structs by `rosrun haptic_exploration config_dump config`; every value is the
# struct's own default (Table 3 of the paper where it gives one). Edit freely: unknown
# keys are warned about and invalid values stop the node naming the field.
map_frame: "map"
tile_size: 16
update_rate_hz: 2.0
view_rate_hz: 1.0
full_update_period_s: 0.0
f_trav_n: 2.0
cloud_queue_size: 5
map:
  cell_size_m: 0.05  # Table 3: d_nu
  min_range_m: 0.15
  max_range_m: 4.0
  noise_sigma_base_m: 0.001
  noise_sigma_range2_per_m: 0.005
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
  max_step_height_m: 0.12  # Table 3: t_trav
  unknown_neighbours: ignore  # ignore | obstacle
