#pragma once
// Logging from a node's code: every line goes to the node's own named logger
// (ros.haptic_exploration.<node>, so rosconsole levels and rqt_console filters work per node) and
// starts with the node's name, so that lines of nodelets sharing one manager (and one rosout
// "node") say where they come from. `node` is the name nodeName() gives ("explorer",
// "robot1/explorer"); the rest is a printf format and its arguments.
//   NODE_WARN(name_, "cloud dropped: %s", e.what());  ->  "[ WARN] ...: explorer: cloud dropped:
//   ..."

#include <ros/console.h>

#include <cstdarg>
#include <cstdio>
#include <string>

namespace haptic_exploration::nodes {

/// printf into a std::string (only called when the line's level is enabled).
__attribute__((format(printf, 1, 2))) inline std::string formatLogLine(const char* format, ...) {
  va_list args;
  va_start(args, format);
  va_list copy;
  va_copy(copy, args);
  const int n = std::vsnprintf(nullptr, 0, format, copy);
  va_end(copy);
  std::string line(n > 0 ? static_cast<std::size_t>(n) : 0, '\0');
  if (n > 0) std::vsnprintf(line.data(), line.size() + 1, format, args);
  va_end(args);
  return line;
}

}  // namespace haptic_exploration::nodes

#define HE_NODE_LINE(node, ...) \
  "%s: %s", (node).c_str(), ::haptic_exploration::nodes::formatLogLine(__VA_ARGS__).c_str()

#define NODE_DEBUG(node, ...) ROS_DEBUG_NAMED(node, HE_NODE_LINE(node, __VA_ARGS__))
#define NODE_INFO(node, ...) ROS_INFO_NAMED(node, HE_NODE_LINE(node, __VA_ARGS__))
#define NODE_WARN(node, ...) ROS_WARN_NAMED(node, HE_NODE_LINE(node, __VA_ARGS__))
#define NODE_ERROR(node, ...) ROS_ERROR_NAMED(node, HE_NODE_LINE(node, __VA_ARGS__))
#define NODE_FATAL(node, ...) ROS_FATAL_NAMED(node, HE_NODE_LINE(node, __VA_ARGS__))
#define NODE_INFO_THROTTLE(period, node, ...) \
  ROS_INFO_THROTTLE_NAMED(period, node, HE_NODE_LINE(node, __VA_ARGS__))
#define NODE_WARN_THROTTLE(period, node, ...) \
  ROS_WARN_THROTTLE_NAMED(period, node, HE_NODE_LINE(node, __VA_ARGS__))
#define NODE_ERROR_THROTTLE(period, node, ...) \
  ROS_ERROR_THROTTLE_NAMED(period, node, HE_NODE_LINE(node, __VA_ARGS__))
