# robot_frames parameters (private namespace). Generated from the core's config structs by
# `rosrun haptic_exploration config_dump config`: the structs' defaults (Table 3 of the
# paper where it gives one) and the simulated mission's values of test/ros/config_specs.hpp.
# Edit freely: unknown keys are warned about and invalid values stop the node and the
# mission tool naming the key.
map_frame: "map"
odom_frame: "odom"
