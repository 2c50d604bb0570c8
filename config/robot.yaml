# robot: the robot description (frames, camera and bumper mounts), loaded into
# ~robot of every node that needs a robot frame and read by the simulator and
# haptic_exploration_mission; robot.launch's mount arguments override it.
# Generated from the core's config structs by
# `rosrun haptic_exploration config_dump config`: the structs' defaults (Table 3 of the
# paper where it gives one) and the simulated mission's values of test/ros/config_specs.hpp.
# Edit freely: unknown keys are warned about and invalid values stop the node and the
# mission tool naming the key.
base_frame: "base_link"
camera_frame: "camera_link"
bumper_frame: "bumper_link"
bumper_joint: "bumper_hinge"
base_height_m: 0.12
camera_mount:
  x_m: 0.12
  y_m: 0.0
  z_m: 0.13
  roll_rad: 0.0
  pitch_rad: 0.2617993877991494
  yaw_rad: 0.0
bumper_mount:
  x_m: 0.19
  y_m: 0.0
  z_m: -0.03
  roll_rad: 0.0
  pitch_rad: 0.0
  yaw_rad: 0.0
bumper_arm_length_m: 0.165
