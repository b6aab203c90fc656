// Measurement model of the EKF: a landmark's position in the base frame, its inverse (landmark
// initialisation) and the measurement noise (docs/model.md section 7).
#include <cmath>

#include "ekf/error.hpp"
#include "signature_slam/ekf/ekf_models.hpp"

namespace signature_slam::ekf {

Eigen::Vector3d observe(const Eigen::Isometry3d& T_map_base, const Eigen::Vector3d& m_map) {
  return T_map_base.linear().transpose() * (m_map - T_map_base.translation());
}

ObservationJacobians observation_jacobians(PoseModel model, const Eigen::Isometry3d& T_map_base) {
  // m - p = Exp(phi) (m^ - p^) + J_l(phi) (rho_m - rho_p) and R^T = R^^T Exp(-phi), so
  // z = z^ + R^^T (rho_m - rho_p) to first order: phi drops out, and so does every position.
  const Eigen::Matrix3d Rt = T_map_base.linear().transpose();
  ObservationJacobians J;
  J.H_landmark = Rt;
  J.H_pose = Eigen::MatrixXd::Zero(3, pose_dim(model));
  J.H_pose.leftCols(translation_dim(model)) = -Rt * translation_embedding(model);
  return J;
}

Eigen::Vector3d inverse_observe(const Eigen::Isometry3d& T_map_base,
                                const Eigen::Vector3d& z_base) {
  return T_map_base * z_base;
}

InverseJacobians inverse_jacobians(PoseModel model, const Eigen::Isometry3d& T_map_base) {
  // m = p + R z = Exp(phi) (p^ + R^ z^) + J_l(phi) rho_p + Exp(phi) R^ dz, so
  // rho_m = rho_p + R^ dz to first order.
  InverseJacobians J;
  J.G_z = T_map_base.linear();
  J.G_pose = Eigen::MatrixXd::Zero(3, pose_dim(model));
  J.G_pose.leftCols(translation_dim(model)) = translation_embedding(model);
  return J;
}

double sensor_noise_std(const EkfConfig& cfg, double depth) {
  return cfg.meas_floor + cfg.meas_depth_coeff * depth * depth;
}

Eigen::Matrix3d measurement_noise(const EkfConfig& cfg, const Eigen::Matrix3d& spread,
                                  std::size_t n_points, double depth) {
  const double s = sensor_noise_std(cfg, depth);
  return (cfg.meas_view_share + 1.0 / static_cast<double>(n_points)) * spread +
         s * s * Eigen::Matrix3d::Identity();
}

}  // namespace signature_slam::ekf
