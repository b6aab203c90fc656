// The pipeline's relocalising state (docs/model.md section 11): the recent frames' landmarks
// placed by odometry, searched for in the map; the loss of tracking; a pose given from outside.
#include <algorithm>
#include <cmath>

#include "signature_slam/ekf/ekf_models.hpp"
#include "signature_slam/pipeline/pipeline.hpp"

namespace signature_slam {
namespace {

// The local map is rebuilt from its recent landmarks once it holds this many stale ones.
constexpr std::size_t kStaleLandmarks = 64;

bool finite_symmetric(const Eigen::Matrix<double, 6, 6>& C) {
  return C.allFinite() &&
         (C - C.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * std::max(1.0, C.cwiseAbs().maxCoeff());
}

}  // namespace

void Pipeline::start_search() {
  state_ = TrackingState::kRelocalizing;
  loss_watch_.reset();
  local_map_ = MapStore();
  recent_odometry_.clear();
  map_landmarks_ = map_.all();
}

void Pipeline::relocalize() {
  start_search();
}

void Pipeline::set_pose(const Eigen::Isometry3d& T_map_base,
                        const Eigen::Matrix<double, 6, 6>& covariance_map_axes) {
  if (!finite_symmetric(covariance_map_axes)) {
    throw std::invalid_argument("Pipeline::set_pose: covariance not finite and symmetric");
  }
  ekf_.reset_pose(T_map_base,
                  pose_error_covariance(ekf_.pose_model(), T_map_base, covariance_map_axes));
  state_ = TrackingState::kTracking;
  loss_watch_.reset();
  component_landmarks_.clear();  // the components were placed by the pose replaced
  T_map_odom_ = ekf_.T_map_base() * T_odom_base_.inverse();
}

// Tracking lost (loss_watch.hpp): the search starts again.
void Pipeline::watch_for_loss(FrameReport& report) {
  if (!loss_watch_.add(report.outcomes, report.decisions)) return;
  report.lost = true;
  start_search();
}

// The frame's mappable clusters join the local map (odometry frame); its recent landmarks are
// searched for in the map, and a transform found places the robot and starts the filter.
void Pipeline::search(FrameReport& report, const std::vector<ClusterSummary>& mapped,
                      const Eigen::Isometry3d& T_odom_camera) {
  local_decision_.process(mapped, report.stamp_ns);
  report.mapped.clear();  // nothing goes to the map
  record_drift(report.stamp_ns);
  report.searched = true;
  const double s = config_.pipeline.map_landmark_std;
  report.relocalization = relocalizer_.search(query(report.stamp_ns, T_odom_camera), map_landmarks_,
                                              s * s, T_odom_base_.translation());
  prune_local(report.stamp_ns);
  if (!report.relocalization.found) return;
  ekf_.reset_pose(report.relocalization.T_map_query * T_odom_base_,
                  report.relocalization.covariance);
  state_ = TrackingState::kTracking;
  loss_watch_.reset();
}

// This frame's odometry, with the noise of the increments summed since the search began.
void Pipeline::record_drift(StampNs stamp) {
  Drift drift{stamp, T_odom_base_, {}};
  if (!recent_odometry_.empty()) {
    const Drift& last = recent_odometry_.back();
    const Eigen::VectorXd q = ekf::odometry_noise(config_.ekf, ekf_.pose_model(),
                                                  last.T_odom_base.inverse() * T_odom_base_)
                                  .diagonal();
    drift.total = last.total;
    drift.total.add(q(0), q(q.size() - 1), T_odom_base_.translation());
  }
  recent_odometry_.push_back(drift);
}

// The local landmarks seen within the window (without odometry: in this frame), each with the
// noise of a measured cluster mean and the odometry's drift since it was last seen (the search
// takes the part of it after another landmark was seen as shared with that one).
std::vector<QueryLandmark> Pipeline::query(StampNs stamp,
                                           const Eigen::Isometry3d& T_odom_camera) const {
  const bool odometry = config_.pipeline.use_odometry;
  const auto window = static_cast<StampNs>(config_.relocalization.window_s * 1e9);
  const auto recent = [&](const Landmark& lm) {
    return odometry ? lm.last_seen >= stamp - window : lm.last_seen == stamp;
  };
  std::vector<QueryLandmark> out;
  std::vector<Landmark> all = local_map_.all();
  for (const Landmark& lm : all) {
    if (!recent(lm)) continue;
    const Eigen::Vector3d mean = lm.mean.cast<double>();
    const double depth = std::max(0.0, (T_odom_camera.inverse() * mean).z());
    const Eigen::Matrix3d C = ekf::measurement_noise(
        config_.ekf, lm.covariance.cast<double>(),
        static_cast<std::size_t>(std::max(1.0f, std::round(lm.weight))), depth);
    const auto then = std::find_if(recent_odometry_.begin(), recent_odometry_.end(),
                                   [&](const Drift& d) { return d.stamp == lm.last_seen; });
    OdometryDrift drift;
    if (then != recent_odometry_.end()) drift = recent_odometry_.back().total.since(then->total);
    out.push_back({lm, C, drift});
  }
  return out;
}

// Bounds the local map of a long search: the landmarks and odometry older than the window go.
void Pipeline::prune_local(StampNs stamp) {
  const auto oldest = stamp - static_cast<StampNs>(config_.relocalization.window_s * 1e9);
  recent_odometry_.erase(recent_odometry_.begin(),
                         std::find_if(recent_odometry_.begin(), recent_odometry_.end(),
                                      [&](const Drift& d) { return d.stamp >= oldest; }));
  const std::vector<Landmark> all = local_map_.all();
  const auto stale = static_cast<std::size_t>(std::count_if(
      all.begin(), all.end(), [&](const Landmark& lm) { return lm.last_seen < oldest; }));
  if (stale < kStaleLandmarks) return;
  local_map_ = MapStore();
  for (const Landmark& lm : all)
    if (lm.last_seen >= oldest) local_map_.add(lm);
}

}  // namespace signature_slam
