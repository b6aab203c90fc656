#include <algorithm>

#include "ros/slam_node.hpp"
#include "signature_slam/ros/ros_params.hpp"

namespace signature_slam::ros_glue {
namespace {

// Private parameters that ROS libraries read themselves: image_transport's transport hint and
// diagnostic_updater's publishing period.
bool ros_convention(const std::string& name) {
  return name == "image_transport" || name == "diagnostic_period";
}

// Top-level names under the node's private namespace ("~features/leaf" -> "features").
std::vector<std::string> private_sections(const ros::NodeHandle& pnh) {
  std::vector<std::string> names;
  std::vector<std::string> all;
  ros::param::getParamNames(all);
  const std::string prefix = pnh.getNamespace() + "/";
  for (const std::string& name : all) {
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    const std::string section = rest.substr(0, rest.find('/'));
    if (ros_convention(section)) continue;
    if (std::find(names.begin(), names.end(), section) == names.end()) names.push_back(section);
  }
  return names;
}

}  // namespace

RosConfig load_node_config(const ros::NodeHandle& pnh) {
  require_known_sections(private_sections(pnh), pnh.getNamespace() + "/",
                         "the node's private parameters");
  return load_config<RosConfig>(RosParamSource(pnh));
}

}  // namespace signature_slam::ros_glue
