#include "signature_slam/ros/ros_config.hpp"

#include <algorithm>

#include "signature_slam/pipeline/pipeline.hpp"

namespace signature_slam::ros_glue {

void require_known_sections(const std::vector<std::string>& present, const std::string& prefix,
                            const std::string& origin) {
  std::vector<std::string> known = PipelineConfig::sections();
  known.push_back(RosConfig::kSection);
  for (const std::string& section : present) {
    require(std::find(known.begin(), known.end(), section) != known.end(), prefix + section,
            "unknown section in " + origin);
  }
}

}  // namespace signature_slam::ros_glue
