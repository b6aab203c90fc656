#include "signature_slam/ros/ros_params.hpp"

#include <XmlRpcValue.h>

namespace signature_slam::ros_glue {
namespace {

// The parameter at `key`, or false when absent.
bool fetch(const ros::NodeHandle& nh, const std::string& key, XmlRpc::XmlRpcValue& value) {
  return nh.hasParam(key) && nh.getParam(key, value);
}

double as_number(XmlRpc::XmlRpcValue& value, const std::string& key) {
  if (value.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(value);
  if (value.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(value);
  throw ConfigError(key + ": expected a number");
}

}  // namespace

std::vector<std::string> RosParamSource::keys(const std::string& section) const {
  std::vector<std::string> out;
  XmlRpc::XmlRpcValue value;
  if (!fetch(nh_, section, value)) return out;
  require(value.getType() == XmlRpc::XmlRpcValue::TypeStruct, nh_.resolveName(section),
          "expected a map of parameters");
  for (const auto& entry : value) out.push_back(entry.first);
  return out;
}

bool RosParamSource::read(const std::string& key, double& out) const {
  XmlRpc::XmlRpcValue value;
  if (!fetch(nh_, key, value)) return false;
  out = as_number(value, nh_.resolveName(key));
  return true;
}

bool RosParamSource::read(const std::string& key, int& out) const {
  XmlRpc::XmlRpcValue value;
  if (!fetch(nh_, key, value)) return false;
  require(value.getType() == XmlRpc::XmlRpcValue::TypeInt, nh_.resolveName(key),
          "expected an integer");
  out = static_cast<int>(value);
  return true;
}

bool RosParamSource::read(const std::string& key, bool& out) const {
  XmlRpc::XmlRpcValue value;
  if (!fetch(nh_, key, value)) return false;
  require(value.getType() == XmlRpc::XmlRpcValue::TypeBoolean, nh_.resolveName(key),
          "expected true or false");
  out = static_cast<bool>(value);
  return true;
}

bool RosParamSource::read(const std::string& key, std::string& out) const {
  XmlRpc::XmlRpcValue value;
  if (!fetch(nh_, key, value)) return false;
  require(value.getType() == XmlRpc::XmlRpcValue::TypeString, nh_.resolveName(key),
          "expected a string");
  out = static_cast<std::string>(value);
  return true;
}

bool RosParamSource::read(const std::string& key, std::vector<double>& out) const {
  XmlRpc::XmlRpcValue value;
  if (!fetch(nh_, key, value)) return false;
  const std::string name = nh_.resolveName(key);
  require(value.getType() == XmlRpc::XmlRpcValue::TypeArray, name, "expected a list of numbers");
  out.clear();
  for (int i = 0; i < value.size(); ++i) out.push_back(as_number(value[i], name));
  return true;
}

}  // namespace signature_slam::ros_glue
