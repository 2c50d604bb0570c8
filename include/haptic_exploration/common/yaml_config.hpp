#pragma once
// Config files onto the core's params structs through their field lists (common/field_list.hpp):
//
//   YamlConfig config = YamlConfig::fromFile("config/explorer.yaml");
//   ExplorerParams p;
//   visitNamespace(config, "explorer", p);   // only the keys that are set change p
//   for (const std::string& key : config.unknownKeys("explorer")) warn(key);
//
// Errors name the file and the key path: "explorer.yaml: explorer/strategy/cluster_radius_m:
// expected a number, got 'far'". A value of the wrong type, NaN or infinity, a key given twice
// in one mapping, and a namespace where a value belongs are refused; keys no field list asked
// for are reported by unknownKeys(), so a misspelt key is a warning, not a silent default.
// yaml-cpp stays behind the .cpp file.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "haptic_exploration/common/field_reader.hpp"

namespace haptic_exploration {

/// A config file that cannot be read, or a value in it that does not fit its field. The message
/// starts with "<file>: <key/path>: ".
class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class YamlConfig : public FieldReader<YamlConfig> {
 public:
  /// @throw ConfigError naming the file if it cannot be opened, is not YAML (with the line), has
  ///        a duplicate key, or its root is not a mapping (an empty file is an empty mapping).
  static YamlConfig fromFile(const std::string& path);
  /// The same for YAML text; `source` names it in messages (a file name).
  static YamlConfig fromString(const std::string& text, const std::string& source);

  /// If `key` ('/'-separated from the root, e.g. "explorer/strategy/cluster_radius_m") is set,
  /// stores it in `value` and returns true; otherwise leaves `value` and returns false.
  /// Integers are accepted for floating-point fields. @throw ConfigError naming file and key if
  /// the value has another type, is NaN or infinite, does not fit the field (a negative count,
  /// a fraction for an integer), or the key is a namespace.
  bool read(const std::string& key, bool& value);
  bool read(const std::string& key, int& value);
  bool read(const std::string& key, std::size_t& value);
  bool read(const std::string& key, std::uint32_t& value);
  bool read(const std::string& key, float& value);
  bool read(const std::string& key, double& value);
  bool read(const std::string& key, std::string& value);
  bool read(const std::string& key, std::vector<double>& value);
  bool read(const std::string& key, std::vector<std::string>& value);

  /// Whether `key` (a value or a namespace) is set; does not count as reading it.
  bool has(const std::string& key) const;
  /// Counts `key` (a value or a whole namespace) as read, for keys another reader consumes.
  void markRead(const std::string& key);
  /// The values below `below` ("" = the whole file) that no read() or markRead() asked for,
  /// as key paths, sorted.
  std::vector<std::string> unknownKeys(const std::string& below = "") const;

  /// The file (or source) name used in messages.
  const std::string& source() const;
  /// "<source>: <key>: <problem>", the form of every ConfigError message.
  std::string message(const std::string& key, const std::string& problem) const;

  [[noreturn]] void enumerationError(const std::string& key, const std::string& name,
                                     const std::string& accepted) const;

 private:
  struct Impl;
  explicit YamlConfig(std::shared_ptr<Impl> impl);
  std::shared_ptr<Impl> impl_;
};

}  // namespace haptic_exploration
