// Global relocalisation (docs/model.md section 11): where in a stored map is a set of landmarks
// seen from an unknown pose? The landmark signatures are the place descriptor.
//
//  1. Candidates. Each query landmark is compared with every map landmark by the divergences
//     that a rigid motion cannot change (signature_divergences: colour, angle, and the shape at
//     its best rotation; the search-radius gate of the decision layer does not apply). Pairs
//     passing the decision layer's thresholds are kept, the best `candidates_per_landmark` per
//     query landmark by score.
//  2. Hypotheses. Every two candidate pairs (planar) or three (6-DoF) whose query and map
//     landmarks lie at the same distances from each other (within `distance_tolerance`) give a
//     rigid transform T_map_query (closed form: the planar rotation of the baseline, or Horn's
//     least squares for three points).
//  3. Matches under a hypothesis. Each query landmark is moved into the map frame and matched
//     with the map landmarks within the decision layer's search radius by its full divergences
//     and gates (the decision layer's own test, greedy one-to-one by score). The transform is
//     refitted to its matches (weighted least squares) and the matches are made again.
//  4. Acceptance. The best hypothesis (most matches, then lowest summed score) is accepted only
//     if it explains at least `min_matches` query landmarks and `min_match_share` of them, and
//     no distinct hypothesis (one that moves some query landmark more than `distinct_distance`
//     away) explains more than (best - `ambiguity_margin`) of them: a symmetric layout is refused.
//  5. Pose and covariance. The accepted transform is refined by generalised least squares over
//     all its matches (Gauss-Newton on the EKF's right-invariant pose error, ekf_models.hpp):
//     the residuals T q_i - m_i have the joint covariance of the two positions' noise plus the
//     odometry drift the query landmarks share (a landmark seen 5 s ago and one seen 4 s ago
//     moved together over the last 4 s: that part does not average out). The covariance is the
//     inverse of J^T Sigma^-1 J. The pose is accepted only if it is that precise: at a
//     reference point of the query frame (the robot), position std <= max_position_std and
//     heading std <= max_heading_std. Matches crowded together fix the position but not the
//     heading; the search then waits for more.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "signature_slam/common/config.hpp"
#include "signature_slam/ekf/ekf.hpp"
#include "signature_slam/matching/decision.hpp"
#include "signature_slam/matching/landmark.hpp"

namespace signature_slam {

struct RelocalizationConfig {
  static constexpr const char* kSection = "relocalization";
  int min_matches = 3;              // landmarks, >= 3: matches a transform must explain
  double min_match_share = 0.5;     // fraction in (0, 1]: of the query landmarks it must explain
  int candidates_per_landmark = 5;  // landmarks, >= 1: map candidates kept per query landmark
  // m, > 0: pairwise distances of query and map landmarks may differ by this much (a partly seen
  // object's mean moves with the view by up to half its size).
  double distance_tolerance = 0.3;
  // matches, >= 1: how many more matches the best transform needs than any distinct one.
  int ambiguity_margin = 1;
  double distinct_distance = 0.5;  // m, > 0: transforms moving a query landmark this far apart
  // Precision a pose needs to be accepted (at the robot): a filter started further off gates the
  // matches that would correct it.
  double max_position_std = 0.05;  // m, > 0, largest std of the position
  double max_heading_std = 0.025;  // rad, > 0, largest std of the heading (about 1.4 degrees)
  // s, > 0: while relocalising, the landmarks seen this recently (placed by odometry) are the
  // query; older ones have drifted too far.
  double window_s = 10.0;
  // frames, >= 1: tracking is lost (and the search starts again) after this many frames in a row
  // whose associations all failed (gated by the filter, or landmarks near and none matched), two
  // landmarks or more among the failures (pipeline/loss_watch.hpp).
  int lost_after_frames = 5;

  template <class V>
  void visit(V&& v) {
    v("min_matches", min_matches, at_least(3));
    v("min_match_share", min_match_share, greater_than(0.0) && at_most(1.0));
    v("candidates_per_landmark", candidates_per_landmark, at_least(1));
    v("distance_tolerance", distance_tolerance, positive());
    v("ambiguity_margin", ambiguity_margin, at_least(1));
    v("distinct_distance", distinct_distance, positive());
    v("max_position_std", max_position_std, positive());
    v("max_heading_std", max_heading_std, positive());
    v("window_s", window_s, positive() && at_most(1e6));  // nanoseconds fit an int64
    v("lost_after_frames", lost_after_frames, at_least(1));
  }
};

/// The odometry's random walk over a run of its increments k (the EKF's noise model: translation
/// variance t_k per axis, rotation variance h_k per axis, at odometry position p_k, query frame).
/// It moves a landmark q placed by odometry before the run, relative to the robot after it, by
/// sum_k (translation_k + rotation_k acting on q - p_k), an error shared with every landmark
/// placed before the same increments.
struct OdometryDrift {
  double translation = 0.0;                                // m^2, sum t_k
  double rotation = 0.0;                                   // rad^2, sum h_k
  Eigen::Vector3d rotation_at = Eigen::Vector3d::Zero();   // m rad^2, sum h_k p_k
  Eigen::Matrix3d rotation_at2 = Eigen::Matrix3d::Zero();  // m^2 rad^2, sum h_k p_k p_k^T

  /// The sums over the increments after `earlier` (both summed from the same start).
  OdometryDrift since(const OdometryDrift& earlier) const;
  /// Adds one increment.
  void add(double translation_variance, double rotation_variance, const Eigen::Vector3d& at);
};

/// A landmark of the query set, in the query frame, with the uncertainty of its position.
struct QueryLandmark {
  Landmark landmark;  // signature, query frame
  // m^2, of landmark.mean as measured then (sensor noise, the visible part of the object).
  Eigen::Matrix3d position_covariance = Eigen::Matrix3d::Zero();
  // The odometry's drift since landmark.last_seen (none for a landmark of this frame or a map).
  OdometryDrift drift = {};
};

struct RelocalizationResult {
  bool found = false;
  Eigen::Isometry3d T_map_query = Eigen::Isometry3d::Identity();
  // Covariance of the right-invariant error of T_map_query (T = Exp(xi) T^), pose_dim x pose_dim:
  // planar (rho_x, rho_y, phi), 6dof (rho, phi), as EkfSlam keeps it.
  Eigen::MatrixXd covariance;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> matches;  // (query id, map id)
  std::size_t query = 0;                                         // query landmarks searched
  std::size_t candidates = 0;                                    // signature candidate pairs
  std::size_t hypotheses = 0;                                    // transforms evaluated
  std::size_t rival_matches = 0;  // matches of the best distinct rival hypothesis
  double position_std = 0.0;      // m, largest position std at the reference point
  double heading_std = 0.0;       // rad, largest heading std
  std::string message;  // what was found, or why nothing was (empty map, too few matches, ...)
};

class Relocalizer {
 public:
  /// A plain config is checked here (ConfigError naming the field).
  Relocalizer(const Validated<RelocalizationConfig>& config,
              const Validated<DecisionConfig>& decision, PoseModel model);

  /// Searches `map` (landmarks in the map frame, each position with covariance
  /// `map_position_variance` I, m^2) for the transform that places `query`. The precision is
  /// judged at `reference` (query frame, m; the robot's position), by default the centroid of
  /// the matched query landmarks.
  RelocalizationResult search(const std::vector<QueryLandmark>& query,
                              const std::vector<Landmark>& map, double map_position_variance,
                              const std::optional<Eigen::Vector3d>& reference = {}) const;

  const RelocalizationConfig& config() const { return config_; }

 private:
  RelocalizationConfig config_;
  DecisionConfig decision_;
  PoseModel model_;
};

}  // namespace signature_slam
