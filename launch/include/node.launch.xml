<?xml version="1.0"?>
<!-- One stack node, either as a nodelet in the shared manager (single_process:=true, zero-copy)
     or as its own process; both read the same config file into the node's private namespace. -->
<launch>
  <arg name="name"/>                 <!-- node name, also the executable: elevation_mapper -->
  <arg name="plugin"/>               <!-- nodelet type: haptic_exploration/ElevationMapper -->
  <arg name="single_process" default="false"/>
  <arg name="manager" default="haptic_exploration_manager"/>
  <arg name="config" default="$(find haptic_exploration)/config/$(arg name).yaml"/>
  <arg name="extra_config" default=""/>  <!-- a second YAML loaded on top, e.g. robot overrides -->
  <!-- t_trav, F_trav, I_thr: one file for every node that uses them, loaded into ~thresholds -->
  <arg name="thresholds" default="$(find haptic_exploration)/config/mission_thresholds.yaml"/>
  <!-- The robot description (frames, mounts): one file for every node, loaded into ~robot -->
  <arg name="robot" default="$(find haptic_exploration)/config/robot.yaml"/>
  <arg name="required" default="false"/>
  <arg name="launch_prefix" default=""/>

  <node if="$(arg single_process)" pkg="nodelet" type="nodelet" name="$(arg name)"
        args="load $(arg plugin) $(arg manager)" required="$(arg required)" output="screen">
    <rosparam command="load" file="$(arg config)"/>
    <rosparam if="$(eval thresholds != '')" ns="thresholds" command="load" file="$(arg thresholds)"/>
    <rosparam if="$(eval robot != '')" ns="robot" command="load" file="$(arg robot)"/>
    <rosparam if="$(eval extra_config != '')" command="load" file="$(arg extra_config)"/>
  </node>
  <node unless="$(arg single_process)" pkg="haptic_exploration" type="$(arg name)"
        name="$(arg name)" required="$(arg required)" output="screen"
        launch-prefix="$(arg launch_prefix)">
    <rosparam command="load" file="$(arg config)"/>
    <rosparam if="$(eval thresholds != '')" ns="thresholds" command="load" file="$(arg thresholds)"/>
    <rosparam if="$(eval robot != '')" ns="robot" command="load" file="$(arg robot)"/>
    <rosparam if="$(eval extra_config != '')" command="load" file="$(arg extra_config)"/>
  </node>
</launch>
