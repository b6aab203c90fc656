// Rigid transforms from correspondences and the covariance of the fit (relocalization_fit.hpp).
#include "matching/relocalization_fit.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>

#include "signature_slam/ekf/ekf_models.hpp"

namespace signature_slam::relocalization {
namespace {

double weight(const PointPair& p) {
  return 3.0 / std::max(p.covariance.trace(), 1e-12);
}

// Gauss-Newton steps of `refine`: the search's transform is already a weighted fit of the same
// matches, so a few steps converge.
constexpr int kIterations = 5;

}  // namespace

Eigen::Isometry3d planar_from_two(const Eigen::Vector3d& q1, const Eigen::Vector3d& q2,
                                  const Eigen::Vector3d& m1, const Eigen::Vector3d& m2) {
  const Eigen::Vector3d dq = q2 - q1;
  const Eigen::Vector3d dm = m2 - m1;
  const double yaw = std::atan2(dm.y(), dm.x()) - std::atan2(dq.y(), dq.x());
  const Eigen::Isometry3d R = ekf::planar_pose(0.0, 0.0, yaw);
  const Eigen::Vector3d t = 0.5 * (m1 + m2) - R * (0.5 * (q1 + q2));
  return ekf::planar_pose(t.x(), t.y(), yaw);
}

Eigen::Isometry3d fit(PoseModel model, const std::vector<PointPair>& pairs) {
  double total = 0.0;
  Eigen::Vector3d qc = Eigen::Vector3d::Zero();
  Eigen::Vector3d mc = Eigen::Vector3d::Zero();
  for (const PointPair& p : pairs) {
    const double w = weight(p);
    total += w;
    qc += w * p.query;
    mc += w * p.map;
  }
  qc /= total;
  mc /= total;
  Eigen::Matrix3d cross = Eigen::Matrix3d::Zero();  // sum w (m - mc)(q - qc)^T
  for (const PointPair& p : pairs) cross += weight(p) * (p.map - mc) * (p.query - qc).transpose();
  if (model == PoseModel::kPlanar) {
    // Maximises sum w (m - mc)_xy . R(yaw) (q - qc)_xy.
    const double yaw = std::atan2(cross(1, 0) - cross(0, 1), cross(0, 0) + cross(1, 1));
    const Eigen::Isometry3d R = ekf::planar_pose(0.0, 0.0, yaw);
    const Eigen::Vector3d t = mc - R * qc;
    return ekf::planar_pose(t.x(), t.y(), yaw);
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cross, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = svd.matrixU() * D * svd.matrixV().transpose();
  T.translation() = mc - T.linear() * qc;
  return T;
}

Eigen::Matrix3d drift_covariance(PoseModel model, const OdometryDrift& shared,
                                 const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  // sum_k h_k (a - p_k)(b - p_k)^T from the sums; A is linear in its point, so
  // sum_k h_k A(a - p_k) A(b - p_k)^T = sum_uv M_uv A(e_u) A(e_v)^T.
  const Eigen::Matrix3d M = shared.rotation * a * b.transpose() -
                            a * shared.rotation_at.transpose() -
                            shared.rotation_at * b.transpose() + shared.rotation_at2;
  Eigen::Matrix3d out = shared.translation * Eigen::Matrix3d::Identity();
  for (int u = 0; u < 3; ++u) {
    const Eigen::MatrixXd Au = ekf::rotation_action(model, Eigen::Vector3d::Unit(u));
    for (int v = 0; v < 3; ++v) {
      out += M(u, v) * Au * ekf::rotation_action(model, Eigen::Vector3d::Unit(v)).transpose();
    }
  }
  return out;
}

std::optional<PoseFit> refine(PoseModel model, const Eigen::Isometry3d& T0,
                              const std::vector<PointPair>& pairs) {
  const Eigen::Index n = ekf::pose_dim(model);
  const Eigen::Index rows = model == PoseModel::kPlanar ? 2 : 3;
  const auto count = static_cast<Eigen::Index>(pairs.size());
  // The drift two query landmarks share is that of the one seen later.
  const Eigen::Matrix3d R = T0.linear();
  Eigen::MatrixXd sigma(rows * count, rows * count);
  for (Eigen::Index i = 0; i < count; ++i) {
    const PointPair& a = pairs[static_cast<std::size_t>(i)];
    sigma.block(rows * i, rows * i, rows, rows) = a.covariance.topLeftCorner(rows, rows);
    for (Eigen::Index j = 0; j < i; ++j) {
      const PointPair& b = pairs[static_cast<std::size_t>(j)];
      const OdometryDrift& shared = a.seen >= b.seen ? a.drift : b.drift;
      const Eigen::Matrix3d C =
          R * drift_covariance(model, shared, a.query, b.query) * R.transpose();
      sigma.block(rows * i, rows * j, rows, rows) = C.topLeftCorner(rows, rows);
      sigma.block(rows * j, rows * i, rows, rows) = C.topLeftCorner(rows, rows).transpose();
    }
  }
  const Eigen::LLT<Eigen::MatrixXd> noise(sigma);
  if (noise.info() != Eigen::Success) return std::nullopt;
  // The residuals T q_i - m_i and their derivatives: T q moved by the error is
  // Exp(phi) (T q) + rho = T q + rho + rotation_action(T q) phi.
  Eigen::VectorXd r(rows * count);
  Eigen::MatrixXd J(rows * count, n);
  const auto linearise = [&](const Eigen::Isometry3d& T) {
    for (Eigen::Index i = 0; i < count; ++i) {
      const PointPair& p = pairs[static_cast<std::size_t>(i)];
      const Eigen::Vector3d moved = T * p.query;
      r.segment(rows * i, rows) = (moved - p.map).head(rows);
      J.block(rows * i, 0, rows, rows).setIdentity();
      J.block(rows * i, rows, rows, n - rows) = ekf::rotation_action(model, moved).topRows(rows);
    }
  };
  PoseFit fit{T0, {}};
  Eigen::MatrixXd information;
  bool converged = false;
  for (int iteration = 0;; ++iteration) {
    linearise(fit.T);
    const Eigen::MatrixXd weighted = noise.solve(J);  // Sigma^-1 J
    information = J.transpose() * weighted;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(information, Eigen::EigenvaluesOnly);
    if (!(eig.eigenvalues().minCoeff() > 1e-9 * eig.eigenvalues().maxCoeff())) return std::nullopt;
    if (converged || iteration == kIterations) break;
    const Eigen::VectorXd step = -information.ldlt().solve(weighted.transpose() * r);
    fit.T = ekf::retract(model, fit.T, step);
    converged = step.norm() < 1e-9;
  }
  const Eigen::MatrixXd covariance = information.inverse();
  fit.covariance = 0.5 * (covariance + covariance.transpose());
  return fit;
}

std::pair<double, double> pose_std(PoseModel model, const Eigen::Vector3d& p,
                                   const Eigen::MatrixXd& P) {
  const Eigen::Index n = ekf::pose_dim(model);
  const Eigen::Index t = model == PoseModel::kPlanar ? 2 : 3;
  Eigen::MatrixXd J(t, n);
  J.leftCols(t).setIdentity();
  J.rightCols(n - t) = ekf::rotation_action(model, p).topRows(t);
  const auto largest = [](const Eigen::MatrixXd& C) {
    return std::sqrt(
        std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(C, Eigen::EigenvaluesOnly)
                          .eigenvalues()
                          .maxCoeff()));
  };
  return {largest(J * P * J.transpose()), largest(P.bottomRightCorner(n - t, n - t))};
}

}  // namespace signature_slam::relocalization
