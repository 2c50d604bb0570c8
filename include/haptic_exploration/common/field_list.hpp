#pragma once
// Field lists: each core params struct is followed, in its own header, by
//
//   template <class V> void visitFields(V& v, XParams& p) {
//     v("cell_size_m", p.cell_size_m);                       // a value
//     v.enumeration("descriptor", p.descriptor, {{"ab", DescriptorKind::kAb}, ...});
//     visitNamespace(v, "fuser", p.fuser);                   // a nested struct
//   }
//
// naming every field by its config key (the YAML key of config/*.yaml, the ROS parameter name,
// the C++ field name: one name). A visitor V offers operator()(key, value) for the value types
// of the structs, enumeration(key, value, names), push(namespace) and pop(). The YAML reader
// (yaml_config.hpp), the ROS parameter reader, the config file writer and the tests are
// visitors; none of them repeats the list.

#include <set>
#include <string>
#include <utility>
#include <vector>

namespace haptic_exploration {

/// visitFields(v, params) with v below `ns` ("camera" -> "camera/width").
template <class Visitor, class Params>
void visitNamespace(Visitor& v, const std::string& ns, Params& params) {
  v.push(ns);
  visitFields(v, params);
  v.pop();
}

/// A visitor that hands every field to `inner` except the keys in `skipped` ('/'-separated
/// below where the adapter starts; a namespace skips everything below it). A struct that owns
/// one value its components also carry (ExplorerParams::thresholds) lists the value once and
/// skips the components' copies, which it sets itself.
template <class Visitor>
class SkippingVisitor {
 public:
  SkippingVisitor(Visitor& inner, std::set<std::string> skipped)
      : inner_(inner), skipped_(std::move(skipped)) {}

  template <class T>
  void operator()(const std::string& key, T& value) {
    if (skipping_ == 0 && skipped_.count(prefix_ + key) == 0) inner_(key, value);
  }
  template <class E>
  void enumeration(const std::string& key, E& value,
                   const std::vector<std::pair<std::string, E>>& names) {
    if (skipping_ == 0 && skipped_.count(prefix_ + key) == 0) inner_.enumeration(key, value, names);
  }
  void push(const std::string& ns) {
    prefixes_.push_back(prefix_);
    prefix_ += ns + "/";
    if (skipping_ > 0 || skipped_.count(prefix_.substr(0, prefix_.size() - 1)) > 0) {
      ++skipping_;
    } else {
      inner_.push(ns);
    }
  }
  void pop() {
    if (skipping_ > 0) {
      --skipping_;
    } else {
      inner_.pop();
    }
    prefix_ = prefixes_.back();
    prefixes_.pop_back();
  }

 private:
  Visitor& inner_;
  std::set<std::string> skipped_;
  std::string prefix_;
  std::vector<std::string> prefixes_;
  int skipping_ = 0;  // > 0: inside a skipped namespace (its depth below it)
};

}  // namespace haptic_exploration
