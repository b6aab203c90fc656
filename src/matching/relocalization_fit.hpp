// The geometry of global relocalisation (relocalization.hpp): rigid transforms from point
// correspondences and their covariance.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <utility>
#include <vector>

#include "signature_slam/ekf/ekf.hpp"
#include "signature_slam/matching/relocalization.hpp"

namespace signature_slam::relocalization {

/// One correspondence: a query position, its map position, the covariance of their difference
/// in the map frame (m^2, the drift of the query landmark included) and the odometry's drift
/// since the query landmark was seen (query frame), which it shares with earlier ones.
struct PointPair {
  Eigen::Vector3d query;
  Eigen::Vector3d map;
  Eigen::Matrix3d covariance;
  OdometryDrift drift = {};
  StampNs seen = 0;  // ns, when the query landmark was last seen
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

/// The covariance (query frame, m^2) of the displacements that the odometry drift `shared`
/// gives the query positions a and b: translation I + sum_k h_k A(a - p_k) A(b - p_k)^T, with A
/// the action of a rotation error on a point (ekf::rotation_action). With a == b and the
/// landmark's own drift, its own block.
Eigen::Matrix3d drift_covariance(PoseModel model, const OdometryDrift& shared,
                                 const Eigen::Vector3d& a, const Eigen::Vector3d& b);

/// A transform and the covariance of its right-invariant pose error (planar (rho_x, rho_y, phi),
/// 6dof (rho, phi)).
struct PoseFit {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Eigen::MatrixXd covariance;
};

/// The generalised least-squares transform of `pairs` from T0: Gauss-Newton on the pose error
/// with the residuals' joint covariance Sigma (each pair's own covariance on the diagonal, the
/// drift two query landmarks share, rotated into the map frame, off it; planar: the x, y rows),
/// and its covariance (J^T Sigma^-1 J)^-1, J the derivatives of T q_i. Nothing when the
/// information is singular (the pairs do not fix the pose, e.g. collinear in 6dof).
std::optional<PoseFit> refine(PoseModel model, const Eigen::Isometry3d& T0,
                              const std::vector<PointPair>& pairs);

/// The largest position std (m) at the point `p` (map frame) and the largest heading std (rad)
/// of the pose error covariance `P`: the position error there is rho + rotation_action(p) phi.
std::pair<double, double> pose_std(PoseModel model, const Eigen::Vector3d& p,
                                   const Eigen::MatrixXd& P);

}  // namespace signature_slam::relocalization
