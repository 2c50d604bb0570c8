# The bumper calibration of the outdoor experiment (worlds/outdoor_terrains.yaml), as node
# parameters: `rosparam load` it at the root (escape_mission.launch does for
# world:=outdoor_terrains), and haptic_exploration_mission lays it over its config for that world
# when the config keeps Table 4.
#
# The paper calibrated its bumper for each experiment; outdoors it fitted a cubic polynomial to
# torque and force measurements (Sec. 5.3, Fig. 13), under which the tree trunk reads 13.9 N and
# the rocks 12.3 N (Table 5). Table 4, the indoor calibration, ends in a limit row (10 N m ->
# 1e5 N) that turns every torque above 0.79 N m into "more than calibrated for": a stall at the
# legs' traction limit reads ~2 kN through it. These pairs are the simulated bumper's static
# torque and force (src/sim/bumper_servo.cpp: the servo force F = tau / (L cos theta) on the
# plate, the hinge at theta = tau / k_p; L = 0.165 m of config/robot.yaml, k_p = 25 N m/rad of
# config/hexapod_sim.yaml) every 0.25 N m up to the servo's 3 N m limit, fitted by the same cubic.
# Up to 0.51 N m they agree with Table 4 within 0.05 N; test/sim/outdoor_push_test.cpp recomputes
# them from the simulator's parameters.
haptic_fuser:
  calibration_kind: "polynomial"
  calibration_torques_Nm: [0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.25, 2.5, 2.75, 3.0]
  calibration_forces_N: [0.0, 1.515, 3.031, 4.548, 6.065, 7.585, 9.107, 10.632, 12.160, 13.692,
                         15.228, 16.768, 18.314]
# The GP learns forces up to the largest one the calibration measures: Table 4's last measured
# row (6.34 N, config/explorer.yaml) indoors, this cubic's last pair (18.31 N) here, so a stall
# at the legs' traction limit (~14 N) is learned as it reads.
explorer:
  explorer:
    terrain:
      max_training_force_N: 18.31
