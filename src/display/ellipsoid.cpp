#include "signature_slam/display/ellipsoid.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace signature_slam {

Ellipsoid ellipsoid_from_covariance(const Eigen::Matrix3d& covariance, double n_sigma,
                                    double floor) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  Eigen::Matrix3d axes = solver.eigenvectors();
  if (axes.determinant() < 0.0) axes.col(0) = -axes.col(0);  // a rotation, not a reflection
  Ellipsoid out;
  out.orientation = Eigen::Quaterniond(axes).normalized();
  for (int i = 0; i < 3; ++i) {
    const double variance = std::max(solver.eigenvalues()(i), floor * floor);
    out.diameters(i) = 2.0 * n_sigma * std::sqrt(variance);
  }
  return out;
}

}  // namespace signature_slam
