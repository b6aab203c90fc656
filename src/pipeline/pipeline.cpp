#include "signature_slam/pipeline/pipeline.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "pipeline/contact.hpp"
#include "pipeline/outline.hpp"
#include "signature_slam/common/stopwatch.hpp"
#include "signature_slam/features/features.hpp"

namespace signature_slam {
namespace {

// Without odometry the base is predicted to stay put, with a per-frame noise large enough to
// cover the motion between frames (a new EKF config, checked as such).
Validated<EkfConfig> motion_model(const Validated<PipelineConfig>& config) {
  if (config->pipeline.use_odometry) return config.section(&PipelineConfig::ekf);
  EkfConfig ekf = config->ekf;
  ekf.odom_trans_floor = config->pipeline.no_odometry_trans;
  ekf.odom_rot_floor = config->pipeline.no_odometry_rot;
  return ekf;
}

// The cluster as the EKF's measurement: its mean and spread in the camera frame.
LandmarkMeasurement measurement(const ClusterSummary& cluster, std::uint64_t landmark_id,
                                const Eigen::Isometry3d& T_map_camera) {
  const Eigen::Matrix3d R_camera_map = T_map_camera.linear().transpose();
  LandmarkMeasurement m;
  m.landmark_id = landmark_id;
  m.position = T_map_camera.inverse() * cluster.mu;
  m.covariance = R_camera_map * cluster.sigma * R_camera_map.transpose();
  m.n_points = cluster.n_points;
  m.frame = MeasurementFrame::kCamera;
  return m;
}

// The variance along a covariance's longest axis (its largest eigenvalue).
double largest_variance(const Eigen::Matrix3d& sigma) {
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(sigma, Eigen::EigenvaluesOnly)
      .eigenvalues()
      .maxCoeff();
}

// The decision layer of the relocaliser's local map (docs/model.md section 11): a second piece
// that passes only by the bounds of a piece stays a landmark of its own there. The query is
// matched to the stored map, which may hold such a piece (a far face, a rim) as a landmark of its
// own from a session that saw it alone; absorbed, its signature is lost to the search.
Validated<DecisionConfig> query_decision(const Validated<PipelineConfig>& config) {
  DecisionConfig decision = config->decision;
  decision.piece_bounds = false;
  return decision;
}

MapStore checked(MapStore map) {
  Pipeline::check_map(map);
  return map;
}

}  // namespace

MapMode map_mode(const std::string& name, const std::string& field) {
  require(name == "mapping" || name == "localization", field,
          "must be \"mapping\" or \"localization\", got \"" + name + "\"");
  return name == "mapping" ? MapMode::kMapping : MapMode::kLocalization;
}

Pipeline::Pipeline(const Validated<PipelineConfig>& config, const Eigen::Isometry3d& T_base_camera,
                   MapStore map)
    : config_(*config),
      rng_(static_cast<Rng::result_type>(config->pipeline.seed)),
      features_(config.section(&PipelineConfig::features)),
      segmenter_(config.section(&PipelineConfig::segmentation), config->features.leaf),
      sampler_(config.section(&PipelineConfig::sampler)),
      map_(checked(std::move(map))),
      decision_(config.section(&PipelineConfig::decision), map_),
      ekf_(motion_model(config), T_base_camera),
      relocalizer_(config.section(&PipelineConfig::relocalization),
                   config.section(&PipelineConfig::decision), config->ekf.model()),
      local_decision_(query_decision(config), local_map_),
      loss_watch_(config->relocalization.lost_after_frames) {
  if (config_.pipeline.start == "relocalize") start_search();
}

void Pipeline::check_map(const MapStore& map) {
  const int bins = map.colour_bins();
  if (bins > 0 && bins != kColourBins) {
    throw std::invalid_argument("the map's landmarks have " + std::to_string(bins) +
                                " colour bins, the features make " + std::to_string(kColourBins) +
                                ": a map of another version of the colour signature");
  }
}

FrameReport Pipeline::process(const RawCloud& cloud, const Eigen::Isometry3d& T_odom_base) {
  const Stopwatch total;
  FrameReport report;
  report.stamp_ns = cloud.stamp_ns;
  if (state_ == TrackingState::kRelocalizing && map_.size() == 0) {
    report.searched = true;  // nothing to search: the map starts at the current pose
    report.relocalization.message = "the map is empty: nothing to match; mapping from here";
    state_ = TrackingState::kTracking;
  }
  const bool tracking = state_ == TrackingState::kTracking;

  Stopwatch watch;
  predict(T_odom_base, cloud.stamp_ns);  // motion model from the odometry increment
  report.ms.ekf = watch.ms();
  // While relocalising the frame is placed by odometry alone, in the odometry frame.
  const Eigen::Isometry3d T_frame_camera =
      (tracking ? ekf_.T_map_base() : T_odom_base_) * ekf_.T_base_camera();

  watch = Stopwatch();
  report.features = features_.extract(cloud, T_frame_camera);  // docs/model.md section 8, step 2
  report.ms.features = watch.ms();

  watch = Stopwatch();
  report.segmentation = segmenter_.segment(cloud, report.features);  // docs/model.md section 1b
  report.ms.segmentation = watch.ms();

  watch = Stopwatch();
  FrameResult clustering = sampler_.step(report.features.obs, rng_);  // line 4
  report.clusters = std::move(clustering.clusters);
  report.sampler = std::move(clustering.diag);
  report.ms.sampling = watch.ms();

  watch = Stopwatch();
  const std::vector<ClusterSummary> mapped = mappable(cloud, report);
  if (tracking) {
    track(report, mapped, T_frame_camera);  // lines 5-12 and the EKF update
  } else {
    component_landmarks_.clear();            // the frame is placed in the odometry frame
    search(report, mapped, T_frame_camera);  // global relocalisation in the map
    report.ms.decision = watch.ms();
  }

  report.state = state_;
  report.localized = state_ == TrackingState::kTracking && !report.lost;
  if (report.localized) T_map_odom_ = ekf_.T_map_base() * T_odom_base_.inverse();
  report.T_map_base = report.localized ? ekf_.T_map_base() : T_map_odom_ * T_odom_base_;
  ++frames_;
  report.ms.total = total.ms();
  return report;
}

void Pipeline::predict(const Eigen::Isometry3d& T_odom_base, StampNs stamp) {
  const Eigen::Isometry3d odometry =
      config_.pipeline.use_odometry ? T_odom_base : Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d T_prev_curr =
      frames_ == 0 ? Eigen::Isometry3d::Identity() : T_odom_base_.inverse() * odometry;
  if (state_ == TrackingState::kTracking) ekf_.predict(T_prev_curr, stamp);
  T_odom_base_ = odometry;
}

// The clusters that become landmarks: enough points, compact (not a wall or the floor), not cut by
// the image border, and standing in front of what surrounds them.
std::vector<ClusterSummary> Pipeline::mappable(const RawCloud& cloud, FrameReport& report) const {
  const PipelineOptions& options = config_.pipeline;
  const std::vector<bool> cut =
      outline::rows_at_border(cloud, report.features, options.border_margin);
  const auto min_points = static_cast<std::size_t>(options.min_landmark_points);
  const double max_variance = options.max_landmark_std * options.max_landmark_std;
  std::vector<std::size_t> candidates;
  for (std::size_t i = 0; i < report.clusters.size(); ++i) {
    const ClusterSummary& c = report.clusters[i];
    if (c.n_points < min_points || largest_variance(c.sigma) > max_variance) continue;
    if (std::none_of(c.point_indices.begin(), c.point_indices.end(),
                     [&](std::uint32_t row) { return cut[row]; })) {
      candidates.push_back(i);
    }
  }
  const std::vector<double> edge = edge_shares(cloud, report, candidates);
  std::vector<ClusterSummary> out;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    if (edge[k] >= 0.0 && edge[k] < options.min_outline_edge) continue;
    report.mapped.push_back(candidates[k]);
    out.push_back(report.clusters[candidates[k]]);
  }
  return out;
}

// Per candidate cluster: outline::edge_shares over the raw pixels of its rows (-1: not checked).
std::vector<double> Pipeline::edge_shares(const RawCloud& cloud, const FrameReport& report,
                                          const std::vector<std::size_t>& candidates) const {
  const auto& point_of_raw = report.features.point_of_raw;
  if (config_.pipeline.min_outline_edge <= 0.0 || candidates.empty() || cloud.height <= 1 ||
      point_of_raw.size() != cloud.size()) {
    return std::vector<double>(candidates.size(), -1.0);
  }
  std::vector<std::int32_t> candidate_of_row(report.features.obs.size(), -1);
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    for (const std::uint32_t row : report.clusters[candidates[k]].point_indices) {
      candidate_of_row[row] = static_cast<std::int32_t>(k);
    }
  }
  std::vector<std::int32_t> candidate_of_raw(cloud.size(), -1);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (point_of_raw[i] >= 0) candidate_of_raw[i] = candidate_of_row[point_of_raw[i]];
  }
  const outline::DepthStep step{config_.pipeline.outline_gap, config_.ekf.meas_depth_coeff};
  return outline::edge_shares(cloud, candidate_of_raw, candidates.size(), step);
}

void Pipeline::track(FrameReport& report, const std::vector<ClusterSummary>& mapped,
                     const Eigen::Isometry3d& T_map_camera) {
  Stopwatch watch;
  // How far each pair's means may be apart: the filter's innovation covariance of the update the
  // pair would make; a landmark of an earlier session the filter does not know yet counts with
  // its stored mean and map_landmark_std, as it would enter.
  const double s = config_.pipeline.map_landmark_std;
  std::vector<LandmarkMeasurement> measured;  // each cluster as a measurement, once
  for (const ClusterSummary& c : mapped) measured.push_back(measurement(c, 0, T_map_camera));
  const OffsetCovariance offset = [&](std::size_t i, const Landmark& landmark) {
    LandmarkMeasurement m = measured[i];
    m.landmark_id = landmark.id;
    std::optional<Eigen::Matrix3d> C = ekf_.association_covariance(m);
    if (!C && !ekf_.knows_landmark(landmark.id)) {
      C = ekf_.association_covariance(m, landmark.mean.cast<double>(),
                                      s * s * Eigen::Matrix3d::Identity());
    }
    return C.value_or(Eigen::Matrix3d::Zero());
  };
  // Candidates as far as the filter's gate reaches along the largest axis of where the pose puts
  // each cluster (a landmark at the cluster's mean, uncorrelated with the state): when the pose is
  // this uncertain a landmark beyond the fixed search radius may still be the one seen.
  const double gate = std::sqrt(config_.ekf.gate_chi2);
  const CandidateReach reach = [&](std::size_t i) {
    const std::optional<Eigen::Matrix3d> C =
        ekf_.association_covariance(measured[i], mapped[i].mu, Eigen::Matrix3d::Zero());
    return C ? gate * std::sqrt(largest_variance(*C)) : 0.0;
  };
  // The landmark each cluster's mixture component was associated with in the frames before.
  const Continuation continuation = [&](std::size_t i) {
    const auto it = component_landmarks_.find(mapped[i].id);
    return it == component_landmarks_.end() ? std::uint64_t{0} : it->second;
  };
  // Two clusters of the frame touch when no empty voxel of the features' grid lies between them.
  const Eigen::Isometry3d T_camera_map = T_map_camera.inverse();
  const Touching touching = [&](std::size_t i, std::size_t j) {
    return contact::touching(report.features.obs, mapped[i], mapped[j], T_camera_map,
                             config_.features.leaf);
  };
  report.decisions =
      mode_ == MapMode::kMapping
          ? decision_.process(mapped, report.stamp_ns, offset, reach, continuation, touching)
          : decision_.match(mapped, offset, reach, continuation);
  remember_components(report, mapped);
  report.ms.decision = watch.ms();
  watch = Stopwatch();
  correct(report, mapped, T_map_camera);  // the matched and new landmarks update the EKF
  watch_for_loss(report);
  report.ms.ekf += watch.ms();
}

// Each mapped cluster's component keeps the landmark it was matched to, made, or absorbed by, for
// as long as the sampler keeps the component; the components that ended are forgotten.
void Pipeline::remember_components(const FrameReport& report,
                                   const std::vector<ClusterSummary>& mapped) {
  std::unordered_map<std::uint64_t, std::uint64_t> alive;
  for (const ClusterSummary& c : report.clusters) {
    const auto it = component_landmarks_.find(c.id);
    if (it != component_landmarks_.end()) alive.insert(*it);
  }
  for (std::size_t i = 0; i < mapped.size(); ++i) {
    if (report.decisions[i].landmark_id != 0) alive[mapped[i].id] = report.decisions[i].landmark_id;
  }
  component_landmarks_ = std::move(alive);
}

void Pipeline::correct(FrameReport& report, const std::vector<ClusterSummary>& mapped,
                       const Eigen::Isometry3d& T_map_camera) {
  // A matched landmark is an update: one the filter does not know yet (of an earlier session)
  // first enters it at its stored mean. A new landmark enters through the inverse model.
  // An absorbed cluster (a second piece of a matched landmark) is no measurement, nor is an
  // unmatched one in localisation mode (landmark id 0: kUnknownLandmark).
  std::vector<LandmarkMeasurement> batch[2];
  std::vector<std::size_t> index[2];
  const double s = config_.pipeline.map_landmark_std;
  report.outcomes.assign(report.decisions.size(), {});
  for (std::size_t i = 0; i < report.decisions.size(); ++i) {
    const ClusterDecision& decision = report.decisions[i];
    if (decision.absorbed) {
      report.outcomes[i] = {decision.landmark_id, MeasurementStatus::kDuplicate, 0.0};
      continue;
    }
    if (decision.landmark_id == 0) {
      report.outcomes[i] = {0, MeasurementStatus::kUnknownLandmark, 0.0};
      continue;
    }
    if (!decision.is_new && !ekf_.knows_landmark(decision.landmark_id)) {
      ekf_.add_known_landmark(decision.landmark_id,
                              map_.get(decision.landmark_id).mean.cast<double>(),
                              s * s * Eigen::Matrix3d::Identity());
    }
    const int add = decision.is_new ? 1 : 0;
    batch[add].push_back(measurement(mapped[i], decision.landmark_id, T_map_camera));
    index[add].push_back(i);
  }
  const EkfFrameResult results[2] = {ekf_.update(report.stamp_ns, batch[0]),
                                     ekf_.add_landmarks(report.stamp_ns, batch[1])};
  for (int add = 0; add < 2; ++add) {
    for (std::size_t k = 0; k < index[add].size(); ++k) {
      report.outcomes[index[add][k]] = results[add].outcomes[k];
    }
  }
  // The map keeps the filter's estimate of each landmark's position (in mapping mode): every
  // landmark in the state, as an update moves the unseen ones too through their correlation with
  // the pose (a loop closed corrects the whole loop), and the candidates are searched in the map;
  // and the landmarks evicted in this frame, with the estimate they left the state with.
  if (mode_ == MapMode::kLocalization) return;
  std::vector<std::uint64_t> ids = ekf_.landmark_ids();
  for (const EkfFrameResult& result : results) {
    ids.insert(ids.end(), result.evicted.begin(), result.evicted.end());
  }
  for (const std::uint64_t id : ids) {
    Landmark landmark = map_.get(id);
    const Eigen::Vector3f mean = ekf_.landmark_position(id).cast<float>();
    if (landmark.mean == mean) continue;
    landmark.mean = mean;
    map_.update(landmark);
  }
}

}  // namespace signature_slam
