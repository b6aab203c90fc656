// Small SO(3) helpers of the EKF: hat operator, exponential and logarithm maps, the left
// Jacobian and its inverse (Barfoot, State Estimation for Robotics, eqs. 7.77a and 7.79),
// re-orthonormalising.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace signature_slam::ekf {

/// [v]x, the cross-product matrix: skew(v) w = v x w.
inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

inline Eigen::Matrix3d so3_exp(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity() + skew(w);
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

inline Eigen::Vector3d so3_log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

/// J_l(w) = I + (1 - cos a) / a^2 [w]x + (a - sin a) / a^3 [w]x^2, a = |w|: Exp(w) acting on a
/// translation part (the SE(3) exponential's V matrix). Taylor terms below a = 1e-5.
inline Eigen::Matrix3d so3_left_jacobian(const Eigen::Vector3d& w) {
  const double a = w.norm();
  const Eigen::Matrix3d W = skew(w);
  if (a < 1e-5) return Eigen::Matrix3d::Identity() + 0.5 * W + W * W / 6.0;
  return Eigen::Matrix3d::Identity() + (1.0 - std::cos(a)) / (a * a) * W +
         (a - std::sin(a)) / (a * a * a) * W * W;
}

/// J_l(w)^-1 = I - [w]x / 2 + (1 / a^2 - (1 + cos a) / (2 a sin a)) [w]x^2 (for a < pi).
inline Eigen::Matrix3d so3_left_jacobian_inverse(const Eigen::Vector3d& w) {
  const double a = w.norm();
  const Eigen::Matrix3d W = skew(w);
  if (a < 1e-5) return Eigen::Matrix3d::Identity() - 0.5 * W + W * W / 12.0;
  return Eigen::Matrix3d::Identity() - 0.5 * W +
         (1.0 / (a * a) - (1.0 + std::cos(a)) / (2.0 * a * std::sin(a))) * W * W;
}

/// The nearest rotation, through a normalised quaternion, so that drift never accumulates.
inline Eigen::Matrix3d normalised(const Eigen::Matrix3d& R) {
  return Eigen::Quaterniond(R).normalized().toRotationMatrix();
}

/// Angle in (-pi, pi].
inline double wrap_angle(double a) {
  return std::atan2(std::sin(a), std::cos(a));
}

}  // namespace signature_slam::ekf
