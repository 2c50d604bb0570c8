<?xml version="1.0"?>
<!-- The escape mission in simulation: the Bullet hexapod world and the whole stack, headless and
     as fast as the CPU allows, on simulated time.
       roslaunch haptic_exploration escape_mission.launch                       (proposed, seed 1)
       roslaunch haptic_exploration escape_mission.launch learning:=false        (baseline)
       roslaunch haptic_exploration escape_mission.launch mode:=frontier         (explore_lite's)
       roslaunch haptic_exploration escape_mission.launch rviz:=true real_time_factor:=1
       roslaunch haptic_exploration escape_mission.launch record:=/tmp/mission.bag
         (then replay.launch bag:=/tmp/mission.bag camera_input:=depth: the stack on the bag)
       roslaunch haptic_exploration escape_mission.launch report_dir:=out/run1   (report, then end)
     With report_dir the explorer records the mission and, when it ends (Alg. 2 finished, all
     goals tried, stopped, or max_sim_time_s), writes report.json and the PNG figures of
     haptic_exploration_mission there and shuts down; it is required, so the launch ends too. -->
<launch>
  <arg name="world" default="arena_indoor"/>     <!-- worlds/<name>.yaml, or a path -->
  <arg name="outdoor" value="$(eval world.split('/')[-1].split('.')[0] == 'outdoor_terrains')"/>
  <!-- The GP's appearance descriptor with Table 3's l_exp (ab: A^AB, 1; hist: A^hist, 0.4), as
       haptic_exploration_mission chooses it: A^hist for the outdoor world (Sec. 5.3). Empty: the
       config's (config/explorer.yaml, config/force_learner.yaml). -->
  <arg name="descriptor" default="$(eval 'hist' if outdoor else '')"/>
  <!-- The experiment's bumper calibration, loaded at the root over the nodes' config (Table 4):
       haptic_fuser's table and the explorer's training-force clamp, as haptic_exploration_mission
       chooses them; the outdoor world's is the Fig. 13 cubic of
       config/calibration/outdoor_terrains.yaml. Empty: Table 4. -->
  <arg name="calibration" default="$(eval find('haptic_exploration') + '/config/calibration/outdoor_terrains.yaml' if outdoor else '')"/>
  <arg name="learning" default="true"/>          <!-- false: apparent obstacles stay untraversable -->
  <arg name="mode" default="proposed"/>          <!-- proposed | baseline | frontier -->
  <arg name="seed" default="1"/>
  <arg name="rviz" default="false"/>
  <arg name="single_process" default="false"/>   <!-- true: sim + stack in one nodelet manager -->
  <!-- a bag path: record the mission's inputs and outputs (replay.launch plays the inputs) -->
  <arg name="record" default=""/>
  <arg name="camera_input" default="cloud"/>     <!-- cloud | depth: what the stack maps -->
  <arg name="real_time_factor" default="0"/>     <!-- 0 = as fast as possible -->
  <arg name="max_sim_time_s" default="0"/>       <!-- > 0: the run ends then (with report_dir,
                                                      the explorer ends it after the report) -->
  <arg name="manager" default="haptic_exploration_manager"/>
  <arg name="standalone_views" default="false"/>  <!-- also run elevation_mapper, force_learner -->
  <!-- A folder (absolute, or relative to the shell's $PWD) for report.json and the figures;
       empty: no report, and the launch runs until max_sim_time_s or Ctrl-C. -->
  <arg name="report_dir" default=""/>
  <arg name="report" value="$(eval report_dir != '')"/>
  <arg name="report_path" value="$(eval report_dir if report_dir[:1] in ('', '/') else optenv('PWD', '.') + '/' + report_dir)"/>

  <param name="/use_sim_time" value="true"/>

  <group>
    <param name="hexapod_sim/world" value="$(arg world)"/>
    <param name="hexapod_sim/sim/seed" value="$(arg seed)"/>
    <param name="hexapod_sim/camera/seed" value="$(arg seed)"/>
    <param name="hexapod_sim/sim/real_time_factor" value="$(arg real_time_factor)"/>
    <!-- With a report the explorer ends the mission at max_sim_time_s (after writing it). -->
    <param name="hexapod_sim/max_sim_time_s" value="$(eval 0 if report else max_sim_time_s)"/>
    <include file="$(find haptic_exploration)/launch/include/node.launch.xml">
      <arg name="name" value="hexapod_sim"/>
      <arg name="plugin" value="haptic_exploration/HexapodSim"/>
      <arg name="thresholds" value=""/>
      <arg name="single_process" value="$(arg single_process)"/>
      <arg name="manager" value="$(arg manager)"/>
      <arg name="required" value="true"/>
    </include>
  </group>

  <group if="$(arg report)">
    <param name="explorer/report/dir" value="$(arg report_path)"/>
    <param name="explorer/report/world" value="$(arg world)"/>
    <param name="explorer/report/seed" value="$(arg seed)"/>
    <param name="explorer/report/max_sim_time_s" value="$(arg max_sim_time_s)"/>
  </group>

  <include file="$(find haptic_exploration)/launch/stack.launch">
    <arg name="learning" value="$(arg learning)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="explorer_required" value="$(arg report)"/>
    <arg name="single_process" value="$(arg single_process)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="standalone_views" value="$(arg standalone_views)"/>
    <arg name="camera_input" value="$(arg camera_input)"/>
  </include>

  <rosparam if="$(eval calibration != '')" command="load" file="$(arg calibration)"/>
  <group if="$(eval descriptor != '')">
    <param name="explorer/explorer/terrain/predictor/descriptor" value="$(arg descriptor)"/>
    <param name="explorer/explorer/terrain/predictor/gp/lengthscale"
           value="$(eval 0.4 if descriptor == 'hist' else 1.0)"/>
    <param name="force_learner/predictor/descriptor" value="$(arg descriptor)"/>
    <param name="force_learner/predictor/gp/lengthscale"
           value="$(eval 0.4 if descriptor == 'hist' else 1.0)"/>
  </group>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find haptic_exploration)/rviz/escape_mission.rviz"/>

  <node if="$(eval record != '')" pkg="rosbag" type="record" name="record"
        args="-O $(arg record) /clock /tf /tf_static /odom /cmd_vel /bumper/joint_states
              /bumper/force /camera/color/image_raw /camera/color/camera_info
              /camera/aligned_depth_to_color/image_raw /camera/aligned_depth_to_color/camera_info
              /explorer/map_updates /explorer/traversability
              /explorer/status /explorer/path /explorer/goal /explorer/candidates"/>
</launch>
