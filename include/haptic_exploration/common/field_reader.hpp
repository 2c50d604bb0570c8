#pragma once
// The part every config reader shares (the YAML reader, the ROS parameter reader): it walks a
// struct's field list (common/field_list.hpp), keeping the namespace the list is in, and reads
// enumerations by name. `Derived` supplies
//   bool read(const std::string& key, T& value);   // key '/'-separated from the reader's root
//   [[noreturn]] void enumerationError(const std::string& key, const std::string& name,
//                                      const std::string& accepted);

#include <string>
#include <utility>
#include <vector>

namespace haptic_exploration {

template <class Derived>
class FieldReader {
 public:
  /// One field of a field list: read below the current namespace; left as it is (the struct's
  /// default) when the key is not set.
  template <class T>
  void operator()(const std::string& key, T& value) {
    self().read(prefix_ + key, value);
  }

  /// An enum field set by name: `enumeration("descriptor", p.descriptor,
  /// {{"ab", DescriptorKind::kAb}, {"hist", DescriptorKind::kHistogram}})`.
  /// @return whether the key was set. An unknown name goes to Derived::enumerationError.
  template <class E>
  bool enumeration(const std::string& key, E& value,
                   const std::vector<std::pair<std::string, E>>& names) {
    std::string name;
    if (!self().read(prefix_ + key, name)) return false;
    std::string accepted;
    for (const auto& entry : names) {
      if (entry.first == name) {
        value = entry.second;
        return true;
      }
      accepted += (accepted.empty() ? "" : ", ") + entry.first;
    }
    self().enumerationError(prefix_ + key, name, accepted);
    return false;
  }

  /// Field lists read below `sub_namespace` until the matching pop().
  void push(const std::string& sub_namespace) {
    prefixes_.push_back(prefix_);
    prefix_ += sub_namespace + "/";
  }
  void pop() {
    prefix_ = prefixes_.back();
    prefixes_.pop_back();
  }
  /// The current namespace with a trailing '/', empty at the root.
  const std::string& prefix() const { return prefix_; }

 private:
  Derived& self() { return static_cast<Derived&>(*this); }

  std::string prefix_;
  std::vector<std::string> prefixes_;
};

}  // namespace haptic_exploration
