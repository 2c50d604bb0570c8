// `rosrun haptic_exploration <node>`: creates the node's nodelet in this process, so the node
// and the nodelet are one code path. HAPTIC_EXPLORATION_NODELET_TYPE names the plugin.
//
// The nodelet's callbacks go to the global callback queue, spun by this thread, so a message
// wakes roscpp's poll thread and this one. nodelet::Loader would hand them to its callback-queue
// manager instead, whose manager and worker threads are two more thread switches per message: a
// share of the stack's CPU at the sensors' rates (docs/ros.md). A nodelet manager still runs the
// nodelets of `single_process:=true` on its worker threads, in parallel.

#include <nodelet/nodelet.h>
#include <ros/ros.h>

#include <exception>
#include <pluginlib/class_loader.hpp>

int main(int argc, char** argv) {
  ros::init(argc, argv, HAPTIC_EXPLORATION_NODE_NAME);
  const std::string name = ros::this_node::getName();
  pluginlib::ClassLoader<nodelet::Nodelet> plugins("nodelet", "nodelet::Nodelet");
  boost::shared_ptr<nodelet::Nodelet> node;
  try {
    node = plugins.createInstance(HAPTIC_EXPLORATION_NODELET_TYPE);
    // Null queues: the nodelet's node handles use the global queue.
    node->init(name, ros::names::getRemappings(), {}, nullptr, nullptr);
  } catch (const std::exception& e) {
    ROS_FATAL("%s: nodelet %s failed to start: %s", name.c_str(), HAPTIC_EXPLORATION_NODELET_TYPE,
              e.what());
    return 1;
  }
  ros::spin();
  node.reset();  // before the plugin library that holds its code is unloaded
  return 0;
}
