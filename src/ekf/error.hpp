// The EKF's invariant error split into its translation and rotation parts, both embedded in 3-D
// (ekf_models.hpp): planar (rho_x, rho_y, phi) is rho = (rho_x, rho_y, 0) and phi = (0, 0, phi).
#pragma once

#include <Eigen/Core>

#include "signature_slam/ekf/ekf.hpp"

namespace signature_slam::ekf {

/// Entries of the translation part of the pose error: 2 (planar) or 3 (6dof).
inline Eigen::Index translation_dim(PoseModel model) {
  return model == PoseModel::kPlanar ? 2 : 3;
}

/// E_rho, 3 x translation_dim: the translation error in 3-D is E_rho times its entries.
inline Eigen::MatrixXd translation_embedding(PoseModel model) {
  return Eigen::MatrixXd::Identity(3, translation_dim(model));
}

/// E_phi, 3 x rotation_dim: the rotation error in 3-D is E_phi times its entries.
inline Eigen::MatrixXd rotation_embedding(PoseModel model) {
  if (model == PoseModel::kSixDof) return Eigen::Matrix3d::Identity();
  return Eigen::Vector3d::UnitZ();
}

inline Eigen::Vector3d translation_part(PoseModel model, const Eigen::VectorXd& delta) {
  return translation_embedding(model) * delta.head(translation_dim(model));
}

inline Eigen::Vector3d rotation_part(PoseModel model, const Eigen::VectorXd& delta) {
  const Eigen::Index t = translation_dim(model);
  return rotation_embedding(model) * delta.segment(t, delta.size() - t);
}

}  // namespace signature_slam::ekf
