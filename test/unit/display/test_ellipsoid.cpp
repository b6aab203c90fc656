// Ellipsoid axes against constructed covariances R diag(l) R^T.
#include <gtest/gtest.h>

#include <cmath>

#include "signature_slam/display/ellipsoid.hpp"

namespace signature_slam {
namespace {

TEST(Ellipsoid, DiagonalCovariance) {
  // Sigma = diag(0.04, 0.01, 0.09): standard deviations 0.2, 0.1, 0.3; 2-sigma diameters
  // 4 * sd = 0.4, 0.8, 1.2 in ascending order of variance.
  const Ellipsoid e =
      ellipsoid_from_covariance(Eigen::Vector3d(0.04, 0.01, 0.09).asDiagonal(), 2.0);
  EXPECT_NEAR(e.diameters(0), 0.4, 1e-12);
  EXPECT_NEAR(e.diameters(1), 0.8, 1e-12);
  EXPECT_NEAR(e.diameters(2), 1.2, 1e-12);
  // The smallest axis is the y axis of the parent frame.
  EXPECT_NEAR(std::abs((e.orientation * Eigen::Vector3d::UnitX()).y()), 1.0, 1e-12);
}

TEST(Ellipsoid, RotatedCovarianceRecoversTheRotation) {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, 2.0, -0.5).normalized()).toRotationMatrix();
  const Eigen::Vector3d l(0.01, 0.04, 0.25);
  const Eigen::Matrix3d sigma = R * l.asDiagonal() * R.transpose();
  const Ellipsoid e = ellipsoid_from_covariance(sigma, 1.0);
  const Eigen::Matrix3d axes = e.orientation.toRotationMatrix();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(e.diameters(i), 2.0 * std::sqrt(l(i)), 1e-9);
    EXPECT_NEAR(std::abs(axes.col(i).dot(R.col(i))), 1.0, 1e-9);  // same axis up to sign
  }
  EXPECT_NEAR(axes.determinant(), 1.0, 1e-12);
}

TEST(Ellipsoid, DegenerateCovarianceStaysFinite) {
  const Ellipsoid e = ellipsoid_from_covariance(Eigen::Matrix3d::Zero(), 2.0, 0.005);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(e.diameters(i), 0.02, 1e-12);
}

}  // namespace
}  // namespace signature_slam
