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

}  // namespace signature_slam
