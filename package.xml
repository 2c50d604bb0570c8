<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>haptic_exploration</name>
  <version>0.1.0</version>
  <description>
    Autonomous exploration with a walking robot that learns online, by touch, which obstacles
    that look rigid can be pushed through (Pragr, Bayer, Faigl): quadtree coloured 2.5D elevation
    map, haptic bumper force fusion, Gaussian-process force prediction, information-gain
    exploration, and a Bullet hexapod simulator.
  </description>
  <maintainer email="maintainers@haptic-exploration.invalid">haptic_exploration maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>tf2_msgs</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>message_filters</depend>
  <depend>rosgraph_msgs</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>diagnostic_updater</depend>
  <depend>diagnostic_msgs</depend>
  <depend>map_msgs</depend>

  <depend>eigen</depend>
  <depend>libopencv-dev</depend>
  <depend>octomap</depend>
  <depend>bullet</depend>
  <depend>yaml-cpp</depend>
  <depend>zlib</depend>
  <depend>boost</depend>
  <build_depend>nlohmann-json-dev</build_depend>

  <exec_depend>rviz</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rostopic</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>

  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>benchmark</test_depend>
  <test_depend>python3-sklearn</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
