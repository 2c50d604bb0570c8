# explorer parameters (private namespace). Generated from the core's config structs by
# `rosrun haptic_exploration config_dump config`: the structs' defaults (Table 3 of the
# paper where it gives one) and the simulated mission's values of test/ros/config_specs.hpp.
# Edit freely: unknown keys are warned about and invalid values stop the node and the
# mission tool naming the key.
map_frame: "map"
control_rate_Hz: 10.0
map_rate_Hz: 1.0
full_update_period_s: 0.0
tile_size: 16
cloud_queue_size: 5
max_linear_mps: 0.1
max_angular_radps: 0.5
camera_timeout_s: 5.0
bumper_timeout_s: 5.0
home_xy_m: []
diagnostics:
  min_camera_rate_Hz: 2.0
  min_bumper_rate_Hz: 20.0
  max_stamp_age_s: 2.0
  max_future_s: 5.0
explorer:
  terrain:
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
    geometry:
      unknown_neighbours: ignore  # ignore | obstacle
    distance:
      robot_radius_m: 0.2
      penalty_weight: 1.0
      penalty_range_m: 0.6
      unknown_is_obstacle: false
    haptic:
      cell_size_m: 0.05  # Table 3: d_nu
      bumper_width_m: 0.3
      fuser:
        sensor_variance: 0.01  # Table 3: sigma_sensor^2
        initial_variance: 1.0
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
    information_gain:
      sensor_range_m: 2.0  # Table 3: delta_sensor
      resolution_m: 0.05
    max_training_force_N: 6.34
    # a stall is not fused into the edge's cells whose appearance is surely passable
    spare_known_passable_from_stalls: true
    window_margin_m: 2.2
  strategy:
    probe_entropy_tolerance_nat: 0.1  # the cheapest within it of the top; 0: eq. (25) as written
    probe_footprint_radius_m: 0.0  # rank by the mean I_predict under the plate within this radius; 0: the cell alone
    explore_through_passable_obstacles: true  # a curtain learned passable leads into unknown space
    passage_reach_m: 0.5  # ... when an unobserved cell lies this close to it
    passage_min_unknown_m2: 1.0  # ... in an unobserved region this large, or one reaching the map edge
    cluster_radius_m: 1.0  # Table 3: d_cl
    min_cluster_size: 10  # Table 3: n_cl^thr
    prediction_goal_clearance_m: 0.25
    blacklist_duration_s: 600.0
    blacklist_radius_m: 0.5
    probe_blacklist_radius_m: 0.5
    progress_timeout_s: 30.0
    min_progress_m: 0.1
    min_goal_distance_m: 0.25
    max_reported_candidates: 100
  frontier:
    potential_scale: 3.0
    gain_scale: 1.0
    min_frontier_size_m: 0.75
    progress_timeout_s: 30.0
    blacklist_tolerance_m: 0.25
    max_reported_candidates: 100
  reflexes:
    obstacle_approach_distance_m: 0.25
    push_timeout_s: 10.0
    sampling_duration_s: 2.0
    backoff_duration_s: 8.0
    push_speed_mps: 0.05
    push_stall_timeout_s: 20.0
    push_stall_distance_m: 0.1
    sampling_speed_mps: 0.05
    backoff_speed_mps: 0.05
  follower:
    max_linear_mps: 0.1
    max_angular_radps: 0.5
    turn_in_place_threshold_rad: 0.6
    lookahead_m: 0.3
    goal_tolerance_m: 0.1
    heading_gain_per_s: 1.5
    slowdown_distance_m: 0.3
  replan_period_s: 1.0
  contact_force_N: 0.2
  contact_settle_distance_m: 0.0
  escape_radius_m: 0.3
  max_escape_radius_m: 1.2
  obstacle_lookahead_m: 1.0
  min_information_gain: 10.0
  max_explore_distance_m: 0.0
  max_goal_commitment_s: 60.0
  finish_when_only_blacklisted_s: 60.0
  blocked_turn_rate_radps: 0.3
  look_around_rate_radps: 0.5
