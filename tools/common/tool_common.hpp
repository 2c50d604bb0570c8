#pragma once
// Small pieces every command-line tool of this package shares: strict "--key value" argument
// parsing with errors that name the bad argument, and output-folder handling.

#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace haptic_exploration::tools {

/// Thrown for a bad command line; the tool prints the message and its usage and exits with 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parses `--key value` and `--flag` arguments against a declared set of options.
class CommandLine {
 public:
  /// @param value_options options that take a value; @param flag_options options that do not.
  /// @throw UsageError on an unknown option, a missing value, or a repeated option.
  CommandLine(int argc, const char* const* argv, const std::set<std::string>& value_options,
              const std::set<std::string>& flag_options = {"help"});

  bool has(const std::string& key) const;
  bool flag(const std::string& key) const { return has(key); }
  /// @throw UsageError if the option is missing.
  std::string required(const std::string& key) const;
  std::string value(const std::string& key, const std::string& fallback) const;
  /// @throw UsageError if the value is not a finite number / an integer.
  double number(const std::string& key, double fallback) const;
  long integer(const std::string& key, long fallback) const;

 private:
  std::map<std::string, std::string> values_;
};

/// Splits "A,B,C" into {"A","B","C"}, trimming spaces; empty items are dropped.
std::vector<std::string> splitList(const std::string& text, char separator = ',');

}  // namespace haptic_exploration::tools
