// EkfSlam::association_covariance: how far a cluster may lie from its landmark before the filter
// finds the pair implausible (docs/model.md section 6, step 2). It is the innovation covariance of
// the update the pair would make, S = H P H^T + R, rotated into the map frame.
#include "signature_slam/ekf/ekf.hpp"
#include "signature_slam/ekf/ekf_models.hpp"

namespace signature_slam {

std::optional<Eigen::Matrix3d> EkfSlam::association_covariance(const LandmarkMeasurement& m) const {
  const auto slot = slots_.find(m.landmark_id);
  if (slot != slots_.end()) {
    const Eigen::Index c = pose_dim_ + 3 * static_cast<Eigen::Index>(slot->second);
    const Eigen::Matrix3d P_mm = P_.block<3, 3>(c, c).selfadjointView<Eigen::Lower>();
    const Eigen::MatrixXd P_pose =
        P_.topLeftCorner(pose_dim_, pose_dim_).selfadjointView<Eigen::Lower>();
    return innovation_in_map(m, P_pose, P_.block(c, 0, 3, pose_dim_), P_mm);
  }
  const auto dormant = dormant_.find(m.landmark_id);
  if (dormant == dormant_.end()) return std::nullopt;
  return association_covariance(m, dormant->second.position, dormant->second.covariance);
}

std::optional<Eigen::Matrix3d> EkfSlam::association_covariance(
    const LandmarkMeasurement& m, const Eigen::Vector3d& position,
    const Eigen::Matrix3d& covariance) const {
  // As at a re-entry (insert_estimate): the physical error is uncorrelated with the state, so the
  // invariant error rho_m = dm - A phi has Cov(rho_m, x) = -A Cov(phi, x).
  const Eigen::Index r = pose_dim_ - rotation_row_;
  const Eigen::MatrixXd A = ekf::rotation_action(model_, position);
  const Eigen::MatrixXd P_pose =
      P_.topLeftCorner(pose_dim_, pose_dim_).selfadjointView<Eigen::Lower>();
  const Eigen::MatrixXd P_m_pose = -A * P_pose.middleRows(rotation_row_, r);
  const Eigen::Matrix3d P_mm =
      covariance + A * P_pose.block(rotation_row_, rotation_row_, r, r) * A.transpose();
  return innovation_in_map(m, P_pose, P_m_pose, P_mm);
}

std::optional<Eigen::Matrix3d> EkfSlam::innovation_in_map(const LandmarkMeasurement& m,
                                                          const Eigen::MatrixXd& P_pose,
                                                          const Eigen::MatrixXd& P_m_pose,
                                                          const Eigen::Matrix3d& P_mm) const {
  const std::optional<Prepared> prep = prepare(m);
  if (!prep) return std::nullopt;
  // H = [H_pose, H_landmark] on the pose and the landmark (update_one); the rest of H is zero.
  const ekf::ObservationJacobians H = ekf::observation_jacobians(model_, T_map_base_);
  const Eigen::Matrix3d cross = H.H_landmark * P_m_pose * H.H_pose.transpose();
  const Eigen::Matrix3d S = H.H_pose * P_pose * H.H_pose.transpose() + cross + cross.transpose() +
                            H.H_landmark * P_mm * H.H_landmark.transpose() + prep->R;
  const Eigen::Matrix3d R_map_base = T_map_base_.linear();
  const Eigen::Matrix3d S_map = R_map_base * S * R_map_base.transpose();
  return (0.5 * (S_map + S_map.transpose())).eval();
}

}  // namespace signature_slam
