#include "parameters.hpp"

#include <ros/console.h>
#include <ros/node_handle.h>

#include <cmath>
#include <limits>
#include <utility>

namespace haptic_exploration::nodes {
namespace {

using XmlRpc::XmlRpcValue;

std::vector<std::string> splitKey(const std::string& key) {
  std::vector<std::string> parts;
  std::size_t begin = 0;
  while (begin <= key.size()) {
    const std::size_t end = key.find('/', begin);
    const std::string part = key.substr(begin, end == std::string::npos ? end : end - begin);
    if (!part.empty()) parts.push_back(part);
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  return parts;
}

const char* typeName(XmlRpcValue::Type type) {
  switch (type) {
    case XmlRpcValue::TypeBoolean:
      return "a bool";
    case XmlRpcValue::TypeInt:
      return "an int";
    case XmlRpcValue::TypeDouble:
      return "a double";
    case XmlRpcValue::TypeString:
      return "a string";
    case XmlRpcValue::TypeArray:
      return "a list";
    case XmlRpcValue::TypeStruct:
      return "a namespace";
    default:
      return "another type";
  }
}

double asNumber(const XmlRpcValue& v) {
  return v.getType() == XmlRpcValue::TypeInt ? static_cast<double>(static_cast<const int&>(v))
                                             : static_cast<const double&>(v);
}

bool isNumber(const XmlRpcValue& v) {
  return v.getType() == XmlRpcValue::TypeInt || v.getType() == XmlRpcValue::TypeDouble;
}

}  // namespace

ParamReader::ParamReader(XmlRpc::XmlRpcValue params, std::string ns)
    : params_(std::move(params)), ns_(std::move(ns)) {
  if (params_.getType() == XmlRpcValue::TypeInvalid) {
    params_ = XmlRpcValue();
    params_.begin();  // assertStruct() turns an invalid value into an empty struct
  }
  if (params_.getType() != XmlRpcValue::TypeStruct) {
    throw ParamError(ns_ + " is " + typeName(params_.getType()) + ", expected a namespace");
  }
  while (!ns_.empty() && ns_.back() == '/') ns_.pop_back();
}

ParamReader ParamReader::fromNodeHandle(const ros::NodeHandle& nh) {
  XmlRpcValue params;
  if (!nh.getParam(nh.getNamespace(), params)) params = XmlRpcValue();
  return ParamReader(std::move(params), nh.getNamespace());
}

std::string ParamReader::fullName(const std::string& key) const { return ns_ + "/" + key; }

const XmlRpc::XmlRpcValue* ParamReader::find(const std::string& key) {
  read_.insert(key);
  const XmlRpcValue* node = &params_;
  for (const std::string& part : splitKey(key)) {
    if (node->getType() != XmlRpcValue::TypeStruct) {
      throw ParamError(fullName(key) + ": a parent of it is " + typeName(node->getType()) +
                       ", not a namespace");
    }
    if (!node->hasMember(part)) return nullptr;
    node = &(*node)[part];
  }
  if (node->getType() == XmlRpcValue::TypeStruct) {
    throw ParamError(fullName(key) + " is a namespace, expected a value");
  }
  return node;
}

bool ParamReader::read(const std::string& key, bool& value) {
  const XmlRpcValue* v = find(key);
  if (v == nullptr) return false;
  if (v->getType() != XmlRpcValue::TypeBoolean) {
    throw ParamError(fullName(key) + " is " + typeName(v->getType()) + ", expected a bool");
  }
  value = static_cast<const bool&>(*v);
  return true;
}

bool ParamReader::read(const std::string& key, int& value) {
  const XmlRpcValue* v = find(key);
  if (v == nullptr) return false;
  if (v->getType() != XmlRpcValue::TypeInt) {
    throw ParamError(fullName(key) + " is " + typeName(v->getType()) + ", expected an int");
  }
  value = static_cast<const int&>(*v);
  return true;
}

bool ParamReader::read(const std::string& key, std::size_t& value) {
  int i = 0;
  if (!read(key, i)) return false;
  if (i < 0) {
    throw ParamError(fullName(key) + " = " + std::to_string(i) + ", expected a count >= 0");
  }
  value = static_cast<std::size_t>(i);
  return true;
}

bool ParamReader::read(const std::string& key, std::uint32_t& value) {
  std::size_t n = 0;
  if (!read(key, n)) return false;
  value = static_cast<std::uint32_t>(n);  // XmlRpc ints are 32-bit signed: always fits
  return true;
}

bool ParamReader::read(const std::string& key, double& value) {
  const XmlRpcValue* v = find(key);
  if (v == nullptr) return false;
  if (!isNumber(*v)) {
    throw ParamError(fullName(key) + " is " + typeName(v->getType()) + ", expected a number");
  }
  value = asNumber(*v);
  return true;
}

bool ParamReader::read(const std::string& key, float& value) {
  double d = value;
  if (!read(key, d)) return false;
  if (std::isfinite(d) && std::abs(d) > std::numeric_limits<float>::max()) {
    throw ParamError(fullName(key) + " = " + std::to_string(d) + " does not fit a float");
  }
  value = static_cast<float>(d);
  return true;
}

bool ParamReader::read(const std::string& key, std::string& value) {
  const XmlRpcValue* v = find(key);
  if (v == nullptr) return false;
  if (v->getType() != XmlRpcValue::TypeString) {
    throw ParamError(fullName(key) + " is " + typeName(v->getType()) + ", expected a string");
  }
  value = static_cast<const std::string&>(*v);
  return true;
}

bool ParamReader::read(const std::string& key, std::vector<double>& value) {
  const XmlRpcValue* v = find(key);
  if (v == nullptr) return false;
  if (v->getType() != XmlRpcValue::TypeArray) {
    throw ParamError(fullName(key) + " is " + typeName(v->getType()) +
                     ", expected a list of numbers");
  }
  std::vector<double> out;
  for (int i = 0; i < v->size(); ++i) {
    const XmlRpcValue& item = (*v)[i];
    if (!isNumber(item)) {
      throw ParamError(fullName(key) + "[" + std::to_string(i) + "] is " +
                       typeName(item.getType()) + ", expected a number");
    }
    out.push_back(asNumber(item));
  }
  value = std::move(out);
  return true;
}

bool ParamReader::read(const std::string& key, std::vector<std::string>& value) {
  const XmlRpcValue* v = find(key);
  if (v == nullptr) return false;
  if (v->getType() != XmlRpcValue::TypeArray) {
    throw ParamError(fullName(key) + " is " + typeName(v->getType()) +
                     ", expected a list of strings");
  }
  std::vector<std::string> out;
  for (int i = 0; i < v->size(); ++i) {
    const XmlRpcValue& item = (*v)[i];
    if (item.getType() != XmlRpcValue::TypeString) {
      throw ParamError(fullName(key) + "[" + std::to_string(i) + "] is " +
                       typeName(item.getType()) + ", expected a string");
    }
    out.push_back(static_cast<const std::string&>(item));
  }
  value = std::move(out);
  return true;
}

ParamReader::Scope::Scope(ParamReader& reader, const std::string& sub_namespace) : reader_(reader) {
  reader_.push(sub_namespace);
}

ParamReader::Scope::~Scope() { reader_.pop(); }

void ParamReader::markRead(const std::string& key) { read_.insert(prefix() + key); }

void ParamReader::enumerationError(const std::string& key, const std::string& name,
                                   const std::string& accepted) const {
  throw ParamError(fullName(key) + " = '" + name + "', expected one of: " + accepted);
}

bool ParamReader::isRead(const std::string& key) const {
  // A leaf counts as read when it, or a namespace above it, was asked for.
  const std::vector<std::string> parts = splitKey(key);
  std::string path;
  for (const std::string& part : parts) {
    path += path.empty() ? part : "/" + part;
    if (read_.count(path) > 0) return true;
  }
  return false;
}

void ParamReader::collectLeaves(const XmlRpc::XmlRpcValue& value, const std::string& path,
                                std::vector<std::string>& out) const {
  if (value.getType() == XmlRpcValue::TypeStruct) {
    for (const auto& member : value) {
      collectLeaves(member.second, path.empty() ? member.first : path + "/" + member.first, out);
    }
  } else if (!isRead(path)) {
    out.push_back(path);
  }
}

std::vector<std::string> ParamReader::unreadKeys() const {
  std::vector<std::string> keys;
  collectLeaves(params_, "", keys);
  for (auto& key : keys) key = fullName(key);
  return keys;  // std::map order: sorted
}

std::size_t ParamReader::warnUnread() const {
  const auto keys = unreadKeys();
  for (const auto& key : keys) {
    ROS_WARN("Parameter %s is set but nothing reads it (misspelt, or meant for another node?)",
             key.c_str());
  }
  return keys.size();
}

}  // namespace haptic_exploration::nodes
