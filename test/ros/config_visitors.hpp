#pragma once
// Visitors over the nodes' field lists (node_settings.hpp) for the config files: YamlWriter
// prints a settings struct as config/<node>.yaml, FlatCollector flattens one for comparison.

#include <charconv>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace haptic_exploration::nodes {

/// Shortest text that reads back to the same double (0.1, not 0.10000000000000001).
inline std::string shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  // PyYAML (YAML 1.1, what rosparam uses) reads "1e-06" as a string: it needs the dot.
  const std::size_t e = s.find_first_of("eE");
  if (s.find('.') == std::string::npos && s.find_first_of("ni") == std::string::npos) {
    s.insert(e == std::string::npos ? s.size() : e, ".0");
  }
  return s;
}

struct FieldText {
  static std::string of(bool v) { return v ? "true" : "false"; }
  static std::string of(int v) { return std::to_string(v); }
  static std::string of(std::size_t v) { return std::to_string(v); }
  static std::string of(std::uint32_t v) { return std::to_string(v); }
  static std::string of(float v) { return shortest(static_cast<double>(v)); }
  static std::string of(double v) { return shortest(v); }
  static std::string of(const std::string& v) { return "\"" + v + "\""; }
  static std::string of(const std::vector<double>& v) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + shortest(v[i]);
    return s + "]";
  }
  static std::string of(const std::vector<std::string>& v) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + of(v[i]);
    return s + "]";
  }
};

/// Flattens a settings struct to full key -> text.
class FlatCollector {
 public:
  template <class T>
  void operator()(const std::string& key, T& value) {
    fields[prefix_ + key] = FieldText::of(value);
  }
  template <class E>
  void enumeration(const std::string& key, E& value,
                   const std::vector<std::pair<std::string, E>>& names) {
    for (const auto& n : names) {
      if (n.second == value) fields[prefix_ + key] = n.first;
    }
  }
  void push(const std::string& ns) {
    stack_.push_back(prefix_);
    prefix_ += ns + "/";
  }
  void pop() {
    prefix_ = stack_.back();
    stack_.pop_back();
  }
  std::map<std::string, std::string> fields;

 private:
  std::string prefix_;
  std::vector<std::string> stack_;
};

/// Writes a settings struct as nested YAML; `omit` keys (set by launch arguments) are left out,
/// `comments` are appended to their key's line.
class YamlWriter {
 public:
  YamlWriter(std::set<std::string> omit, std::map<std::string, std::string> comments)
      : omit_(std::move(omit)), comments_(std::move(comments)) {}
  template <class T>
  void operator()(const std::string& key, T& value) {
    line(key, FieldText::of(value));
  }
  template <class E>
  void enumeration(const std::string& key, E& value,
                   const std::vector<std::pair<std::string, E>>& names) {
    std::string choices;
    std::string current;
    for (const auto& n : names) {
      choices += (choices.empty() ? "" : " | ") + n.first;
      if (n.second == value) current = n.first;
    }
    line(key, current, choices);
  }
  void push(const std::string& ns) {
    stack_.push_back(prefix_);
    pending_.push_back(ns);
    prefix_ += ns + "/";
  }
  void pop() {
    if (!pending_.empty()) pending_.pop_back();  // an empty namespace prints nothing
    prefix_ = stack_.back();
    stack_.pop_back();
  }
  std::string text() const { return out_.str(); }

 private:
  void line(const std::string& key, const std::string& value, const std::string& note = "") {
    if (omitted(prefix_ + key)) return;
    // Print the namespace headers not printed yet.
    const std::size_t depth = stack_.size();
    for (std::size_t i = 0; i < pending_.size(); ++i) {
      out_ << std::string(2 * (depth - pending_.size() + i), ' ') << pending_[i] << ":\n";
    }
    pending_.clear();
    out_ << std::string(2 * depth, ' ') << key << ": " << value;
    const auto c = comments_.find(prefix_ + key);
    if (c != comments_.end()) out_ << "  # " << c->second;
    if (!note.empty()) out_ << (c != comments_.end() ? "; " : "  # ") << note;
    out_ << "\n";
  }
  // The key itself or a namespace above it is omitted.
  bool omitted(const std::string& key) const {
    for (std::size_t slash = key.find('/'); slash != std::string::npos;
         slash = key.find('/', slash + 1)) {
      if (omit_.count(key.substr(0, slash)) > 0) return true;
    }
    return omit_.count(key) > 0;
  }
  std::set<std::string> omit_;
  std::map<std::string, std::string> comments_;
  std::ostringstream out_;
  std::string prefix_;
  std::vector<std::string> stack_;
  std::vector<std::string> pending_;
};

}  // namespace haptic_exploration::nodes
