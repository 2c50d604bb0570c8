# force_learner parameters (private namespace). Generated from the core's config structs by
# `rosrun haptic_exploration config_dump config`: the structs' defaults (Table 3 of the
# paper where it gives one) and the simulated mission's values of test/ros/config_specs.hpp.
# Edit freely: unknown keys are warned about and invalid values stop the node and the
# mission tool naming the key.
map_frame: "map"
tile_size: 16
update_rate_Hz: 1.0
full_update_period_s: 0.0
max_training_force_N: 6.34
predictor:
  descriptor: ab  # ab | hist
  gp:
    noise_variance: 0.1  # Table 3: sigma_n^2
    signal_stddev: 1.0  # Table 3: sigma_exp
    lengthscale: 1.0  # Table 3: l_exp (0.4 for hist)
  descriptor_quantum: 0.01
histogram:
  radius_m: 0.15  # Table 3: r_hist
  cell_size_m: 0.05
