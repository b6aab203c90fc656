// The EKF's motion and measurement models: every Jacobian against central finite differences
// through the error-state retraction, the noise models against their closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "signature_slam/ekf_models.hpp"

namespace signature_slam::ekf {
namespace {

constexpr double kStep = 1e-6;
constexpr double kTol = 1e-7;

// Central differences of f around 0 (n inputs): column i = (f(+h e_i) - f(-h e_i)) / 2h.
Eigen::MatrixXd numeric_jacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                                 Eigen::Index n) {
  const Eigen::VectorXd f0 = f(Eigen::VectorXd::Zero(n));
  Eigen::MatrixXd J(f0.size(), n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::VectorXd h = Eigen::VectorXd::Unit(n, i) * kStep;
    J.col(i) = (f(h) - f(-h)) / (2.0 * kStep);
  }
  return J;
}

Eigen::Isometry3d pose_of(PoseModel model) {
  if (model == PoseModel::kPlanar) return planar_pose(1.2, -0.7, 2.3);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.9, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).matrix();
  T.translation() = Eigen::Vector3d(1.2, -0.7, 0.4);
  return T;
}

Eigen::Isometry3d increment_of(PoseModel model) {
  if (model == PoseModel::kPlanar) return planar_pose(0.3, 0.05, 0.2);
  Eigen::Isometry3d u = Eigen::Isometry3d::Identity();
  u.linear() = Eigen::AngleAxisd(0.25, Eigen::Vector3d(0.1, 0.2, 1.0).normalized()).matrix();
  u.translation() = Eigen::Vector3d(0.3, 0.05, -0.02);
  return u;
}

class EkfModels : public ::testing::TestWithParam<PoseModel> {};

TEST_P(EkfModels, RetractAndLocalAreInverse) {
  const PoseModel model = GetParam();
  const Eigen::Isometry3d T = pose_of(model);
  Eigen::VectorXd d(pose_dim(model));
  d.setLinSpaced(0.05, 0.3);
  EXPECT_TRUE(local(model, T, retract(model, T, d)).isApprox(d, 1e-12));
  EXPECT_NEAR(local(model, T, T).norm(), 0.0, 1e-12);
}

TEST_P(EkfModels, ComposeMatchesTheRigidProduct) {
  // Both increments are planar for the planar model, so T u is the exact answer for both.
  const PoseModel model = GetParam();
  const Eigen::Isometry3d expected = pose_of(model) * increment_of(model);
  EXPECT_TRUE(compose(model, pose_of(model), increment_of(model)).isApprox(expected, 1e-12));
}

TEST_P(EkfModels, MotionJacobiansMatchFiniteDifferences) {
  const PoseModel model = GetParam();
  const Eigen::Isometry3d T = pose_of(model);
  const Eigen::Isometry3d u = increment_of(model);
  const Eigen::Isometry3d T1 = compose(model, T, u);
  const MotionJacobians J = motion_jacobians(model, T, u);
  const Eigen::MatrixXd F = numeric_jacobian(
      [&](const Eigen::VectorXd& d) {
        return local(model, T1, compose(model, retract(model, T, d), u));
      },
      pose_dim(model));
  const Eigen::MatrixXd G = numeric_jacobian(
      [&](const Eigen::VectorXd& w) {
        return local(model, T1, compose(model, T, perturb_increment(model, u, w)));
      },
      noise_dim(model));
  EXPECT_LT((J.F - F).cwiseAbs().maxCoeff(), kTol) << J.F << "\nvs\n" << F;
  EXPECT_LT((J.G - G).cwiseAbs().maxCoeff(), kTol) << J.G << "\nvs\n" << G;
}

TEST_P(EkfModels, ObservationJacobiansMatchFiniteDifferences) {
  const PoseModel model = GetParam();
  const Eigen::Isometry3d T = pose_of(model);
  const Eigen::Vector3d m(2.5, 0.4, 0.9);
  const ObservationJacobians J = observation_jacobians(model, T, m);
  const Eigen::MatrixXd Hx = numeric_jacobian(
      [&](const Eigen::VectorXd& d) -> Eigen::VectorXd { return observe(retract(model, T, d), m); },
      pose_dim(model));
  const Eigen::MatrixXd Hm = numeric_jacobian(
      [&](const Eigen::VectorXd& d) -> Eigen::VectorXd { return observe(T, m + d); }, 3);
  EXPECT_LT((J.H_pose - Hx).cwiseAbs().maxCoeff(), kTol) << J.H_pose << "\nvs\n" << Hx;
  EXPECT_LT((J.H_landmark - Hm).cwiseAbs().maxCoeff(), kTol);
}

TEST_P(EkfModels, InverseJacobiansMatchFiniteDifferences) {
  const PoseModel model = GetParam();
  const Eigen::Isometry3d T = pose_of(model);
  const Eigen::Vector3d z(1.8, -0.6, 0.3);
  const InverseJacobians J = inverse_jacobians(model, T, z);
  const Eigen::MatrixXd Gx = numeric_jacobian(
      [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
        return inverse_observe(retract(model, T, d), z);
      },
      pose_dim(model));
  const Eigen::MatrixXd Gz = numeric_jacobian(
      [&](const Eigen::VectorXd& d) -> Eigen::VectorXd { return inverse_observe(T, z + d); }, 3);
  EXPECT_LT((J.G_pose - Gx).cwiseAbs().maxCoeff(), kTol) << J.G_pose << "\nvs\n" << Gx;
  EXPECT_LT((J.G_z - Gz).cwiseAbs().maxCoeff(), kTol);
  EXPECT_TRUE(observe(T, inverse_observe(T, z)).isApprox(z, 1e-12));
}

INSTANTIATE_TEST_SUITE_P(BothPoseModels, EkfModels,
                         ::testing::Values(PoseModel::kPlanar, PoseModel::kSixDof));

TEST(EkfNoise, OdometryNoiseGrowsWithDistanceAndRotation) {
  const EkfConfig cfg;
  // u: 0.3 m forward, 0.05 m left, 0.2 rad yaw; d = hypot(0.3, 0.05) = 0.30414 m.
  const double d = std::hypot(0.3, 0.05);
  const double st = 0.002 + 0.05 * d + 0.01 * 0.2;
  const double sr = 0.002 + 0.05 * 0.2 + 0.02 * d;
  const Eigen::MatrixXd Q = odometry_noise(cfg, PoseModel::kPlanar, planar_pose(0.3, 0.05, 0.2));
  EXPECT_NEAR(Q(0, 0), st * st, 1e-15);
  EXPECT_NEAR(Q(1, 1), st * st, 1e-15);
  EXPECT_NEAR(Q(2, 2), sr * sr, 1e-15);
  EXPECT_NEAR(Q(0, 1), 0.0, 1e-18);
  // Standing still leaves the floors only.
  const Eigen::MatrixXd Q0 = odometry_noise(cfg, PoseModel::kSixDof, Eigen::Isometry3d::Identity());
  EXPECT_NEAR(Q0(2, 2), 0.002 * 0.002, 1e-18);
  EXPECT_NEAR(Q0(5, 5), 0.002 * 0.002, 1e-18);
}

TEST(EkfNoise, MeasurementNoiseIsViewShareAndSpreadOverCountPlusDepthFloor) {
  const EkfConfig cfg;
  // At 2 m: sigma = 0.01 + 1.425e-3 * 4 = 0.0157 m.
  EXPECT_NEAR(sensor_noise_std(cfg, 2.0), 0.0157, 1e-15);
  const Eigen::Matrix3d spread = Eigen::Vector3d(0.04, 0.09, 0.01).asDiagonal();
  const Eigen::Matrix3d R = measurement_noise(cfg, spread, 100, 2.0);
  // (meas_view_share 0.25 + 1 / 100) spread + sigma^2.
  EXPECT_NEAR(R(0, 0), 0.26 * 0.04 + 0.0157 * 0.0157, 1e-15);
  EXPECT_NEAR(R(1, 1), 0.26 * 0.09 + 0.0157 * 0.0157, 1e-15);
  EXPECT_NEAR(R(0, 2), 0.0, 1e-18);
  // The floor grows roughly with depth^2: 4 m vs 1 m.
  EXPECT_GT(sensor_noise_std(cfg, 4.0), 2.0 * sensor_noise_std(cfg, 1.0));
}

}  // namespace
}  // namespace signature_slam::ekf
