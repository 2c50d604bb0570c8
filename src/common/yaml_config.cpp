#include "haptic_exploration/common/yaml_config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <utility>

namespace haptic_exploration {
namespace {

std::vector<std::string> splitKey(const std::string& key) {
  std::vector<std::string> parts;
  std::stringstream in(key);
  for (std::string part; std::getline(in, part, '/');) {
    if (!part.empty()) parts.push_back(part);
  }
  return parts;
}

std::string joined(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "/" + key;
}

const char* kindOf(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a namespace";
    default:
      return "a value";
  }
}

}  // namespace

struct YamlConfig::Impl {
  std::string source;
  YAML::Node root;
  std::set<std::string> read;

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    throw ConfigError(source + ": " + (key.empty() ? std::string() : key + ": ") + problem);
  }

  // yaml-cpp keeps the first of two equal keys and drops the other without a word; a key set
  // twice is a mistake in a config file (which one did the author mean?).
  void checkDuplicates(const YAML::Node& node, const std::string& path) const {
    if (node.IsMap()) {
      std::set<std::string> seen;
      for (const auto& entry : node) {
        const std::string key = entry.first.Scalar();
        if (!seen.insert(key).second) {
          fail(joined(path, key),
               "duplicate key (line " + std::to_string(entry.first.Mark().line + 1) + ")");
        }
        checkDuplicates(entry.second, joined(path, key));
      }
    } else if (node.IsSequence()) {
      for (std::size_t i = 0; i < node.size(); ++i) {
        checkDuplicates(node[i], path + "[" + std::to_string(i) + "]");
      }
    }
  }

  // The node at `key`, or an undefined node when it is not set.
  YAML::Node lookup(const std::string& key) const {
    const std::vector<std::string> parts = splitKey(key);
    std::vector<YAML::Node> chain{root};
    std::string path;
    for (const std::string& part : parts) {
      const YAML::Node& parent = chain.back();
      if (parent.IsNull()) return YAML::Node(YAML::NodeType::Undefined);  // "ns:" with nothing
      if (!parent.IsMap())
        fail(path, std::string("is ") + kindOf(parent) + ", expected a namespace");
      path = joined(path, part);
      const YAML::Node child = static_cast<const YAML::Node&>(parent)[part];
      if (!child.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
      chain.push_back(child);
    }
    return chain.back();
  }

  // The scalar at `key`; undefined if not set. @throw ConfigError for a namespace or a list.
  YAML::Node scalar(const std::string& key, const char* expected) {
    read.insert(key);
    const YAML::Node node = lookup(key);
    if (!node.IsDefined()) return node;
    if (!node.IsScalar()) fail(key, std::string("expected ") + expected + ", got " + kindOf(node));
    return node;
  }

  double number(const std::string& key, const YAML::Node& node) const {
    double value = 0.0;
    if (!YAML::convert<double>::decode(node, value)) {
      fail(key, "expected a number, got '" + node.Scalar() + "'");
    }
    if (!std::isfinite(value)) fail(key, "expected a finite number, got '" + node.Scalar() + "'");
    return value;
  }

  long long integer(const std::string& key, const YAML::Node& node) const {
    long long value = 0;
    if (!YAML::convert<long long>::decode(node, value)) {
      fail(key, "expected an integer, got '" + node.Scalar() + "'");
    }
    return value;
  }

  bool isRead(const std::string& key) const {
    std::string path;
    for (const std::string& part : splitKey(key)) {
      path = joined(path, part);
      if (read.count(path) > 0) return true;
    }
    return false;
  }

  void collectUnread(const YAML::Node& node, const std::string& path,
                     std::vector<std::string>& out) const {
    if (node.IsMap() && node.size() > 0) {
      for (const auto& entry : node) {
        collectUnread(entry.second, joined(path, entry.first.Scalar()), out);
      }
    } else if (!path.empty() && !isRead(path)) {
      out.push_back(path);
    }
  }
};

YamlConfig::YamlConfig(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}

YamlConfig YamlConfig::fromString(const std::string& text, const std::string& source) {
  auto impl = std::make_shared<Impl>();
  impl->source = source;
  try {
    impl->root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    impl->fail("", "not valid YAML: line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (impl->root.IsNull() || !impl->root.IsDefined()) {
    impl->root = YAML::Node(YAML::NodeType::Map);
  }
  if (!impl->root.IsMap()) impl->fail("", "expected a mapping of keys at the top");
  impl->checkDuplicates(impl->root, "");
  return YamlConfig(std::move(impl));
}

YamlConfig YamlConfig::fromFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the config file");
  std::stringstream text;
  text << in.rdbuf();
  return fromString(text.str(), path);
}

bool YamlConfig::read(const std::string& key, bool& value) {
  const YAML::Node node = impl_->scalar(key, "true or false");
  if (!node.IsDefined()) return false;
  bool b = false;
  if (!YAML::convert<bool>::decode(node, b)) {
    impl_->fail(key, "expected true or false, got '" + node.Scalar() + "'");
  }
  value = b;
  return true;
}

bool YamlConfig::read(const std::string& key, int& value) {
  const YAML::Node node = impl_->scalar(key, "an integer");
  if (!node.IsDefined()) return false;
  const long long i = impl_->integer(key, node);
  if (i < std::numeric_limits<int>::min() || i > std::numeric_limits<int>::max()) {
    impl_->fail(key, "integer " + node.Scalar() + " out of range");
  }
  value = static_cast<int>(i);
  return true;
}

bool YamlConfig::read(const std::string& key, std::size_t& value) {
  const YAML::Node node = impl_->scalar(key, "a count");
  if (!node.IsDefined()) return false;
  const long long i = impl_->integer(key, node);
  if (i < 0) impl_->fail(key, "expected a count >= 0, got " + node.Scalar());
  value = static_cast<std::size_t>(i);
  return true;
}

bool YamlConfig::read(const std::string& key, std::uint32_t& value) {
  const YAML::Node node = impl_->scalar(key, "an unsigned 32-bit integer");
  if (!node.IsDefined()) return false;
  const long long i = impl_->integer(key, node);
  if (i < 0 || i > static_cast<long long>(std::numeric_limits<std::uint32_t>::max())) {
    impl_->fail(key, "expected an integer in [0, 2^32), got " + node.Scalar());
  }
  value = static_cast<std::uint32_t>(i);
  return true;
}

bool YamlConfig::read(const std::string& key, double& value) {
  const YAML::Node node = impl_->scalar(key, "a number");
  if (!node.IsDefined()) return false;
  value = impl_->number(key, node);
  return true;
}

bool YamlConfig::read(const std::string& key, float& value) {
  double d = value;
  if (!read(key, d)) return false;
  if (std::abs(d) > std::numeric_limits<float>::max()) {
    impl_->fail(key, "value does not fit a float");
  }
  value = static_cast<float>(d);
  return true;
}

bool YamlConfig::read(const std::string& key, std::string& value) {
  const YAML::Node node = impl_->scalar(key, "a string");
  if (!node.IsDefined()) return false;
  value = node.Scalar();
  return true;
}

bool YamlConfig::read(const std::string& key, std::vector<double>& value) {
  impl_->read.insert(key);
  const YAML::Node node = impl_->lookup(key);
  if (!node.IsDefined()) return false;
  if (!node.IsSequence()) {
    impl_->fail(key, std::string("expected a list of numbers, got ") + kindOf(node));
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string item_key = key + "[" + std::to_string(i) + "]";
    if (!node[i].IsScalar()) impl_->fail(item_key, "expected a number");
    out.push_back(impl_->number(item_key, node[i]));
  }
  value = std::move(out);
  return true;
}

bool YamlConfig::read(const std::string& key, std::vector<std::string>& value) {
  impl_->read.insert(key);
  const YAML::Node node = impl_->lookup(key);
  if (!node.IsDefined()) return false;
  if (!node.IsSequence()) {
    impl_->fail(key, std::string("expected a list of strings, got ") + kindOf(node));
  }
  std::vector<std::string> out;
  for (std::size_t i = 0; i < node.size(); ++i) {
    if (!node[i].IsScalar()) impl_->fail(key + "[" + std::to_string(i) + "]", "expected a string");
    out.push_back(node[i].Scalar());
  }
  value = std::move(out);
  return true;
}

bool YamlConfig::has(const std::string& key) const { return impl_->lookup(key).IsDefined(); }

void YamlConfig::markRead(const std::string& key) { impl_->read.insert(prefix() + key); }

std::vector<std::string> YamlConfig::unknownKeys(const std::string& below) const {
  std::vector<std::string> keys;
  const YAML::Node node = impl_->lookup(below);
  if (node.IsDefined()) impl_->collectUnread(node, below, keys);
  std::sort(keys.begin(), keys.end());
  return keys;
}

const std::string& YamlConfig::source() const { return impl_->source; }

std::string YamlConfig::message(const std::string& key, const std::string& problem) const {
  return impl_->source + ": " + key + ": " + problem;
}

void YamlConfig::enumerationError(const std::string& key, const std::string& name,
                                  const std::string& accepted) const {
  impl_->fail(key, "'" + name + "', expected one of: " + accepted);
}

}  // namespace haptic_exploration
