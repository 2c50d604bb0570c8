<?xml version="1.0"?>
<!-- The stack alone for the real hexapod (Jetson): the drivers run beside it.
       realsense2_camera rs_camera.launch align_depth:=true filters:=pointcloud ordered_pc:=true
         -> /camera/depth/color/points (camera_input:=cloud; organised, so that the stack can
            take the depth edges out of it), or without the filter
         -> /camera/aligned_depth_to_color/image_raw + /camera/color/image_raw + camera_info
            (camera_input:=depth, cheaper on the Jetson)
       odometry (legged odometry, a T265, ...) -> tf odom -> base_link (and /odom)
       the bumper servo driver -> /bumper/joint_states (effort = servo torque [N m])
     and this stack sends /cmd_vel to the gait controller. The mounts base_link -> camera_link
     and -> bumper_link come from config/robot.yaml (robot:= another file, or camera_mount:=
     "x y z roll pitch yaw" in m and rad) and are published on /tf_static by robot_frames.
     Zero-copy with the camera driver: rs_camera.launch external_manager:=true
     manager:=/camera/realsense2_camera_manager, then
       roslaunch haptic_exploration robot.launch manager:=/camera/realsense2_camera_manager
     Record the inputs for a replay (replay.launch bag:=FILE): record:=/tmp/run.bag.
     Watch from a laptop on the same master: ROS_MASTER_URI=http://jetson:11311 ROS_IP=<laptop>
       rviz -d $(rospack find haptic_exploration)/rviz/escape_mission.rviz -->
<launch>
  <arg name="learning" default="true"/>
  <arg name="mode" default="proposed"/>        <!-- proposed | baseline | frontier -->
  <arg name="single_process" default="true"/>  <!-- zero-copy on the Jetson -->
  <!-- A nodelet manager to load into; empty: the stack starts its own -->
  <arg name="manager" default=""/>
  <arg name="use_sim_time" default="false"/>   <!-- true when a bag with /clock drives time -->
  <arg name="extra_config" default=""/>
  <arg name="robot" default="$(find haptic_exploration)/config/robot.yaml"/>
  <!-- base_link -> camera_link "x y z roll pitch yaw" [m, rad]; empty: robot:='s mount -->
  <arg name="camera_mount" default=""/>
  <arg name="autostart" default="false"/>      <!-- rosservice call /explorer/start -->
  <arg name="camera_input" default="cloud"/>   <!-- cloud | depth -->
  <arg name="cloud_topic" default="/camera/depth/color/points"/>
  <arg name="camera_ns" default="/camera"/>    <!-- depth input: <ns>/aligned_depth_to_color/... -->
  <arg name="bumper_topic" default="/bumper/joint_states"/>
  <arg name="odom_topic" default="/odom"/>     <!-- recorded only: the stack uses tf -->
  <arg name="cmd_vel_topic" default="/cmd_vel"/>
  <!-- Without localisation the odometry frame is the map: map -> odom = identity. -->
  <arg name="static_map_to_odom" default="true"/>
  <arg name="record" default=""/>              <!-- a bag path: record the inputs -->

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>

  <group>
    <remap from="camera/depth/color/points" to="$(arg cloud_topic)"/>
    <remap from="camera/aligned_depth_to_color/image_raw" to="$(arg camera_ns)/aligned_depth_to_color/image_raw"/>
    <remap from="camera/aligned_depth_to_color/camera_info" to="$(arg camera_ns)/aligned_depth_to_color/camera_info"/>
    <remap from="camera/color/image_raw" to="$(arg camera_ns)/color/image_raw"/>
    <remap from="bumper/joint_states" to="$(arg bumper_topic)"/>
    <remap from="cmd_vel" to="$(arg cmd_vel_topic)"/>
    <include file="$(find haptic_exploration)/launch/stack.launch">
      <arg name="learning" value="$(arg learning)"/>
      <arg name="mode" value="$(arg mode)"/>
      <arg name="single_process" value="$(arg single_process)"/>
      <arg name="manager" value="$(eval manager if manager else 'haptic_exploration_manager')"/>
      <arg name="external_manager" value="$(eval manager != '')"/>
      <arg name="extra_config" value="$(arg extra_config)"/>
      <arg name="robot" value="$(arg robot)"/>
      <arg name="autostart" value="$(arg autostart)"/>
      <arg name="static_map_to_odom" value="$(arg static_map_to_odom)"/>
      <arg name="camera_input" value="$(arg camera_input)"/>
    </include>
  </group>

  <!-- After the stack: these override what it loads from robot:=. -->
  <group if="$(eval camera_mount != '')">
    <param name="robot_frames/robot/camera_mount/x_m" value="$(eval float(camera_mount.split()[0]))"/>
    <param name="robot_frames/robot/camera_mount/y_m" value="$(eval float(camera_mount.split()[1]))"/>
    <param name="robot_frames/robot/camera_mount/z_m" value="$(eval float(camera_mount.split()[2]))"/>
    <param name="robot_frames/robot/camera_mount/roll_rad" value="$(eval float(camera_mount.split()[3]))"/>
    <param name="robot_frames/robot/camera_mount/pitch_rad" value="$(eval float(camera_mount.split()[4]))"/>
    <param name="robot_frames/robot/camera_mount/yaw_rad" value="$(eval float(camera_mount.split()[5]))"/>
    <!-- the information gain's camera height -->
    <param name="explorer/robot/camera_mount/z_m" value="$(eval float(camera_mount.split()[2]))"/>
  </group>

  <!-- The inputs, not the stack's outputs: a replay recomputes those. -->
  <arg name="camera_topics" value="$(eval cloud_topic if camera_input == 'cloud' else
       ' '.join([camera_ns + '/aligned_depth_to_color/image_raw',
                 camera_ns + '/aligned_depth_to_color/camera_info',
                 camera_ns + '/color/image_raw', camera_ns + '/color/camera_info']))"/>
  <node if="$(eval record != '')" pkg="rosbag" type="record" name="record"
        args="-O $(arg record) /tf /tf_static $(arg bumper_topic) $(arg odom_topic) $(arg camera_topics)"/>
</launch>
