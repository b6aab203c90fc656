// The n-sigma ellipsoid of a 3-D Gaussian, for display (rviz SPHERE markers take an orientation
// and three diameters). With Sigma = R diag(l1, l2, l3) R^T (eigen-decomposition, R a rotation),
// the ellipsoid {x : x^T Sigma^-1 x = n^2} has semi-axes n sqrt(li) along R's columns.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace signature_slam {

struct Ellipsoid {
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // axes frame in the parent
  Eigen::Vector3d diameters = Eigen::Vector3d::Zero();              // m, 2 n sqrt(li), ascending
};

/// `covariance` must be symmetric; negative eigenvalues (round-off) are clamped to `floor`^2 so
/// a degenerate cluster still draws as a small, finite ellipsoid.
Ellipsoid ellipsoid_from_covariance(const Eigen::Matrix3d& covariance, double n_sigma,
                                    double floor = 1e-3);

}  // namespace signature_slam
