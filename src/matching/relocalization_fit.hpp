// The geometry of global relocalisation (relocalization.hpp): rigid transforms from point
// correspondences and their covariance.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <utility>
#include <vector>

#include "signature_slam/ekf/ekf.hpp"

namespace signature_slam::relocalization {

/// One correspondence: a query position, its map position and the covariance of their
/// difference in the map frame (m^2).
struct PointPair {
  Eigen::Vector3d query;
  Eigen::Vector3d map;
  Eigen::Matrix3d covariance;
};

/// The transform of the planar model (a rotation about z and a translation in x, y) that takes
/// the baseline q1 -> q2 onto m1 -> m2: the rotation of one direction onto the other and the
/// midpoints onto each other.
Eigen::Isometry3d planar_from_two(const Eigen::Vector3d& q1, const Eigen::Vector3d& q2,
                                  const Eigen::Vector3d& m1, const Eigen::Vector3d& m2);

/// The weighted least-squares transform of `pairs` (weight 1 / the mean variance of each):
/// planar, the closed-form rotation about z of the centred x, y coordinates; 6dof, Horn's
/// (Kabsch's) rotation from the SVD of the weighted cross-covariance. Needs 2 (planar) or 3
/// (6dof) pairs.
Eigen::Isometry3d fit(PoseModel model, const std::vector<PointPair>& pairs);

/// The covariance of the right-invariant pose error of T (planar (rho_x, rho_y, phi), 6dof
/// (rho, phi)) fitted to `pairs`: (sum J_i^T C_i^-1 J_i)^-1 with J_i the derivative of T q_i
/// with respect to the error (planar: its x, y rows with the x, y block of C_i). Nothing when the
/// information is singular (the pairs do not fix the pose, e.g. collinear in 6dof).
std::optional<Eigen::MatrixXd> fit_covariance(PoseModel model, const Eigen::Isometry3d& T,
                                              const std::vector<PointPair>& pairs);

/// The largest position std (m) at the point `p` (map frame) and the largest heading std (rad)
/// of the pose error covariance `P`: the position error there is rho + rotation_action(p) phi.
std::pair<double, double> pose_std(PoseModel model, const Eigen::Vector3d& p,
                                   const Eigen::MatrixXd& P);

}  // namespace signature_slam::relocalization
