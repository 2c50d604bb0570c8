#pragma once
// Parameters from the ROS parameter server onto the core's plain config structs.
//
// The core's in-class defaults are the only defaults: a reader only overwrites the fields whose
// keys are set (voxblox's `pnh.param("x", c.x, c.x)`), remembers every key it was asked for, and
// afterwards names the keys under the node's namespace that nobody read, so a misspelt parameter
// is a warning instead of a silently ignored setting (Cartographer). The struct's validate()
// decides what is valid; requireValid() turns its message into a ParamError that stops the node.

#include <xmlrpcpp/XmlRpcValue.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "haptic_exploration/common/field_list.hpp"
#include "haptic_exploration/common/field_reader.hpp"

namespace ros {
class NodeHandle;
}

namespace haptic_exploration::nodes {

using haptic_exploration::visitNamespace;

/// A parameter that is set with the wrong type, out of range, or rejected by validate(). The
/// message names the full parameter name. Nodes refuse to start on it.
class ParamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ParamReader : public FieldReader<ParamReader> {
 public:
  /// Reads from `params`, the tree of one namespace (an XmlRpc struct as NodeHandle::getParam
  /// returns it; an invalid value means nothing is set). `ns` is that namespace's resolved name,
  /// used to name parameters in messages ("/explorer" -> "/explorer/f_trav_N").
  /// @throw ParamError if params is neither a struct nor invalid.
  ParamReader(XmlRpc::XmlRpcValue params, std::string ns);

  /// Fetches the whole namespace of `nh` (e.g. a node's private handle) from the parameter
  /// server in one call.
  static ParamReader fromNodeHandle(const ros::NodeHandle& nh);

  /// If `key` ('/'-separated below the namespace, e.g. "gp/lengthscale") is set, stores it in
  /// `value` and returns true; otherwise leaves `value` (the core's default) and returns false.
  /// Integers are accepted for floating-point fields (YAML `2` for 2.0).
  /// @throw ParamError if the key is set with another type, is a namespace, or does not fit
  ///        the field (a negative value for std::size_t, a fractional value for int).
  bool read(const std::string& key, bool& value);
  bool read(const std::string& key, int& value);
  bool read(const std::string& key, std::size_t& value);
  bool read(const std::string& key, std::uint32_t& value);
  bool read(const std::string& key, float& value);
  bool read(const std::string& key, double& value);
  bool read(const std::string& key, std::string& value);
  bool read(const std::string& key, std::vector<double>& value);
  bool read(const std::string& key, std::vector<std::string>& value);

  /// Field lists called inside this scope read below `sub_namespace` ("map" -> "map/...").
  class Scope {
   public:
    Scope(ParamReader& reader, const std::string& sub_namespace);
    ~Scope();
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    ParamReader& reader_;
  };

  /// Counts `key` (a leaf, or a whole namespace) as read without storing it, for parameters
  /// another component consumes.
  void markRead(const std::string& key);

  /// Full names of the set parameters that no read() or markRead() asked for, sorted.
  std::vector<std::string> unreadKeys() const;
  /// ROS_WARNs every unread key ("... is set but no component reads it: misspelt?").
  /// @return how many there were.
  std::size_t warnUnread() const;

  /// The namespace read, e.g. "/elevation_mapper".
  const std::string& ns() const { return ns_; }
  /// Full parameter name of a key: ns + "/" + key.
  std::string fullName(const std::string& key) const;

  /// ParamError("<full name> = '<name>', expected one of: <accepted>").
  [[noreturn]] void enumerationError(const std::string& key, const std::string& name,
                                     const std::string& accepted) const;

 private:
  // Null when the key is not set; throws when it is a struct or a path runs through a leaf.
  const XmlRpc::XmlRpcValue* find(const std::string& key);
  void collectLeaves(const XmlRpc::XmlRpcValue& value, const std::string& path,
                     std::vector<std::string>& out) const;
  bool isRead(const std::string& key) const;

  XmlRpc::XmlRpcValue params_;
  std::string ns_;
  std::set<std::string> read_;
};

namespace detail {
inline std::string errorText(const std::string& message) { return message; }
inline std::string errorText(const std::optional<std::string>& message) {
  return message.value_or(std::string());
}
inline std::string errorText(bool ok) { return ok ? std::string() : std::string("invalid"); }
}  // namespace detail

/// Throws ParamError("<what>: <message>") when `params.validate()` reports a problem (a
/// non-empty message or a set optional, depending on the core's convention).
template <class Params>
void requireValid(const Params& params, const std::string& what) {
  const std::string message = detail::errorText(params.validate());
  if (!message.empty()) throw ParamError(what + ": " + message);
}

}  // namespace haptic_exploration::nodes
