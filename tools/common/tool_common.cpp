#include "common/tool_common.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace haptic_exploration::tools {

CommandLine::CommandLine(int argc, const char* const* argv,
                         const std::set<std::string>& value_options,
                         const std::set<std::string>& flag_options) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0 || arg.size() == 2) {
      throw UsageError("unexpected argument '" + arg + "' (options start with --)");
    }
    std::string key = arg.substr(2);
    std::string inline_value;
    bool has_inline_value = false;
    if (const auto eq = key.find('='); eq != std::string::npos) {
      inline_value = key.substr(eq + 1);
      key = key.substr(0, eq);
      has_inline_value = true;
    }
    if (values_.count(key) != 0) throw UsageError("option --" + key + " given twice");
    if (flag_options.count(key) != 0) {
      if (has_inline_value) throw UsageError("option --" + key + " takes no value");
      values_[key] = "";
    } else if (value_options.count(key) != 0) {
      if (has_inline_value) {
        values_[key] = inline_value;
      } else {
        if (i + 1 >= argc) throw UsageError("option --" + key + " needs a value");
        values_[key] = argv[++i];
      }
    } else {
      throw UsageError("unknown option --" + key);
    }
  }
}

bool CommandLine::has(const std::string& key) const { return values_.count(key) != 0; }

std::string CommandLine::required(const std::string& key) const {
  const auto it = values_.find(key);
  if (it == values_.end()) throw UsageError("missing required option --" + key);
  return it->second;
}

std::string CommandLine::value(const std::string& key, const std::string& fallback) const {
  const auto it = values_.find(key);
  return it == values_.end() ? fallback : it->second;
}

double CommandLine::number(const std::string& key, double fallback) const {
  const auto it = values_.find(key);
  if (it == values_.end()) return fallback;
  const char* begin = it->second.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (end == begin || *end != '\0' || errno != 0 || !std::isfinite(v)) {
    throw UsageError("option --" + key + " needs a number, got '" + it->second + "'");
  }
  return v;
}

long CommandLine::integer(const std::string& key, long fallback) const {
  const auto it = values_.find(key);
  if (it == values_.end()) return fallback;
  const char* begin = it->second.c_str();
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(begin, &end, 10);
  if (end == begin || *end != '\0' || errno != 0) {
    throw UsageError("option --" + key + " needs an integer, got '" + it->second + "'");
  }
  return v;
}

std::vector<std::string> splitList(const std::string& text, char separator) {
  std::vector<std::string> items;
  std::string current;
  auto flush = [&] {
    const auto first = current.find_first_not_of(" \t");
    const auto last = current.find_last_not_of(" \t");
    if (first != std::string::npos) items.push_back(current.substr(first, last - first + 1));
    current.clear();
  };
  for (char c : text) {
    if (c == separator) {
      flush();
    } else {
      current += c;
    }
  }
  flush();
  return items;
}

}  // namespace haptic_exploration::tools
