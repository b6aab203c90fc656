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

std::optional<Eigen::MatrixXd> fit_covariance(PoseModel model, const Eigen::Isometry3d& T,
                                              const std::vector<PointPair>& pairs) {
  const Eigen::Index n = ekf::pose_dim(model);
  const Eigen::Index rows = model == PoseModel::kPlanar ? 2 : 3;
  Eigen::MatrixXd information = Eigen::MatrixXd::Zero(n, n);
  for (const PointPair& p : pairs) {
    // T q moved by the error: Exp(phi) (T q) + rho = T q + rho + rotation_action(T q) phi.
    Eigen::MatrixXd J(rows, n);
    J.leftCols(rows).setIdentity();
    J.rightCols(n - rows) = ekf::rotation_action(model, T * p.query).topRows(rows);
    const Eigen::MatrixXd C = p.covariance.topLeftCorner(rows, rows);
    information += J.transpose() * C.llt().solve(J);
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(information);
  const double largest = eig.eigenvalues().maxCoeff();
  if (!(eig.eigenvalues().minCoeff() > 1e-9 * largest)) return std::nullopt;
  Eigen::MatrixXd covariance = information.inverse();
  return (0.5 * (covariance + covariance.transpose())).eval();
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
