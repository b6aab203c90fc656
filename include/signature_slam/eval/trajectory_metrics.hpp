// Trajectory accuracy: stamp association, least-squares alignment (Umeyama 1991), absolute
// trajectory error (ATE) and relative pose error (RPE), with the definitions of the evo tool
// (github.com/MichaelGrupp/evo, `evo_ape`, `evo_rpe`, version 1.38.1) so that its figures are
// reproduced: the same pairs, the same alignment, the same statistics.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "signature_slam/common/config.hpp"
#include "signature_slam/io/trajectory_io.hpp"

namespace signature_slam {

/// The trajectories cannot be evaluated: no associated pairs, too few pairs for an alignment,
/// degenerate geometry, unsorted stamps or an RPE step that yields no pose pairs.
class TrajectoryEvaluationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Alignment { kNone, kSe3, kSim3 };
enum class DeltaUnit { kFrames, kMetres, kSeconds };

/// "none", "se3", "sim3" and back; parsing an unknown name throws std::invalid_argument.
const char* alignment_name(Alignment alignment);
Alignment parse_alignment(const std::string& name);
/// "frames", "m", "s" and back; parsing an unknown name throws std::invalid_argument.
const char* delta_unit_name(DeltaUnit unit);
DeltaUnit parse_delta_unit(const std::string& name);

/// How `evaluate_trajectory` pairs, aligns and steps (defaults as `evo_ape -a` / `evo_rpe`).
struct EvaluationOptions {
  static constexpr const char* kSection = "evaluation";
  double max_diff_s = 0.01;               // s, largest stamp difference of a pair (--t_max_diff)
  Alignment alignment = Alignment::kSe3;  // -, estimate onto reference before both errors
  double delta = 1.0;                     // frames, m or s (delta_unit), RPE step (--delta)
  DeltaUnit delta_unit = DeltaUnit::kFrames;  // -, unit of delta (--delta_unit f|m; s is ours)

  template <class V>
  void visit(V&& v) {
    v("max_diff_s", max_diff_s, non_negative());
    v("alignment", alignment);
    v("delta", delta, positive());
    v("delta_unit", delta_unit);
  }
  void validate_relations(const RelationCheck& check) const {
    check(delta_unit != DeltaUnit::kFrames || (delta == std::floor(delta) && delta < 1e9), "delta",
          delta, "a whole number of frames below 1e9");
  }
};

/// Associated poses: reference[k] and estimate[k] are pair k (equal lengths).
struct PosePairs {
  Trajectory reference;
  Trajectory estimate;
};

/// Pairs each pose of the trajectory with fewer poses (the estimate when both are equally
/// long) with the pose of the other whose stamp is nearest, if at most `max_diff_s` away; as
/// evo's `associate_trajectories` (nearest_time) and its `matching_time_indices`, including its
/// double-precision seconds and its tie rule (the earlier stamp wins), so a pose of the longer
/// trajectory may serve two pairs. Pairs come in stamp order. Throws TrajectoryEvaluationError
/// for an empty trajectory, unsorted stamps or when no pair is found; std::invalid_argument for
/// a bad max_diff_s.
PosePairs associate(const Trajectory& reference, const Trajectory& estimate, double max_diff_s);

/// x -> scale * rotation * x + translation.
struct Similarity {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double scale = 1.0;  // -, 1 unless aligned with scale

  Eigen::Vector3d apply(const Eigen::Vector3d& x) const;
  /// The pose moved as a whole: rotation * R, apply(t) (evo's scale() then transform()).
  Eigen::Isometry3d apply(const Eigen::Isometry3d& pose) const;
};

/// The least-squares `to[i] ~ s R from[i] + t` (Umeyama 1991, eqs. 34-43; scale fixed at 1
/// unless `with_scale`). Throws TrajectoryEvaluationError for different sizes, fewer than 3
/// points, or points on one line or one point (the second singular value of the cross
/// covariance below 1e-12 of the first), where the rotation is not determined.
Similarity umeyama_alignment(const std::vector<Eigen::Vector3d>& from,
                             const std::vector<Eigen::Vector3d>& to, bool with_scale);

/// Statistics of a set of errors, as evo's (median of an even count: mean of the middle two;
/// std: population standard deviation).
struct ErrorStats {
  std::size_t count = 0;  // -, number of errors
  double rmse = 0.0;      // error unit (m here), sqrt(mean(e^2))
  double mean = 0.0;      // error unit
  double median = 0.0;    // error unit
  double std = 0.0;       // error unit, sqrt(mean((e - mean)^2))
  double min = 0.0;       // error unit
  double max = 0.0;       // error unit
};

/// Throws std::invalid_argument for no errors.
ErrorStats error_stats(std::vector<double> errors);

/// ATE: |t_est_k - t_ref_k| per pair (evo_ape, pose relation trans_part), on aligned pairs.
std::vector<double> ate_errors(const PosePairs& pairs);

/// The index pairs (i, j) of the RPE, chosen on the estimate's poses as evo_rpe does without
/// --all_pairs: consecutive, non-overlapping steps. Frames: i, j = 0, delta, 2 delta, ...
/// Metres: the next index where the path travelled since the last one (summed distances between
/// consecutive positions) reaches delta. Seconds (not in evo): the next index whose stamp is at
/// least delta after the last one's. Throws ConfigError for a bad delta (the rules of
/// EvaluationOptions) and TrajectoryEvaluationError when there is no pair.
std::vector<std::pair<std::size_t, std::size_t>> rpe_index_pairs(const Trajectory& estimate,
                                                                 double delta, DeltaUnit unit);

/// RPE: for each (i, j), E = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j) with Q the reference and P the
/// estimate, and the error |translation(E)| (evo_rpe, pose relation trans_part).
std::vector<double> rpe_errors(const PosePairs& pairs,
                               const std::vector<std::pair<std::size_t, std::size_t>>& steps);

struct TrajectoryEvaluation {
  PosePairs aligned;        // the associated pairs, estimate moved by `alignment`
  Similarity alignment;     // estimate -> reference frame (identity for Alignment::kNone)
  std::vector<double> ate;  // m, per pair
  ErrorStats ate_stats;     // m
  std::vector<double> rpe;  // m, per RPE step
  ErrorStats rpe_stats;     // m
};

/// Associates, aligns the estimate (on all pairs; none, SE(3) or Sim(3)), then both errors on
/// the aligned pairs. An SE(3) alignment leaves the RPE unchanged; a Sim(3) one scales it, as
/// `evo_rpe -as`. Throws ConfigError for bad options, TrajectoryEvaluationError otherwise.
TrajectoryEvaluation evaluate_trajectory(const Trajectory& reference, const Trajectory& estimate,
                                         const Validated<EvaluationOptions>& options);

}  // namespace signature_slam
