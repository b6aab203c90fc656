// EKF-SLAM over matched environment signatures (docs/model.md section 7).
//
// State: the robot pose T_map_base and the 3-D positions of the active landmarks in the map
// frame, with their full joint covariance. Two pose models: "planar" (x, y, yaw; a wheeled base
// on the z = 0 plane, the thesis's Turtlebot) and "6dof" (position + rotation). The covariance is
// that of the right-invariant error (ekf_models.hpp; Barrau & Bonnabel 2015), which keeps the
// filter consistent where the plain EKF grows overconfident; pose_covariance() and
// landmark_covariance() give it in physical coordinates.
//
// Bounded cost: at most `max_active_landmarks` landmarks are in the state; a landmark unseen for
// `eviction_age_s` leaves it, keeping its last estimate and physical marginal covariance, and
// re-enters with them, under the same id and physically uncorrelated with the state, when it is
// observed again: the measurement then corrects the pose (a loop closed after a long absence). A
// landmark of an earlier session enters the same way from the estimate given to
// add_known_landmark. Per-frame cost depends on the active landmarks only.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "signature_slam/common/config.hpp"
#include "signature_slam/common/types.hpp"

namespace signature_slam {

enum class PoseModel { kPlanar, kSixDof };

struct EkfConfig {
  static constexpr const char* kSection = "ekf";
  std::string pose_model = "planar";   // name, "planar" (x, y, yaw) or "6dof"
  double odom_trans_floor = 0.002;     // m, translation noise std of any odometry increment
  double odom_trans_per_m = 0.05;      // m/m, translation noise std per metre travelled
  double odom_trans_per_rad = 0.01;    // m/rad, translation noise std per radian turned
  double odom_rot_floor = 0.002;       // rad, rotation noise std of any odometry increment
  double odom_rot_per_rad = 0.05;      // rad/rad, rotation noise std per radian turned
  double odom_rot_per_m = 0.02;        // rad/m, rotation noise std per metre travelled
  double meas_floor = 0.01;            // m, sensor noise std of a landmark position at depth 0
  double meas_depth_coeff = 1.425e-3;  // 1/m, std growth with depth^2 (Kinect: 1.425e-3 z^2)
  // A cluster's mean is that of the object's visible part, which moves with the viewpoint by up
  // to the object's extent: this share of the cluster's spread is added to the noise.
  double meas_view_share = 0.25;   // dimensionless, >= 0, weight of the spread in the noise
  double gate_chi2 = 11.345;       // dimensionless, Mahalanobis^2 gate (chi2, 3 dof, 99 %)
  int max_active_landmarks = 500;  // landmarks, cap on the landmarks in the state
  double eviction_age_s = 60.0;    // s, a landmark unseen this long leaves the state

  PoseModel model() const { return pose_model == "6dof" ? PoseModel::kSixDof : PoseModel::kPlanar; }

  template <class V>
  void visit(V&& v) {
    v("pose_model", pose_model, one_of({"planar", "6dof"}));
    v("odom_trans_floor", odom_trans_floor, positive());
    v("odom_trans_per_m", odom_trans_per_m, non_negative());
    v("odom_trans_per_rad", odom_trans_per_rad, non_negative());
    v("odom_rot_floor", odom_rot_floor, positive());
    v("odom_rot_per_rad", odom_rot_per_rad, non_negative());
    v("odom_rot_per_m", odom_rot_per_m, non_negative());
    v("meas_floor", meas_floor, positive());
    v("meas_depth_coeff", meas_depth_coeff, non_negative());
    v("meas_view_share", meas_view_share, non_negative());
    v("gate_chi2", gate_chi2, positive());
    v("max_active_landmarks", max_active_landmarks, at_least(1));
    v("eviction_age_s", eviction_age_s, positive());
  }
};

/// The frame a landmark measurement is expressed in.
enum class MeasurementFrame { kBase, kCamera };

/// One matched (or new) cluster of a frame: its mean and spread as seen from the robot.
struct LandmarkMeasurement {
  std::uint64_t landmark_id = 0;                         // id of the landmark (decision layer)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();    // m, cluster mean in `frame`
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // m^2, cluster spread E[Sigma] in `frame`
  std::size_t n_points = 0;                              // points in the cluster (>= 1)
  MeasurementFrame frame = MeasurementFrame::kCamera;    // frame of position and covariance
};

enum class MeasurementStatus {
  kAccepted,         // EKF update applied
  kAdded,            // new landmark entered the state (inverse measurement model)
  kReinserted,       // a dormant landmark re-entered with its estimate and updated the filter
  kGated,            // Mahalanobis distance above ekf/gate_chi2: association rejected
  kInvalid,          // NaN/inf position or covariance, or no points: rejected
  kUnknownLandmark,  // update for an id that was never in the state: rejected
  kDuplicate,        // add for an id already in the state, or twice in one frame: rejected
  kStateFull,        // no room: every active landmark was seen this frame: rejected
};

struct MeasurementOutcome {
  std::uint64_t landmark_id = 0;
  MeasurementStatus status = MeasurementStatus::kInvalid;
  double mahalanobis2 = 0.0;  // dimensionless, innovation nu^T S^-1 nu (updates only)
};

struct EkfFrameResult {
  std::vector<MeasurementOutcome> outcomes;  // one per measurement, in input order
  std::vector<std::uint64_t> evicted;        // landmarks that left the state in this call
};

/// Running totals since construction.
struct EkfCounters {
  std::size_t predictions = 0;
  std::size_t accepted = 0;
  std::size_t added = 0;
  std::size_t reinserted = 0;
  std::size_t gated = 0;
  std::size_t invalid = 0;
  std::size_t unknown = 0;
  std::size_t duplicate = 0;
  std::size_t state_full = 0;
  std::size_t evicted = 0;
};

class EkfSlam {
 public:
  /// Checks a plain `config` (ConfigError) and `T_base_camera` (std::invalid_argument). The robot
  /// starts at the map origin with zero pose covariance (the map frame is the start pose).
  explicit EkfSlam(Validated<EkfConfig> config,
                   const Eigen::Isometry3d& T_base_camera = Eigen::Isometry3d::Identity());

  /// Prediction with the odometry increment T_prev_curr (base frame of the previous frame to the
  /// current one). The planar model uses its x, y and yaw. Throws std::invalid_argument, state
  /// unchanged, for a non-finite or non-rigid increment or a stamp before the last one.
  void predict(const Eigen::Isometry3d& T_prev_curr, StampNs stamp);

  /// Sequential EKF updates (Joseph form) with the matched landmarks of one frame. A dormant id
  /// (evicted, or given to add_known_landmark) re-enters the state with its stored estimate,
  /// physically uncorrelated with the rest, and is then updated (kReinserted, or kGated leaving
  /// it in the state); an id never seen is rejected. Landmarks unseen for ekf/eviction_age_s
  /// leave the state afterwards. Throws std::invalid_argument, state
  /// unchanged, for a stamp before the last one.
  EkfFrameResult update(StampNs stamp, const std::vector<LandmarkMeasurement>& matched);

  /// New landmarks enter the state through the inverse measurement model. When the state is
  /// full the least recently seen landmark not seen at `stamp` is evicted to make room.
  EkfFrameResult add_landmarks(StampNs stamp, const std::vector<LandmarkMeasurement>& fresh);

  /// Makes `id` dormant with the estimate `position` (m, map frame) and its covariance (m^2): a
  /// landmark of an earlier session, which re-enters at its first match. Throws
  /// std::invalid_argument, state unchanged, for an id in the state or already dormant, or a
  /// non-finite position or covariance that is not symmetric positive definite.
  void add_known_landmark(std::uint64_t id, const Eigen::Vector3d& position,
                          const Eigen::Matrix3d& covariance);
  /// Moves the robot to `T_map_base` with `covariance` (pose_dim x pose_dim, symmetric positive
  /// semi-definite) as the covariance of its pose error, in the coordinates of
  /// error_covariance(): a relocalisation, or a pose given by the user. Every landmark in the
  /// state first becomes dormant with its estimate and physical marginal covariance, and
  /// re-enters, physically uncorrelated with the new pose, at its next match. The planar model
  /// keeps the x, y and yaw of `T_map_base`. Throws std::invalid_argument, nothing changed, for a
  /// non-rigid transform or a covariance of the wrong size, not finite, not symmetric or not PSD.
  void reset_pose(const Eigen::Isometry3d& T_map_base, const Eigen::MatrixXd& covariance);
  /// Whether `id` is in the state or dormant.
  bool knows_landmark(std::uint64_t id) const {
    return slots_.count(id) > 0 || dormant_.count(id) > 0;
  }

  /// The camera's pose on the base for the measurements that follow (a camera on a pan-tilt
  /// unit, or extrinsics re-calibrated). Throws std::invalid_argument, nothing changed, for a
  /// non-finite or non-rigid transform.
  void set_T_base_camera(const Eigen::Isometry3d& T_base_camera);

  PoseModel pose_model() const { return model_; }
  const Eigen::Isometry3d& T_map_base() const { return T_map_base_; }
  const Eigen::Isometry3d& T_base_camera() const { return T_base_camera_; }
  /// Covariance of the pose in physical coordinates: planar (x, y, yaw); 6dof (dp in the map
  /// frame, dtheta in the base frame with R = R_estimate Exp(dtheta)).
  Eigen::MatrixXd pose_covariance() const;
  /// The joint covariance of the invariant error (ekf_models.hpp), pose first, then the
  /// landmarks in landmark_ids() order.
  Eigen::MatrixXd error_covariance() const;
  Eigen::Index state_dimension() const { return dim_; }
  std::vector<std::uint64_t> landmark_ids() const { return slot_ids_; }
  bool has_landmark(std::uint64_t id) const { return slots_.count(id) > 0; }
  /// A landmark's position (m, map frame) and the marginal covariance of that position (m^2); for
  /// a dormant one, the estimate it left the state with (or was given). Throw std::out_of_range
  /// for an id the filter does not know.
  Eigen::Vector3d landmark_position(std::uint64_t id) const;
  Eigen::Matrix3d landmark_covariance(std::uint64_t id) const;
  const EkfCounters& counters() const { return counters_; }

  /// The covariance (m^2, map frame) of the offset between measurement `m`'s position placed in
  /// the map by the current pose and its landmark's position: the innovation covariance of the
  /// update `m` would make (pose and landmark uncertainty with their correlation, plus the
  /// measurement noise), rotated from the base into the map frame. A dormant landmark counts as
  /// physically uncorrelated with the state, as at its re-entry. nullopt for an id the filter
  /// does not know or a measurement it would refuse.
  std::optional<Eigen::Matrix3d> association_covariance(const LandmarkMeasurement& m) const;
  /// The same for a landmark at `position` (m, map frame) with physical covariance `covariance`
  /// (m^2), uncorrelated with the state (a landmark of an earlier session the filter does not
  /// know yet); `m.landmark_id` is not looked at.
  std::optional<Eigen::Matrix3d> association_covariance(const LandmarkMeasurement& m,
                                                        const Eigen::Vector3d& position,
                                                        const Eigen::Matrix3d& covariance) const;

 private:
  struct Prepared {
    Eigen::Vector3d z;  // m, base frame
    Eigen::Matrix3d R;  // m^2, base frame
  };
  std::optional<Prepared> prepare(const LandmarkMeasurement& m) const;
  // S of measurement m in the map frame, from the pose block of P, the landmark-pose block and
  // the landmark's own block.
  std::optional<Eigen::Matrix3d> innovation_in_map(const LandmarkMeasurement& m,
                                                   const Eigen::MatrixXd& P_pose,
                                                   const Eigen::MatrixXd& P_m_pose,
                                                   const Eigen::Matrix3d& P_mm) const;
  void check_stamp(StampNs stamp, const char* what) const;
  MeasurementOutcome update_one(const LandmarkMeasurement& m, StampNs stamp);
  void correct(const Eigen::MatrixXd& M, const Eigen::Matrix3d& S, const Eigen::MatrixXd& K,
               const Eigen::Vector3d& nu);
  std::optional<std::size_t> least_recently_seen_before(StampNs stamp) const;
  Eigen::Matrix3d physical_covariance(std::size_t slot) const;
  struct Estimate {
    Eigen::Vector3d position;    // m, map frame
    Eigen::Matrix3d covariance;  // m^2, marginal
  };
  MeasurementOutcome insert(const LandmarkMeasurement& m, StampNs stamp, MeasurementStatus ok,
                            EkfFrameResult& result);
  MeasurementOutcome reenter(const LandmarkMeasurement& m, StampNs stamp, EkfFrameResult& result);
  bool make_room(StampNs stamp, EkfFrameResult& result);
  void insert_estimate(std::uint64_t id, const Estimate& e, StampNs stamp);
  /// The stored estimate of dormant `id`; throws std::out_of_range for an id not dormant.
  const Estimate& dormant(std::uint64_t id) const;
  void insert_prepared(std::uint64_t id, const Prepared& p, StampNs stamp);
  void evict_slot(std::size_t slot, EkfFrameResult& result);
  void evict_stale(StampNs stamp, EkfFrameResult& result);
  void reserve(Eigen::Index dim);
  Eigen::MatrixXd sym_cols(Eigen::Index c0, Eigen::Index w) const;
  void set_sym_cols(Eigen::Index c0, const Eigen::MatrixXd& cols);
  void count(MeasurementStatus status);

  EkfConfig config_;
  PoseModel model_;
  Eigen::Index pose_dim_;
  Eigen::Index rotation_row_;  // first row of the rotation error phi in the state
  Eigen::Isometry3d T_base_camera_;
  Eigen::Isometry3d T_map_base_ = Eigen::Isometry3d::Identity();
  // Lower triangle of the joint covariance, in the top-left dim_ x dim_ corner (capacity grows).
  Eigen::MatrixXd P_;
  Eigen::Index dim_;
  std::vector<Eigen::Vector3d> positions_;  // m, map frame, per slot
  std::vector<std::uint64_t> slot_ids_;     // landmark id per slot
  std::vector<StampNs> last_seen_;          // ns, per slot
  std::unordered_map<std::uint64_t, std::size_t> slots_;
  std::unordered_map<std::uint64_t, Estimate> dormant_;  // evicted or of an earlier session
  std::optional<StampNs> last_stamp_;
  EkfCounters counters_;
};

}  // namespace signature_slam
