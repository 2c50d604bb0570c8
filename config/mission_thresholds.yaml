# mission_thresholds (loaded into ~thresholds of every node that uses them, read by
# haptic_exploration_mission). Generated from the core's config structs by
# `rosrun haptic_exploration config_dump config`: the structs' defaults (Table 3 of the
# paper where it gives one) and the simulated mission's values of test/ros/config_specs.hpp.
# Edit freely: unknown keys are warned about and invalid values stop the node and the
# mission tool naming the key.
t_trav_m: 0.12  # Table 3: t_trav
f_trav_N: 2.0  # Table 3: F_trav
i_thr_nat: 0.26  # Table 3: I_thr
