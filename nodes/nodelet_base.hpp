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

#include "callback_guard.hpp"
#include "node_log.hpp"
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
  explicit Reconfigure(const ros::NodeHandle& private_nh)
      : node_(nodeName(private_nh)), server_(mutex_, private_nh) {}

  /// Publishes the values of `settings` as the start values (the loaded config, not the .cfg
  /// defaults), then calls `on_change` for every change a client makes (and once now, as
  /// dynamic_reconfigure does); `on_change` may put values back to refuse them. A change is
  /// first checked by the same validation as the node's YAML (`Settings::validate()` on the
  /// settings with the new values): a NaN or out-of-range value is refused with a warning that
  /// names it, and the client is sent back the values in force. `settings` must outlive this.
  template <class Settings>
  void start(Settings& settings, const std::vector<Tunable<Settings, Config>>& tunables,
             std::function<void(Config&)> on_change) {
    Config start = Config::__getDefault__();
    for (const auto& t : tunables) start.*(t.param) = t.field(settings);
    server_.updateConfig(start);
    server_.setCallback([this, &settings, tunables, on_change](Config& c, std::uint32_t) {
      Settings candidate = settings;
      for (const auto& t : tunables) t.field(candidate) = c.*(t.param);
      if (const std::string error = candidate.validate(); !error.empty()) {
        NODE_WARN(node_, "dynamic_reconfigure change refused (%s): the values in force stay",
                  error.c_str());
        for (const auto& t : tunables) c.*(t.param) = t.field(settings);
        return;
      }
      on_change(c);
    });
  }

 private:
  std::string node_;
  boost::recursive_mutex mutex_;
  dynamic_reconfigure::Server<Config> server_;
};

}  // namespace haptic_exploration::nodes
