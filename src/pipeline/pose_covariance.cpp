#include "signature_slam/ekf/ekf_models.hpp"
#include "signature_slam/pipeline/pipeline.hpp"

namespace signature_slam {

Eigen::Matrix<double, 6, 6> pose_covariance_map_axes(const EkfSlam& ekf) {
  const Eigen::MatrixXd P = ekf.pose_covariance();
  Eigen::Matrix<double, 6, 6> out = Eigen::Matrix<double, 6, 6>::Zero();
  if (ekf.pose_model() == PoseModel::kPlanar) {
    const int index[3] = {0, 1, 5};  // x, y, yaw
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) out(index[r], index[c]) = P(r, c);
    return out;
  }
  // [dp; R dtheta] = J [dp; dtheta] with J = diag(I, R).
  Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Identity();
  J.bottomRightCorner<3, 3>() = ekf.T_map_base().linear();
  return J * P.topLeftCorner<6, 6>() * J.transpose();
}

Eigen::MatrixXd pose_error_covariance(PoseModel model, const Eigen::Isometry3d& T_map_base,
                                      const Eigen::Matrix<double, 6, 6>& map_axes) {
  Eigen::MatrixXd physical;  // EkfSlam::pose_covariance's coordinates
  if (model == PoseModel::kPlanar) {
    const int index[3] = {0, 1, 5};  // x, y, yaw
    physical.resize(3, 3);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) physical(r, c) = map_axes(index[r], index[c]);
  } else {
    // [dp; dtheta] = diag(I, R^T) [dp; R dtheta].
    Eigen::Matrix<double, 6, 6> D = Eigen::Matrix<double, 6, 6>::Identity();
    D.bottomRightCorner<3, 3>() = T_map_base.linear().transpose();
    physical = D * map_axes * D.transpose();
  }
  const Eigen::MatrixXd J_inv = ekf::physical_pose_jacobian(model, T_map_base).inverse();
  const Eigen::MatrixXd P = J_inv * physical * J_inv.transpose();
  return 0.5 * (P + P.transpose());
}

}  // namespace signature_slam
