// Measurement model of the EKF: a landmark's position in the base frame, its inverse (landmark
// initialisation) and the measurement noise (MODEL.md section 7; thesis 5.3).
#include <cmath>

#include "signature_slam/ekf_models.hpp"
#include "so3.hpp"

namespace signature_slam::ekf {
namespace {

// d Rz(yaw) / d yaw for Rz = [[c, -s, 0], [s, c, 0], [0, 0, 1]].
Eigen::Matrix3d yaw_derivative(const Eigen::Matrix3d& R) {
  const double cs = R(0, 0);
  const double sn = R(1, 0);
  Eigen::Matrix3d D = Eigen::Matrix3d::Zero();
  D << -sn, -cs, 0.0, cs, -sn, 0.0, 0.0, 0.0, 0.0;
  return D;
}

}  // namespace

Eigen::Vector3d observe(const Eigen::Isometry3d& T_map_base, const Eigen::Vector3d& m_map) {
  return T_map_base.linear().transpose() * (m_map - T_map_base.translation());
}

ObservationJacobians observation_jacobians(PoseModel model, const Eigen::Isometry3d& T_map_base,
                                           const Eigen::Vector3d& m_map) {
  const Eigen::Matrix3d Rt = T_map_base.linear().transpose();
  const Eigen::Vector3d d = m_map - T_map_base.translation();
  ObservationJacobians J;
  J.H_landmark = Rt;
  if (model == PoseModel::kPlanar) {
    // z = Rz^T (m - (x, y, 0)): dz/dx = -Rz^T e1, dz/dy = -Rz^T e2, dz/dyaw = (dRz/dyaw)^T d.
    J.H_pose.resize(3, 3);
    J.H_pose.col(0) = -Rt.col(0);
    J.H_pose.col(1) = -Rt.col(1);
    J.H_pose.col(2) = yaw_derivative(T_map_base.linear()).transpose() * d;
    return J;
  }
  // z = Exp(-dtheta) R^T (m - p - dp) = z0 + [z0]x dtheta - R^T dp to first order.
  J.H_pose.resize(3, 6);
  J.H_pose.leftCols<3>() = -Rt;
  J.H_pose.rightCols<3>() = skew(Rt * d);
  return J;
}

Eigen::Vector3d inverse_observe(const Eigen::Isometry3d& T_map_base,
                                const Eigen::Vector3d& z_base) {
  return T_map_base * z_base;
}

InverseJacobians inverse_jacobians(PoseModel model, const Eigen::Isometry3d& T_map_base,
                                   const Eigen::Vector3d& z_base) {
  const Eigen::Matrix3d R = T_map_base.linear();
  InverseJacobians J;
  J.G_z = R;
  if (model == PoseModel::kPlanar) {
    // m = (x, y, 0) + Rz z: dm/dx = e1, dm/dy = e2, dm/dyaw = (dRz/dyaw) z.
    J.G_pose = Eigen::MatrixXd::Zero(3, 3);
    J.G_pose(0, 0) = 1.0;
    J.G_pose(1, 1) = 1.0;
    J.G_pose.col(2) = yaw_derivative(R) * z_base;
    return J;
  }
  // m = p + dp + R Exp(dtheta) z = m0 + dp - R [z]x dtheta to first order.
  J.G_pose.resize(3, 6);
  J.G_pose.leftCols<3>() = Eigen::Matrix3d::Identity();
  J.G_pose.rightCols<3>() = -R * skew(z_base);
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
