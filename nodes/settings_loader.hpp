#pragma once
// How every node loads its settings (node_settings.hpp) from its private namespace: the field
// list, then the node's dynamic_reconfigure keys, then the unread keys are named, the node-level
// values handed to the components (handOver()) and the whole validated. The nodelets
// (nodelet_base.hpp) and the config tests use this one function, so what the tests load is
// what the nodes run with.

#include <ros/console.h>

#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "parameters.hpp"

namespace haptic_exploration::nodes {

/// A dynamic_reconfigure parameter that is a settings field: its .cfg name is the field's config
/// key without the namespace (t_trav_m for ~thresholds/t_trav_m, max_linear_mps).
template <class Settings, class Config>
struct Tunable {
  const char* name;
  double Config::*param;
  double& (*field)(Settings&);
};

/// dynamic_reconfigure keeps its parameters at ~<name> (t_trav_m). One set there before the node
/// starts (a YAML, `rosparam set`, or the tuned value of an earlier run of the node in the same
/// roscore) is honoured: it overrides the config key, with an INFO line when they differ, since
/// the reconfigure server would otherwise publish it and run with the config's value.
template <class Settings, class Config>
void readTunables(ParamReader& reader, Settings& settings,
                  const std::vector<Tunable<Settings, Config>>& tunables) {
  for (const auto& t : tunables) {
    double& field = t.field(settings);
    const double configured = field;
    if (reader.read(t.name, field) && field != configured) {
      ROS_INFO("%s = %g (dynamic_reconfigure's parameter) overrides the config value %g",
               reader.fullName(t.name).c_str(), field, configured);
    }
  }
}

namespace detail {
template <class S, class = void>
struct HasHandOver : std::false_type {};
template <class S>
struct HasHandOver<S, std::void_t<decltype(std::declval<S&>().handOver())>> : std::true_type {};
}  // namespace detail

/// Settings from `reader`: the struct's defaults, overwritten by the keys that are set;
/// `extra(reader, settings)` reads what the field list does not hold (the node's tunables, the
/// explorer's report) before the unread keys are warned about.
/// @throw ParamError naming the parameter (a wrong type, or what validate() refuses).
template <class Settings, class Extra>
Settings loadSettings(ParamReader& reader, Extra&& extra) {
  Settings settings;
  visitFields(reader, settings);
  extra(reader, settings);
  reader.warnUnread();
  if constexpr (detail::HasHandOver<Settings>::value) settings.handOver();
  requireValid(settings, reader.ns());
  return settings;
}

template <class Settings>
Settings loadSettings(ParamReader& reader) {
  return loadSettings<Settings>(reader, [](ParamReader&, Settings&) {});
}

}  // namespace haptic_exploration::nodes
