# force_learner parameters (private namespace). Generated from the core's config
# structs by `rosrun haptic_exploration config_dump config`; every value is the
# struct's own default (Table 3 of the paper where it gives one). Edit freely: unknown
# keys are warned about and invalid values stop the node naming the field.
map_frame: "map"
tile_size: 16
update_rate_hz: 1.0
full_update_period_s: 0.0
max_training_force_N: 6.34
max_step_height_m: 0.12
predictor:
  descriptor: ab  # ab | hist
  gp:
    noise_variance: 0.1  # Table 3: sigma_n^2
    signal_stddev: 1.0  # Table 3: sigma_exp
    lengthscale: 1.0  # Table 3: l_exp (0.4 for hist)
  traversable_force_N: 2.0  # Table 3: F_trav
  entropy_threshold_nat: 0.26  # Table 3: I_thr
  descriptor_quantum: 0.01
histogram:
  radius_m: 0.15  # Table 3: r_hist
  cell_size_m: 0.05
