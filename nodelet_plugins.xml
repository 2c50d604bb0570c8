<class_libraries>
<!-- The robot stack (no simulator in it) and, apart, the Bullet simulator. -->
<library path="lib/libhaptic_exploration_robot_nodelets">
  <class name="haptic_exploration/ElevationMapper" type="haptic_exploration::nodes::ElevationMapper"
         base_class_type="nodelet::Nodelet">
    <description>PointCloud2 + tf to the coloured 2.5D elevation map; publishes map layers, traversability grid and changed tiles.</description>
  </class>
  <class name="haptic_exploration/HapticFuser" type="haptic_exploration::nodes::HapticFuser"
         base_class_type="nodelet::Nodelet">
    <description>Bumper torque to calibrated force (/bumper/force) and per-cell Kalman force fusion (eq. 9).</description>
  </class>
  <class name="haptic_exploration/ForceLearner" type="haptic_exploration::nodes::ForceLearner"
         base_class_type="nodelet::Nodelet">
    <description>Gaussian-process force prediction and entropy for apparent obstacles (eq. 12-13).</description>
  </class>
  <class name="haptic_exploration/Explorer" type="haptic_exploration::nodes::Explorer"
         base_class_type="nodelet::Nodelet">
    <description>Exploration strategy (Alg. 2), A*, reflexes and path following to /cmd_vel.</description>
  </class>
  <class name="haptic_exploration/RobotFrames" type="haptic_exploration::nodes::RobotFrames"
         base_class_type="nodelet::Nodelet">
    <description>The robot description's mounts (base_link to camera_link and bumper_link) and map to odom on /tf_static.</description>
  </class>
</library>
<library path="lib/libhaptic_exploration_sim_nodelets">
  <class name="haptic_exploration/HexapodSim" type="haptic_exploration::nodes::HexapodSim"
         base_class_type="nodelet::Nodelet">
    <description>Bullet hexapod simulator: /clock, RGB-D camera, odometry, tf, bumper torque; follows /cmd_vel.</description>
  </class>
</library>
</class_libraries>
