<?xml version="1.0"?>
<!-- The perception-learning-exploration stack without a robot: what runs on the Jetson against
     the real drivers (robot.launch) or against the simulator (escape_mission.launch).
     Topics are the DESIGN.md names, relative, so a <group ns> or <remap> moves them. -->
<launch>
  <arg name="learning" default="true"/>        <!-- false: the paper's baseline -->
  <arg name="single_process" default="false"/> <!-- true: one nodelet manager, zero-copy -->
  <arg name="manager" default="haptic_exploration_manager"/>
  <arg name="extra_config" default=""/>        <!-- YAML merged into every node, e.g. robot -->
  <arg name="autostart" default="true"/>       <!-- start the mission without a service call -->
  <!-- The explorer runs the whole terrain model (map, haptics, GP) itself and publishes its
       layers; true adds the standalone elevation_mapper and force_learner views of the same core
       classes (for mapping or learning without exploring; they repeat the explorer's work). -->
  <arg name="standalone_views" default="false"/>
  <!-- true: the launch ends when the explorer exits (it does after writing a mission report) -->
  <arg name="explorer_required" default="false"/>

  <node if="$(arg single_process)" pkg="nodelet" type="nodelet" name="$(arg manager)"
        args="manager" output="screen" required="true">
    <param name="num_worker_threads" value="4"/>
  </node>

  <include if="$(arg standalone_views)" file="$(find haptic_exploration)/launch/include/node.launch.xml">
    <arg name="name" value="elevation_mapper"/>
    <arg name="plugin" value="haptic_exploration/ElevationMapper"/>
    <arg name="single_process" value="$(arg single_process)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="extra_config" value="$(arg extra_config)"/>
  </include>
  <include file="$(find haptic_exploration)/launch/include/node.launch.xml">
    <arg name="name" value="haptic_fuser"/>
    <arg name="plugin" value="haptic_exploration/HapticFuser"/>
    <arg name="single_process" value="$(arg single_process)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="extra_config" value="$(arg extra_config)"/>
  </include>
  <include if="$(arg standalone_views)" file="$(find haptic_exploration)/launch/include/node.launch.xml">
    <arg name="name" value="force_learner"/>
    <arg name="plugin" value="haptic_exploration/ForceLearner"/>
    <arg name="single_process" value="$(arg single_process)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="extra_config" value="$(arg extra_config)"/>
  </include>
  <group>
    <param name="explorer/learning" value="$(arg learning)"/>
    <param name="explorer/autostart" value="$(arg autostart)"/>
    <include file="$(find haptic_exploration)/launch/include/node.launch.xml">
      <arg name="name" value="explorer"/>
      <arg name="plugin" value="haptic_exploration/Explorer"/>
      <arg name="single_process" value="$(arg single_process)"/>
      <arg name="manager" value="$(arg manager)"/>
      <arg name="extra_config" value="$(arg extra_config)"/>
      <arg name="required" value="$(arg explorer_required)"/>
    </include>
  </group>
</launch>
