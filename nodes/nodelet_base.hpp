#pragma once
// What the five nodelets share: onInit loads the settings (settings_loader.hpp) and builds the
// node from them, refusing to start on a bad parameter; Reconfigure starts a dynamic_reconfigure
// server at the loaded values instead of the .cfg defaults.

#include <dynamic_reconfigure/server.h>
#include <nodelet/nodelet.h>

#include <boost/thread/recursive_mutex.hpp>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "settings_loader.hpp"

namespace haptic_exploration::nodes {

/// The node's name as log lines and /diagnostics show it ("explorer", "robot1/explorer"): its
/// private namespace, which a nodelet in a shared manager has of its own.
inline std::string nodeName(const ros::NodeHandle& private_nh) {
  const std::string& ns = private_nh.getNamespace();
  return !ns.empty() && ns.front() == '/' ? ns.substr(1) : ns;
}

/// A nodelet whose node is `Node(nh, private_nh, Settings)`.
template <class Settings, class Node>
class SettingsNodelet : public nodelet::Nodelet {
 protected:
  /// Reads what is not in the field list of Settings (the node's tunables, the explorer's
  /// report) before unread keys are named.
  virtual void readExtra(ParamReader& /*reader*/, Settings& /*settings*/) {}
  /// Called with the node once it is built.
  virtual void started(Node& /*node*/) {}

 private:
  void onInit() final {
    try {
      ParamReader reader = ParamReader::fromNodeHandle(getPrivateNodeHandle());
      Settings settings =
          loadSettings<Settings>(reader, [this](ParamReader& r, Settings& s) { readExtra(r, s); });
      node_ = std::make_unique<Node>(getNodeHandle(), getPrivateNodeHandle(), std::move(settings));
      started(*node_);
    } catch (const std::exception& e) {
      NODELET_FATAL("%s refuses to start: %s", getName().c_str(), e.what());
      throw;
    }
  }

  std::unique_ptr<Node> node_;
};

/// A dynamic_reconfigure server of `Config` on the node's private handle.
template <class Config>
class Reconfigure {
 public:
  explicit Reconfigure(const ros::NodeHandle& private_nh) : server_(mutex_, private_nh) {}

  /// Publishes the values of `settings` as the start values (the loaded config, not the .cfg
  /// defaults), then calls `on_change` for every change a client makes (and once now, as
  /// dynamic_reconfigure does); `on_change` may put values back to refuse them.
  template <class Settings>
  void start(Settings& settings, const std::vector<Tunable<Settings, Config>>& tunables,
             std::function<void(Config&)> on_change) {
    Config start = Config::__getDefault__();
    for (const auto& t : tunables) start.*(t.param) = t.field(settings);
    server_.updateConfig(start);
    server_.setCallback([on_change](Config& c, std::uint32_t) { on_change(c); });
  }

 private:
  boost::recursive_mutex mutex_;
  dynamic_reconfigure::Server<Config> server_;
};

}  // namespace haptic_exploration::nodes
