#include <cmath>

#include "signature_slam/pipeline/pipeline.hpp"

namespace signature_slam {

void PipelineOptions::validate() const {
  require(min_landmark_points >= 1, "pipeline/min_landmark_points", "must be >= 1");
  require(border_margin >= 0, "pipeline/border_margin", "must be >= 0");
  require(map_landmark_std > 0.0 && std::isfinite(map_landmark_std), "pipeline/map_landmark_std",
          "must be > 0");
  require(max_landmark_std > 0.0 && std::isfinite(max_landmark_std), "pipeline/max_landmark_std",
          "must be > 0");
  require(no_odometry_trans > 0.0 && std::isfinite(no_odometry_trans), "pipeline/no_odometry_trans",
          "must be > 0");
  require(no_odometry_rot > 0.0 && std::isfinite(no_odometry_rot), "pipeline/no_odometry_rot",
          "must be > 0");
}

std::vector<std::string> PipelineConfig::sections() {
  return {FeaturesConfig::kSection, SegmentationConfig::kSection, SamplerConfig::kSection,
          DecisionConfig::kSection, EkfConfig::kSection,          PipelineOptions::kSection};
}

void PipelineConfig::validate() const {
  features.validate();
  segmentation.validate();
  sampler.validate();
  decision.validate();
  ekf.validate();
  pipeline.validate();
}

PipelineConfig load_pipeline_config(const ParamSource& source) {
  PipelineConfig config;
  load_config(source, config.features);
  load_config(source, config.segmentation);
  load_config(source, config.sampler);
  load_config(source, config.decision);
  load_config(source, config.ekf);
  load_config(source, config.pipeline);
  return config;
}

}  // namespace signature_slam
