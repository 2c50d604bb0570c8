// `rosrun haptic_exploration <node>`: loads the node's nodelet into this process, so the node
// and the nodelet are one code path. HAPTIC_EXPLORATION_NODELET_TYPE names the plugin.

#include <nodelet/loader.h>
#include <ros/ros.h>

#include <algorithm>

int main(int argc, char** argv) {
  ros::init(argc, argv, HAPTIC_EXPLORATION_NODE_NAME);
  nodelet::Loader loader(false);  // no load/unload services: this process runs one nodelet
  const std::string name = ros::this_node::getName();
  if (!loader.load(name, HAPTIC_EXPLORATION_NODELET_TYPE, ros::names::getRemappings(), {})) {
    ROS_FATAL("%s: nodelet %s failed to start (see the errors above)", name.c_str(),
              HAPTIC_EXPLORATION_NODELET_TYPE);
    return 1;
  }
  ros::spin();
  return 0;
}
