<?xml version="1.0"?>
<!-- A recorded run through the stack again, on the bag's clock: the same outputs as live (map,
     traversability, predictions, ~status, /diagnostics), nothing driven.
       roslaunch haptic_exploration replay.launch bag:=/tmp/run.bag
       roslaunch haptic_exploration replay.launch bag:=/tmp/run.bag report_dir:=out/replay1
       roslaunch haptic_exploration replay.launch bag:=/tmp/mission.bag camera_input:=depth rviz:=true
     Bags: robot.launch record:=FILE (the inputs), or escape_mission.launch record:=FILE (which
     also holds the stack's outputs). Only the inputs are played (tf, the bumper's joint states
     and the camera topics of camera_input), so the bag's own outputs (bumper/force, explorer/*)
     are never fused a second time; the stack's robot_frames publishes the robot description
     again (robot:=), and the bag's /clock is replaced by rosbag's (clock from the bag's stamps).
     The explorer is passive (~replay): it maps, fuses every bumper contact at or above
     contact_force_N (the live reflex state is not in a bag) and learns, but sends no command.
     With report_dir the explorer writes report.json and the figures when the bag has ended (the
     player is required, so the launch then shuts down): no world file, so the explored area is
     the observed floor and there are no sections ("ground_truth": false). -->
<launch>
  <arg name="bag"/>                             <!-- the recorded bag (absolute or relative path) -->
  <arg name="rate" default="1.0"/>              <!-- rosbag play -r -->
  <arg name="start_s" default="0"/>             <!-- rosbag play -s: skip the first seconds -->
  <arg name="learning" default="true"/>
  <arg name="mode" default="proposed"/>         <!-- the status' mode name; nothing is driven -->
  <arg name="single_process" default="true"/>
  <arg name="extra_config" default=""/>
  <arg name="robot" default="$(find haptic_exploration)/config/robot.yaml"/>
  <arg name="camera_input" default="cloud"/>    <!-- cloud | depth: which recorded topics map -->
  <arg name="cloud_topic" default="/camera/depth/color/points"/>
  <arg name="camera_ns" default="/camera"/>
  <arg name="bumper_topic" default="/bumper/joint_states"/>
  <arg name="static_map_to_odom" default="true"/>
  <arg name="rviz" default="false"/>
  <arg name="report_dir" default=""/>
  <arg name="report" value="$(eval report_dir != '')"/>
  <arg name="report_path" value="$(eval report_dir if report_dir[:1] in ('', '/') else optenv('PWD', '.') + '/' + report_dir)"/>
  <arg name="bag_path" value="$(eval bag if bag[:1] == '/' else optenv('PWD', '.') + '/' + bag)"/>

  <param name="/use_sim_time" value="true"/>
  <param name="explorer/replay" value="true"/>
  <!-- A replay maps every recorded frame: a queue deep enough for a busy machine to catch up. -->
  <param name="explorer/cloud_queue_size" value="60"/>
  <group if="$(arg report)">
    <param name="explorer/report/dir" value="$(arg report_path)"/>
    <param name="explorer/report/world" value=""/>  <!-- no ground truth -->
  </group>

  <group>
    <remap from="camera/depth/color/points" to="$(arg cloud_topic)"/>
    <remap from="camera/aligned_depth_to_color/image_raw" to="$(arg camera_ns)/aligned_depth_to_color/image_raw"/>
    <remap from="camera/aligned_depth_to_color/camera_info" to="$(arg camera_ns)/aligned_depth_to_color/camera_info"/>
    <remap from="camera/color/image_raw" to="$(arg camera_ns)/color/image_raw"/>
    <remap from="bumper/joint_states" to="$(arg bumper_topic)"/>
    <!-- A passive explorer sends one zero command; it goes nowhere a robot listens. -->
    <remap from="cmd_vel" to="replay/cmd_vel"/>
    <include file="$(find haptic_exploration)/launch/stack.launch">
      <arg name="learning" value="$(arg learning)"/>
      <arg name="mode" value="$(arg mode)"/>
      <arg name="single_process" value="$(arg single_process)"/>
      <arg name="extra_config" value="$(arg extra_config)"/>
      <arg name="robot" value="$(arg robot)"/>
      <arg name="autostart" value="false"/>
      <arg name="static_map_to_odom" value="$(arg static_map_to_odom)"/>
      <arg name="camera_input" value="$(arg camera_input)"/>
    </include>
  </group>

  <!-- The inputs only; -d: subscribers connect before the first (latched /tf_static) message. -->
  <arg name="camera_topics" value="$(eval cloud_topic if camera_input == 'cloud' else
       ' '.join([camera_ns + '/aligned_depth_to_color/image_raw',
                 camera_ns + '/aligned_depth_to_color/camera_info',
                 camera_ns + '/color/image_raw', camera_ns + '/color/camera_info']))"/>
  <node pkg="rosbag" type="play" name="play" required="true" output="screen"
        args="--clock -q -d 3 -r $(arg rate) -s $(arg start_s) $(arg bag_path)
              --topics /tf /tf_static $(arg bumper_topic) $(arg camera_topics)"/>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find haptic_exploration)/rviz/escape_mission.rviz"/>
</launch>
