// The per-frame pipeline of docs/model.md section 8 (the thesis's Algorithm 2): odometry
// prediction, features, segmentation (docs/model.md section 1b), clustering, matching against the
// landmark map, EKF update. No ROS: the node and process_bag both feed it clouds and odometry and
// publish what it reports.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "signature_slam/common/config.hpp"
#include "signature_slam/ekf/ekf.hpp"
#include "signature_slam/features/features.hpp"
#include "signature_slam/matching/decision.hpp"
#include "signature_slam/matching/map_store.hpp"
#include "signature_slam/matching/relocalization.hpp"
#include "signature_slam/pipeline/loss_watch.hpp"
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
  // A landmark is an object in front of the room: along some of its outline the depth image
  // steps back (farther by outline_gap plus 3 sigma of ekf/meas_depth_coeff's depth noise) or has
  // no depth. A piece of a wall or the floor is surrounded by the same surface. Clusters with a
  // smaller share of such outline samples are not mapped (0: no check; organised clouds only).
  double min_outline_edge = 0.1;  // fraction in [0, 1] of the outline samples
  double outline_gap = 0.05;      // m, > 0: how much farther the surface behind an object lies
  // The map stores no position uncertainty: a landmark of an earlier session enters the filter at
  // its stored mean with this std on each axis (with start "origin" its first match relocalises
  // the robot).
  double map_landmark_std = 0.05;   // m, > 0
  bool use_odometry = true;         // switch, false: constant-pose motion model (no odometry)
  double no_odometry_trans = 0.05;  // m, translation noise std per frame without odometry
  double no_odometry_rot = 0.05;    // rad, rotation noise std per frame without odometry
  // name, how a session begins: "relocalize" finds the robot in a loaded map by its landmarks
  // (global relocalisation) before mapping anything into it, and starts at the origin of an empty
  // map; "origin" takes the start pose as the map's origin.
  std::string start = "relocalize";

  template <class V>
  void visit(V&& v) {
    v("seed", seed);
    v("min_landmark_points", min_landmark_points, at_least(1));
    v("max_landmark_std", max_landmark_std, positive());
    v("border_margin", border_margin, non_negative());
    v("min_outline_edge", min_outline_edge, non_negative() && at_most(1.0));
    v("outline_gap", outline_gap, positive());
    v("map_landmark_std", map_landmark_std, positive());
    v("use_odometry", use_odometry);
    v("no_odometry_trans", no_odometry_trans, positive());
    v("no_odometry_rot", no_odometry_rot, positive());
    v("start", start, one_of({"relocalize", "origin"}));
  }
};

/// Every section of a run's configuration.
struct PipelineConfig {
  FeaturesConfig features;
  SegmentationConfig segmentation;
  SamplerConfig sampler;
  DecisionConfig decision;
  EkfConfig ekf;
  RelocalizationConfig relocalization;
  PipelineOptions pipeline;

  template <class F>
  void visit_sections(F&& f) {
    f(features);
    f(segmentation);
    f(sampler);
    f(decision);
    f(ekf);
    f(relocalization);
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

/// What the pipeline does with the map: "mapping" matches, merges and adds landmarks;
/// "localization" matches them to correct the pose and changes nothing in the map.
enum class MapMode { kMapping, kLocalization };
/// Parses "mapping" or "localization"; throws ConfigError naming `field` otherwise.
MapMode map_mode(const std::string& name, const std::string& field);

/// Whether the pipeline knows where the robot is in the map.
enum class TrackingState {
  kTracking,      // the filter tracks the pose in the map frame
  kRelocalizing,  // searching the map (at the start, or after tracking was lost); nothing mapped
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
  // After the update; while relocalising (localized false) the last pose known in the map.
  Eigen::Isometry3d T_map_base = Eigen::Isometry3d::Identity();
  TrackingState state = TrackingState::kTracking;  // after this frame
  bool localized = true;  // T_map_base is this frame's pose in the map frame
  bool lost = false;      // tracking was lost at this frame; the search starts with the next
  bool searched = false;  // a relocalisation search ran in this frame (its result below)
  RelocalizationResult relocalization;
  FrameTimings ms;
};

class Pipeline {
 public:
  /// `map` holds the landmarks of earlier sessions (lifelong mapping) or is empty. With
  /// pipeline/start "relocalize" and landmarks in `map` the first frames search for the robot
  /// in it. Throws std::invalid_argument when the map's colour bins are not the features'.
  /// A plain config is checked here, once (ConfigError naming the key).
  Pipeline(const Validated<PipelineConfig>& config, const Eigen::Isometry3d& T_base_camera,
           MapStore map = MapStore());
  Pipeline(const Pipeline&) = delete;  // the decision layer refers to map_
  /// Throws std::invalid_argument when the landmarks of `map` have colour bins other than the
  /// features' (a map of another version of the colour signature); an empty map passes.
  static void check_map(const MapStore& map);
  Pipeline& operator=(const Pipeline&) = delete;

  /// One frame: `cloud` in the camera frame, `T_odom_base` the odometry pose at its stamp.
  FrameReport process(const RawCloud& cloud, const Eigen::Isometry3d& T_odom_base);

  /// The camera extrinsics for the frames that follow (tf may move the camera on the base).
  /// Throws std::invalid_argument, nothing changed, for a non-rigid transform.
  void set_extrinsics(const Eigen::Isometry3d& T_base_camera) {
    ekf_.set_T_base_camera(T_base_camera);
  }

  /// Mapping or localisation only, from the next frame on.
  void set_mode(MapMode mode) { mode_ = mode; }
  MapMode mode() const { return mode_; }
  TrackingState state() const { return state_; }

  /// The robot's pose now (at the last frame's odometry) and its covariance (x, y, z, rx, ry,
  /// rz with rotations about the map axes, the layout of geometry_msgs/PoseWithCovariance; the
  /// planar model reads x, y and yaw): an operator's /initialpose. Tracking continues from it.
  /// Throws std::invalid_argument, nothing changed, for a non-rigid pose or a covariance that is
  /// not finite, symmetric and positive semi-definite.
  void set_pose(const Eigen::Isometry3d& T_map_base,
                const Eigen::Matrix<double, 6, 6>& covariance_map_axes);
  /// Searches the map for the robot again from the next frame on (as when tracking is lost).
  void relocalize();

  const MapStore& map() const { return map_; }
  const EkfSlam& filter() const { return ekf_; }
  const PipelineConfig& config() const { return config_; }
  /// The correction that tf publishes as map -> odom: while relocalising, the last one known.
  Eigen::Isometry3d T_map_odom() const { return T_map_odom_; }
  std::size_t frames() const { return frames_; }

 private:
  void predict(const Eigen::Isometry3d& T_odom_base, StampNs stamp);
  std::vector<ClusterSummary> mappable(const RawCloud& cloud, FrameReport& report) const;
  std::vector<double> edge_shares(const RawCloud& cloud, const FrameReport& report,
                                  const std::vector<std::size_t>& candidates) const;
  void track(FrameReport& report, const std::vector<ClusterSummary>& mapped,
             const Eigen::Isometry3d& T_map_camera);
  void remember_components(const FrameReport& report, const std::vector<ClusterSummary>& mapped);
  void correct(FrameReport& report, const std::vector<ClusterSummary>& mapped,
               const Eigen::Isometry3d& T_map_camera);
  void watch_for_loss(FrameReport& report);
  void search(FrameReport& report, const std::vector<ClusterSummary>& mapped,
              const Eigen::Isometry3d& T_odom_camera);
  std::vector<QueryLandmark> query(StampNs stamp, const Eigen::Isometry3d& T_odom_camera) const;
  void record_drift(StampNs stamp);
  void prune_local(StampNs stamp);
  void start_search();

  PipelineConfig config_;
  Rng rng_;
  FeatureExtractor features_;
  Segmenter segmenter_;
  SmcSampler sampler_;
  MapStore map_;
  DecisionLayer decision_;
  EkfSlam ekf_;
  Relocalizer relocalizer_;
  // While relocalising: the landmarks of the recent frames in the odometry frame (placed by
  // odometry alone, matched with each other by a decision layer of their own), and the map's.
  MapStore local_map_;
  DecisionLayer local_decision_;
  std::vector<Landmark> map_landmarks_;
  // Per frame of the search: the odometry's noise summed over its increments since the search
  // began (the EKF's noise model), so that the drift between two frames is their difference.
  struct Drift {
    StampNs stamp;
    Eigen::Isometry3d T_odom_base;
    OdometryDrift total;
  };
  std::vector<Drift> recent_odometry_;
  MapMode mode_ = MapMode::kMapping;
  TrackingState state_ = TrackingState::kTracking;
  LossWatch loss_watch_;
  // The landmark of each mixture component (ClusterSummary::id) while tracking (decision.hpp).
  std::unordered_map<std::uint64_t, std::uint64_t> component_landmarks_;
  Eigen::Isometry3d T_odom_base_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_map_odom_ = Eigen::Isometry3d::Identity();
  std::size_t frames_ = 0;
};

/// The filter's pose covariance as (x, y, z, rx, ry, rz) with rotations about the map axes, the
/// layout of geometry_msgs/PoseWithCovariance. The planar model fills x, y and rz (yaw) only;
/// the 6-DoF model's body-frame rotation error dtheta is rotated into the map frame (R dtheta).
Eigen::Matrix<double, 6, 6> pose_covariance_map_axes(const EkfSlam& ekf);

/// The inverse of pose_covariance_map_axes for a pose T_map_base: the covariance of the filter's
/// pose error (EkfSlam::error_covariance's pose block) whose map-axes form is `map_axes`.
Eigen::MatrixXd pose_error_covariance(PoseModel model, const Eigen::Isometry3d& T_map_base,
                                      const Eigen::Matrix<double, 6, 6>& map_axes);

}  // namespace signature_slam
