// The EKF's motion and measurement models: every Jacobian against central finite differences
// through the invariant error's retraction, the retraction against the matrix exponential of
// the twist, the noise models against their closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <unsupported/Eigen/MatrixFunctions>

#include "signature_slam/ekf/ekf_models.hpp"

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
  d.setLinSpaced(0.05, 0.9);
  EXPECT_TRUE(local(model, T, retract(model, T, d)).isApprox(d, 1e-12));
  EXPECT_NEAR(local(model, T, T).norm(), 0.0, 1e-12);
  const Eigen::Vector3d m(2.5, 0.4, 0.9);
  const Eigen::Vector3d rho(0.3, -0.2, 0.1);
  EXPECT_TRUE(local_landmark(model, d, m, retract_landmark(model, d, m, rho)).isApprox(rho, 1e-12));
}

// The 4 x 4 twist of delta = (rho, phi) is [[phi]x, rho; 0, 0]; its matrix exponential, applied on
// the left, is the retraction (the planar model's twist has phi about z and rho_z = 0).
TEST_P(EkfModels, RetractIsTheGroupExponentialOnTheLeft) {
  const PoseModel model = GetParam();
  const Eigen::Isometry3d T = pose_of(model);
  Eigen::VectorXd d(pose_dim(model));
  d.setLinSpaced(-0.7, 0.8);
  Eigen::Vector3d rho = Eigen::Vector3d::Zero();
  Eigen::Vector3d phi = Eigen::Vector3d::Zero();
  if (model == PoseModel::kPlanar) {
    rho.head<2>() = d.head<2>();
    phi.z() = d(2);
  } else {
    rho = d.head<3>();
    phi = d.tail<3>();
  }
  Eigen::Matrix4d twist = Eigen::Matrix4d::Zero();
  twist.topLeftCorner<3, 3>() << 0, -phi.z(), phi.y(), phi.z(), 0, -phi.x(), -phi.y(), phi.x(), 0;
  twist.topRightCorner<3, 1>() = rho;
  const Eigen::Matrix4d expected = twist.exp() * T.matrix();
  EXPECT_LT((retract(model, T, d).matrix() - expected).cwiseAbs().maxCoeff(), 1e-12);
  // A landmark moves with the pose: its rho enters like the pose's translation error.
  Eigen::Matrix<double, 5, 5> twist5 = Eigen::Matrix<double, 5, 5>::Zero();
  twist5.topLeftCorner<4, 4>() = twist;
  const Eigen::Vector3d rho_m(0.2, -0.4, 0.3);
  twist5.block<3, 1>(0, 4) = rho_m;
  Eigen::Matrix<double, 5, 1> m_h;
  m_h << 2.5, 0.4, 0.9, 0.0, 1.0;
  const Eigen::Matrix<double, 5, 1> moved = twist5.exp() * m_h;
  EXPECT_TRUE(retract_landmark(model, d, m_h.head<3>(), rho_m).isApprox(moved.head<3>(), 1e-12));
}

TEST_P(EkfModels, ComposeMatchesTheRigidProduct) {
  // Both increments are planar for the planar model, so T u is the exact answer for both.
  const PoseModel model = GetParam();
  const Eigen::Isometry3d expected = pose_of(model) * increment_of(model);
  EXPECT_TRUE(compose(model, pose_of(model), increment_of(model)).isApprox(expected, 1e-12));
}

// The error of the pose and of a landmark m after one prediction, as a function of the errors
// before it and of the odometry noise w: (pose error, landmark error) at the nominal T1.
Eigen::VectorXd error_after(PoseModel model, const Eigen::VectorXd& x) {
  const Eigen::Index p = pose_dim(model);
  const Eigen::Isometry3d T = pose_of(model);
  const Eigen::Isometry3d u = increment_of(model);
  const Eigen::Vector3d m(2.5, 0.4, 0.9);
  const Eigen::VectorXd d = x.head(p);
  const Eigen::Vector3d m_true = retract_landmark(model, d, m, x.segment<3>(p));
  const Eigen::Isometry3d T1_true =
      compose(model, retract(model, T, d), perturb_increment(model, u, x.tail(noise_dim(model))));
  Eigen::VectorXd out(p + 3);
  out.head(p) = local(model, compose(model, T, u), T1_true);
  out.tail<3>() = local_landmark(model, out.head(p), m, m_true);
  return out;
}

// The invariant error's Jacobian is the identity; the noise enters through G, landmarks included.
TEST_P(EkfModels, MotionJacobiansMatchFiniteDifferences) {
  const PoseModel model = GetParam();
  const Eigen::Index p = pose_dim(model);
  const Eigen::Index n = noise_dim(model);
  const Eigen::MatrixXd J =
      numeric_jacobian([&](const Eigen::VectorXd& x) { return error_after(model, x); }, p + 3 + n);
  const Eigen::MatrixXd G = motion_noise_jacobian(model, pose_of(model), increment_of(model));
  Eigen::MatrixXd expected = Eigen::MatrixXd::Identity(p + 3, p + 3 + n);
  expected.topRightCorner(p, n) = G;
  expected.bottomRightCorner(3, n) =
      landmark_noise_jacobian(Eigen::Vector3d(2.5, 0.4, 0.9), rotation_noise_jacobian(model, G));
  EXPECT_LT((J - expected).cwiseAbs().maxCoeff(), kTol) << J << "\nvs\n" << expected;
}

TEST_P(EkfModels, ObservationJacobiansMatchFiniteDifferences) {
  const PoseModel model = GetParam();
  const Eigen::Isometry3d T = pose_of(model);
  const Eigen::Vector3d m(2.5, 0.4, 0.9);
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  const ObservationJacobians J = observation_jacobians(model, T);
  const Eigen::MatrixXd Hx = numeric_jacobian(
      [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
        return observe(retract(model, T, d), retract_landmark(model, d, m, zero));
      },
      pose_dim(model));
  const Eigen::VectorXd no_pose_error = Eigen::VectorXd::Zero(pose_dim(model));
  const Eigen::MatrixXd Hm = numeric_jacobian(
      [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
        return observe(T, retract_landmark(model, no_pose_error, m, d));
      },
      3);
  EXPECT_LT((J.H_pose - Hx).cwiseAbs().maxCoeff(), kTol) << J.H_pose << "\nvs\n" << Hx;
  EXPECT_LT((J.H_landmark - Hm).cwiseAbs().maxCoeff(), kTol);
}

TEST_P(EkfModels, InverseJacobiansMatchFiniteDifferences) {
  const PoseModel model = GetParam();
  const Eigen::Isometry3d T = pose_of(model);
  const Eigen::Vector3d z(1.8, -0.6, 0.3);
  const Eigen::Vector3d m = inverse_observe(T, z);
  const InverseJacobians J = inverse_jacobians(model, T);
  const Eigen::MatrixXd Gx = numeric_jacobian(
      [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
        return local_landmark(model, d, m, inverse_observe(retract(model, T, d), z));
      },
      pose_dim(model));
  const Eigen::VectorXd no_pose_error = Eigen::VectorXd::Zero(pose_dim(model));
  const Eigen::MatrixXd Gz = numeric_jacobian(
      [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
        return local_landmark(model, no_pose_error, m, inverse_observe(T, z + d));
      },
      3);
  EXPECT_LT((J.G_pose - Gx).cwiseAbs().maxCoeff(), kTol) << J.G_pose << "\nvs\n" << Gx;
  EXPECT_LT((J.G_z - Gz).cwiseAbs().maxCoeff(), kTol);
  EXPECT_TRUE(observe(T, inverse_observe(T, z)).isApprox(z, 1e-12));
}

// The physical pose error, computed directly: planar (dx, dy, dyaw); 6dof (dp, dtheta) with
// B = (p_A + dp, R_A Exp(dtheta)).
Eigen::VectorXd physical_error(PoseModel model, const Eigen::Isometry3d& A,
                               const Eigen::Isometry3d& B) {
  if (model == PoseModel::kPlanar) {
    Eigen::Vector3d d = planar_coordinates(B) - planar_coordinates(A);
    d.z() = std::remainder(d.z(), 2.0 * M_PI);
    return d;
  }
  const Eigen::AngleAxisd aa(A.linear().transpose() * B.linear());
  Eigen::VectorXd d(6);
  d << B.translation() - A.translation(), aa.angle() * aa.axis();
  return d;
}

TEST_P(EkfModels, PhysicalJacobiansMatchFiniteDifferences) {
  const PoseModel model = GetParam();
  const Eigen::Isometry3d T = pose_of(model);
  const Eigen::MatrixXd Jp = numeric_jacobian(
      [&](const Eigen::VectorXd& d) { return physical_error(model, T, retract(model, T, d)); },
      pose_dim(model));
  EXPECT_LT((physical_pose_jacobian(model, T) - Jp).cwiseAbs().maxCoeff(), kTol) << Jp;
  // A landmark's physical error dm = rho + rotation_action(m) phi.
  const Eigen::Vector3d m(2.5, 0.4, 0.9);
  const Eigen::MatrixXd Jm = numeric_jacobian(
      [&](const Eigen::VectorXd& d) -> Eigen::VectorXd {
        Eigen::VectorXd pose = Eigen::VectorXd::Zero(pose_dim(model));
        pose.tail(rotation_dim(model)) = d.head(rotation_dim(model));
        return retract_landmark(model, pose, m, d.tail<3>()) - m;
      },
      rotation_dim(model) + 3);
  Eigen::MatrixXd expected(3, rotation_dim(model) + 3);
  expected << rotation_action(model, m), Eigen::Matrix3d::Identity();
  EXPECT_LT((Jm - expected).cwiseAbs().maxCoeff(), kTol) << Jm;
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
