#pragma once
// No exception leaves a node's callback: one escaping a subscriber, timer or service callback
// ends the process, and with it every nodelet of a shared manager (the robot's whole stack).
// CallbackGuard runs a callback's body, logs what was thrown with the node's name (throttled),
// counts it, and shows the count and the last error in /diagnostics; the node carries on with
// its next message.

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/node_handle.h>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <utility>

#include "node_log.hpp"

namespace haptic_exploration::nodes {

class CallbackGuard {
 public:
  explicit CallbackGuard(std::string node) : node_(std::move(node)) {}

  /// Runs `body()`; an exception is logged as "<what> failed: ..." and counted.
  template <class Body>
  void run(const std::string& what, Body&& body) noexcept {
    try {
      body();
    } catch (const std::exception& e) {
      failed(what, e.what());
    } catch (...) {
      failed(what, "an exception that is not a std::exception");
    }
  }

  std::size_t failures() const { return failures_; }

  /// A "callbacks" status: OK without failures, WARN with their count and the last one.
  void addTo(diagnostic_updater::Updater& updater) {
    updater.add("callbacks", [this](diagnostic_updater::DiagnosticStatusWrapper& s) {
      if (failures_ == 0) {
        s.summary(diagnostic_msgs::DiagnosticStatus::OK, "no callback failed");
      } else {
        s.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "%zu callbacks failed, last: %s",
                   failures_, last_.c_str());
      }
      s.add("failures", failures_);
    });
  }

 private:
  void failed(const std::string& what, const char* message) noexcept {
    ++failures_;
    try {
      last_ = what + ": " + message;
      NODE_ERROR_THROTTLE(5.0, node_, "%s failed (the node carries on): %s", what.c_str(), message);
    } catch (...) {
      // Logging itself failed (out of memory): the count above still shows it.
    }
  }

  std::string node_;
  std::size_t failures_ = 0;
  std::string last_;
};

/// nh.subscribe(topic, queue, &Node::fn, node) with the callback run through `guard`.
template <class Node, class M>
ros::Subscriber subscribeGuarded(ros::NodeHandle& nh, const std::string& topic,
                                 std::uint32_t queue_size, CallbackGuard& guard,
                                 void (Node::*fn)(const boost::shared_ptr<const M>&), Node* node) {
  const std::string what = "callback of " + nh.resolveName(topic);
  return nh.subscribe<M>(topic, queue_size,
                         [&guard, fn, node, what](const boost::shared_ptr<const M>& msg) {
                           guard.run(what, [&] { (node->*fn)(msg); });
                         });
}

}  // namespace haptic_exploration::nodes
