<?xml version="1.0"?>
<!-- The stack alone for the real hexapod (Jetson): the drivers run beside it.
       realsense2_camera rs_camera.launch align_depth:=true filters:=pointcloud
         -> /camera/depth/color/points, /camera/color/image_raw, ...
       realsense T265 (or any odometry) -> tf odom -> base_link
       dynamixel bumper servo -> /bumper/joint_states (effort = servo torque [N m])
     and this stack sends /cmd_vel to the gait controller. Same config as the simulation; put
     robot-specific values (camera mount, calibration) in a YAML passed as extra_config:=.
     Watch from a laptop on the same master: ROS_MASTER_URI=http://jetson:11311 ROS_IP=<laptop>
       rviz -d $(rospack find haptic_exploration)/rviz/escape_mission.rviz -->
<launch>
  <arg name="learning" default="true"/>
  <arg name="single_process" default="true"/>  <!-- zero-copy on the Jetson -->
  <arg name="extra_config" default=""/>
  <arg name="autostart" default="false"/>      <!-- rosservice call /explorer/start -->
  <arg name="cloud_topic" default="/camera/depth/color/points"/>
  <arg name="bumper_topic" default="/bumper/joint_states"/>
  <arg name="cmd_vel_topic" default="/cmd_vel"/>
  <!-- Without localisation the odometry frame is the map: publish map -> odom = identity. -->
  <arg name="static_map_to_odom" default="true"/>
  <arg name="record" default=""/>

  <param name="/use_sim_time" value="false"/>

  <node if="$(arg static_map_to_odom)" pkg="tf2_ros" type="static_transform_publisher"
        name="map_to_odom" args="0 0 0 0 0 0 map odom"/>

  <group>
    <remap from="camera/depth/color/points" to="$(arg cloud_topic)"/>
    <remap from="bumper/joint_states" to="$(arg bumper_topic)"/>
    <remap from="cmd_vel" to="$(arg cmd_vel_topic)"/>
    <include file="$(find haptic_exploration)/launch/stack.launch">
      <arg name="learning" value="$(arg learning)"/>
      <arg name="single_process" value="$(arg single_process)"/>
      <arg name="extra_config" value="$(arg extra_config)"/>
      <arg name="autostart" value="$(arg autostart)"/>
    </include>
  </group>

  <node if="$(eval record != '')" pkg="rosbag" type="record" name="record"
        args="-O $(arg record) /tf /tf_static /bumper/joint_states /bumper/force
              /explorer/map_updates /explorer/status /explorer/path /cmd_vel"/>
</launch>
