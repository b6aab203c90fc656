// Least-squares similarity between two point sets (Umeyama 1991), as evo's umeyama_alignment.
#include <Eigen/SVD>

#include "signature_slam/eval/trajectory_metrics.hpp"

namespace signature_slam {

Eigen::Vector3d Similarity::apply(const Eigen::Vector3d& x) const {
  return scale * (rotation * x) + translation;
}

Eigen::Isometry3d Similarity::apply(const Eigen::Isometry3d& pose) const {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = rotation * pose.linear();
  out.translation() = apply(Eigen::Vector3d(pose.translation()));
  return out;
}

Similarity umeyama_alignment(const std::vector<Eigen::Vector3d>& from,
                             const std::vector<Eigen::Vector3d>& to, bool with_scale) {
  if (from.size() != to.size())
    throw TrajectoryEvaluationError("alignment: " + std::to_string(from.size()) + " and " +
                                    std::to_string(to.size()) + " points");
  if (from.size() < 3)
    throw TrajectoryEvaluationError("alignment needs at least 3 pairs, got " +
                                    std::to_string(from.size()));
  const double n = static_cast<double>(from.size());
  Eigen::Vector3d mean_x = Eigen::Vector3d::Zero(), mean_y = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) {
    mean_x += from[i];
    mean_y += to[i];
  }
  mean_x /= n;  // eq. 34
  mean_y /= n;  // eq. 35
  double sigma_x = 0.0;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) {
    sigma_x += (from[i] - mean_x).squaredNorm();
    cov += (to[i] - mean_y) * (from[i] - mean_x).transpose();
  }
  sigma_x /= n;  // eq. 36
  cov /= n;      // eq. 38
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d d = svd.singularValues();
  if (!(d(1) > 1e-12 * d(0)))
    throw TrajectoryEvaluationError(
        "alignment: degenerate geometry (the paired positions lie on a line or at a point)");
  Eigen::Matrix3d s = Eigen::Matrix3d::Identity();  // eq. 43: a rotation, not a reflection
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) s(2, 2) = -1.0;
  Similarity out;
  out.rotation = svd.matrixU() * s * svd.matrixV().transpose();        // eq. 40
  if (with_scale) out.scale = (d.asDiagonal() * s).trace() / sigma_x;  // eq. 42
  out.translation = mean_y - out.scale * (out.rotation * mean_x);      // eq. 41
  return out;
}

}  // namespace signature_slam
