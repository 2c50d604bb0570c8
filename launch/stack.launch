<?xml version="1.0"?>
<!-- The perception-learning-exploration stack without a robot: what runs on the Jetson against
     the real drivers (robot.launch) or against the simulator (escape_mission.launch).
     Topics are the DESIGN.md names, relative, so a <group ns> or <remap> moves them. -->
<launch>
  <arg name="learning" default="true"/>        <!-- false: the paper's baseline -->
  <!-- proposed | baseline (the paper's) | frontier (explore_lite's: obstacles are walls) -->
  <arg name="mode" default="proposed"/>
  <arg name="single_process" default="false"/> <!-- true: one nodelet manager, zero-copy -->
  <arg name="manager" default="haptic_exploration_manager"/>
  <!-- true: load into a manager started elsewhere (realsense2_camera's rs_camera.launch
       external_manager:=true manager:=<name>), for zero-copy clouds from the driver -->
  <arg name="external_manager" default="false"/>
  <!-- The robot description (config/robot.yaml format): the mounts robot_frames publishes -->
  <arg name="robot" default="$(find haptic_exploration)/config/robot.yaml"/>
  <!-- true: map -> odom = identity (no localisation); false: a localisation publishes it -->
  <arg name="static_map_to_odom" default="true"/>
  <!-- cloud: realsense's PointCloud2; depth: its aligned depth + colour + camera_info -->
  <arg name="camera_input" default="cloud"/>
  <param name="explorer/camera_input" value="$(arg camera_input)"/>
  <param name="elevation_mapper/camera_input" value="$(arg camera_input)"/>
  <arg name="extra_config" default=""/>        <!-- YAML merged into every node, e.g. robot -->
  <arg name="autostart" default="true"/>       <!-- start the mission without a service call -->
  <!-- The explorer runs the whole terrain model (map, haptics, GP) itself and publishes its
       layers; true adds the standalone elevation_mapper and force_learner views of the same core
       classes (for mapping or learning without exploring; they repeat the explorer's work). -->
  <arg name="standalone_views" default="false"/>
  <!-- true: the launch ends when the explorer exits (it does after writing a mission report) -->
  <arg name="explorer_required" default="false"/>

  <node if="$(eval single_process and not external_manager)" pkg="nodelet" type="nodelet"
        name="$(arg manager)"
        args="manager" output="screen" required="true">
    <param name="num_worker_threads" value="4"/>
  </node>

  <!-- base_link -> camera_link / bumper_link (and map -> odom) on /tf_static -->
  <group>
    <param name="robot_frames/static_map_to_odom" value="$(arg static_map_to_odom)"/>
    <include file="$(find haptic_exploration)/launch/include/node.launch.xml">
      <arg name="name" value="robot_frames"/>
      <arg name="plugin" value="haptic_exploration/RobotFrames"/>
      <arg name="thresholds" value=""/>
      <arg name="robot" value="$(arg robot)"/>
      <arg name="single_process" value="$(arg single_process)"/>
      <arg name="manager" value="$(arg manager)"/>
    </include>
  </group>

  <include if="$(arg standalone_views)" file="$(find haptic_exploration)/launch/include/node.launch.xml">
    <arg name="name" value="elevation_mapper"/>
    <arg name="plugin" value="haptic_exploration/ElevationMapper"/>
    <arg name="single_process" value="$(arg single_process)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="extra_config" value="$(arg extra_config)"/>
    <arg name="robot" value="$(arg robot)"/>
  </include>
  <include file="$(find haptic_exploration)/launch/include/node.launch.xml">
    <arg name="name" value="haptic_fuser"/>
    <arg name="plugin" value="haptic_exploration/HapticFuser"/>
    <arg name="single_process" value="$(arg single_process)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="extra_config" value="$(arg extra_config)"/>
    <arg name="robot" value="$(arg robot)"/>
  </include>
  <include if="$(arg standalone_views)" file="$(find haptic_exploration)/launch/include/node.launch.xml">
    <arg name="name" value="force_learner"/>
    <arg name="plugin" value="haptic_exploration/ForceLearner"/>
    <arg name="single_process" value="$(arg single_process)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="extra_config" value="$(arg extra_config)"/>
    <arg name="robot" value="$(arg robot)"/>
  </include>
  <group>
    <param name="explorer/learning" value="$(arg learning)"/>
    <param name="explorer/explorer/mode" value="$(arg mode)"/>
    <param name="explorer/autostart" value="$(arg autostart)"/>
    <include file="$(find haptic_exploration)/launch/include/node.launch.xml">
      <arg name="name" value="explorer"/>
      <arg name="plugin" value="haptic_exploration/Explorer"/>
      <arg name="single_process" value="$(arg single_process)"/>
      <arg name="manager" value="$(arg manager)"/>
      <arg name="extra_config" value="$(arg extra_config)"/>
      <arg name="robot" value="$(arg robot)"/>
      <arg name="required" value="$(arg explorer_required)"/>
    </include>
  </group>
</launch>
