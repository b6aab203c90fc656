// The per-frame pipeline of the thesis's Algorithm 2 (Figure 9): odometry prediction, features,
// segmentation (docs/model.md section 1b), clustering, matching against the landmark map, EKF
// update. No ROS: the node and process_bag both feed it clouds and odometry and publish what it
// reports.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "signature_slam/common/config.hpp"
#include "signature_slam/ekf/ekf.hpp"
#include "signature_slam/features/features.hpp"
#include "signature_slam/matching/decision.hpp"
#include "signature_slam/matching/map_store.hpp"
#include "signature_slam/sampler/sampler.hpp"
#include "signature_slam/segmentation/segmentation.hpp"

namespace signature_slam {

/// Settings of the pipeline itself (the modules have their own sections).
struct PipelineOptions {
  static constexpr const char* kSection = "pipeline";
  int seed = 1;                  // integer, seed of the one random generator of the run
  int min_landmark_points = 30;  // points, smaller clusters are shown but never mapped
  // A wall or floor segment is not a landmark: the mean of its visible part slides with the view.
  double max_landmark_std = 0.3;  // m, clusters whose largest axis std is above are not mapped
  // A cluster cut by the edge of the image is not seen whole: its mean moves with the camera (a
  // wall strip, an object entering the view). Clusters with a point this near the border of an
  // organised cloud are not mapped (0: no check; unorganised clouds are never checked).
  int border_margin = 8;  // px
  // The map stores no position uncertainty: a landmark of an earlier session enters the filter at
  // its stored mean with this std on each axis, and its first match relocalises the robot.
  double map_landmark_std = 0.05;   // m, > 0
  bool use_odometry = true;         // switch, false: constant-pose motion model (no odometry)
  double no_odometry_trans = 0.05;  // m, translation noise std per frame without odometry
  double no_odometry_rot = 0.05;    // rad, rotation noise std per frame without odometry

  template <class V>
  void visit(V&& v) {
    v("seed", seed);
    v("min_landmark_points", min_landmark_points, at_least(1));
    v("max_landmark_std", max_landmark_std, positive());
    v("border_margin", border_margin, non_negative());
    v("map_landmark_std", map_landmark_std, positive());
    v("use_odometry", use_odometry);
    v("no_odometry_trans", no_odometry_trans, positive());
    v("no_odometry_rot", no_odometry_rot, positive());
  }
};

/// Every section of a run's configuration.
struct PipelineConfig {
  FeaturesConfig features;
  SegmentationConfig segmentation;
  SamplerConfig sampler;
  DecisionConfig decision;
  EkfConfig ekf;
  PipelineOptions pipeline;

  template <class F>
  void visit_sections(F&& f) {
    f(features);
    f(segmentation);
    f(sampler);
    f(decision);
    f(ekf);
    f(pipeline);
  }
  /// The section names, for refusing unknown ones in a parameter file.
  static std::vector<std::string> sections() { return section_names<PipelineConfig>(); }
};

/// Fills every section from `source` (absent keys keep their defaults) and validates once.
/// Throws ConfigError naming the first bad key.
inline Validated<PipelineConfig> load_pipeline_config(const ParamSource& source) {
  return load_config<PipelineConfig>(source);
}

/// Milliseconds spent per stage of one frame.
struct FrameTimings {
  double features = 0.0;      // ms, FeatureExtractor::extract (its stages in FeatureResult::ms)
  double segmentation = 0.0;  // ms, Segmenter::segment
  double sampling = 0.0;      // ms, SmcSampler::step
  double decision = 0.0;      // ms, DecisionLayer::process
  double ekf = 0.0;           // ms, prediction, updates and new landmarks
  double total = 0.0;         // ms, the whole process() call
};

/// What one frame produced.
struct FrameReport {
  StampNs stamp_ns = 0;                      // ns, the cloud's stamp
  FeatureResult features;                    // observations and per-stage counts
  SegmentationStats segmentation;            // segments of the observations (obs.segment)
  std::vector<ClusterSummary> clusters;      // every cluster of the frame
  std::vector<std::size_t> mapped;           // indices of clusters sent to the map
  std::vector<ClusterDecision> decisions;    // one per `mapped` cluster
  std::vector<MeasurementOutcome> outcomes;  // EKF outcome, one per decision (absorbed: kDuplicate)
  SamplerDiagnostics sampler;                // ESS, resampling, clusters alive
  Eigen::Isometry3d T_map_base = Eigen::Isometry3d::Identity();  // after the update
  FrameTimings ms;
};

class Pipeline {
 public:
  /// `map` holds the landmarks of earlier sessions (lifelong mapping) or is empty.
  /// A plain config is checked here, once (ConfigError naming the key).
  Pipeline(const Validated<PipelineConfig>& config, const Eigen::Isometry3d& T_base_camera,
           MapStore map = MapStore());
  Pipeline(const Pipeline&) = delete;  // the decision layer refers to map_
  Pipeline& operator=(const Pipeline&) = delete;

  /// One frame: `cloud` in the camera frame, `T_odom_base` the odometry pose at its stamp.
  FrameReport process(const RawCloud& cloud, const Eigen::Isometry3d& T_odom_base);

  /// The camera extrinsics for the frames that follow (tf may move the camera on the base).
  /// Throws std::invalid_argument, nothing changed, for a non-rigid transform.
  void set_extrinsics(const Eigen::Isometry3d& T_base_camera) {
    ekf_.set_T_base_camera(T_base_camera);
  }

  const MapStore& map() const { return map_; }
  const EkfSlam& filter() const { return ekf_; }
  const PipelineConfig& config() const { return config_; }
  /// The correction that tf publishes as map -> odom.
  Eigen::Isometry3d T_map_odom() const { return ekf_.T_map_base() * T_odom_base_.inverse(); }
  std::size_t frames() const { return frames_; }

 private:
  void predict(const Eigen::Isometry3d& T_odom_base, StampNs stamp);
  std::vector<ClusterSummary> mappable(const RawCloud& cloud, FrameReport& report) const;
  void correct(FrameReport& report, const std::vector<ClusterSummary>& mapped,
               const Eigen::Isometry3d& T_map_camera);

  PipelineConfig config_;
  Rng rng_;
  FeatureExtractor features_;
  Segmenter segmenter_;
  SmcSampler sampler_;
  MapStore map_;
  DecisionLayer decision_;
  EkfSlam ekf_;
  Eigen::Isometry3d T_odom_base_ = Eigen::Isometry3d::Identity();
  std::size_t frames_ = 0;
};

/// The filter's pose covariance as (x, y, z, rx, ry, rz) with rotations about the map axes, the
/// layout of geometry_msgs/PoseWithCovariance. The planar model fills x, y and rz (yaw) only;
/// the 6-DoF model's body-frame rotation error dtheta is rotated into the map frame (R dtheta).
Eigen::Matrix<double, 6, 6> pose_covariance_map_axes(const EkfSlam& ekf);

}  // namespace signature_slam
