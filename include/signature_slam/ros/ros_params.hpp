// A ParamSource over the ROS parameter server, so the node fills the same config structs (through
// the same field lists) as the tools do from YAML. Keys "section/name" are looked up relative to
// the given node handle (the node's private namespace: ~section/name).
#pragma once

#include <ros/node_handle.h>

#include <string>
#include <vector>

#include "signature_slam/common/config.hpp"

namespace signature_slam::ros_glue {

class RosParamSource final : public ParamSource {
 public:
  explicit RosParamSource(const ros::NodeHandle& nh) : nh_(nh) {}

  std::vector<std::string> keys(const std::string& section) const override;
  bool read(const std::string& key, double& value) const override;
  bool read(const std::string& key, int& value) const override;
  bool read(const std::string& key, bool& value) const override;
  bool read(const std::string& key, std::string& value) const override;
  bool read(const std::string& key, std::vector<double>& value) const override;

 private:
  ros::NodeHandle nh_;
};

}  // namespace signature_slam::ros_glue
