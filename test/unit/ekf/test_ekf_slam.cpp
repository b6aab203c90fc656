// EkfSlam: configuration, updates against closed forms and against a dense reference EKF,
// measurement frames, gating, bad input (the state is unchanged after each).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "common/test_data.hpp"
#include "ekf_fixtures.hpp"
#include "signature_slam/common/yaml_params.hpp"
#include "signature_slam/ekf/ekf.hpp"
#include "signature_slam/ekf/ekf_models.hpp"

namespace signature_slam {
namespace {

using test::base_measurement;
using test::correlated_filter;
using test::kSecond;
using test::Snapshot;

TEST(EkfSlam, ConfigIsValidatedAtConstruction) {
  const auto error_of = [](EkfConfig cfg) -> std::string {
    try {
      EkfSlam ekf(cfg);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EkfConfig cfg;
  cfg.odom_trans_floor = 0.0;
  EXPECT_NE(error_of(cfg).find("ekf/odom_trans_floor"), std::string::npos);
  cfg = EkfConfig{};
  cfg.meas_floor = -0.01;
  EXPECT_NE(error_of(cfg).find("ekf/meas_floor"), std::string::npos);
  cfg = EkfConfig{};
  cfg.odom_rot_floor = 0.0;
  EXPECT_NE(error_of(cfg).find("ekf/odom_rot_floor"), std::string::npos);
  cfg = EkfConfig{};
  cfg.odom_rot_per_m = -1.0;
  EXPECT_NE(error_of(cfg).find("ekf/odom_rot_per_m"), std::string::npos);
  cfg = EkfConfig{};
  cfg.pose_model = "7dof";
  EXPECT_NE(error_of(cfg).find("ekf/pose_model"), std::string::npos);
  cfg = EkfConfig{};
  cfg.max_active_landmarks = 0;
  EXPECT_NE(error_of(cfg).find("ekf/max_active_landmarks"), std::string::npos);
  cfg = EkfConfig{};
  cfg.gate_chi2 = std::numeric_limits<double>::infinity();
  EXPECT_EQ(error_of(cfg), "ekf/gate_chi2: expected a finite number > 0, got inf");
  EXPECT_EQ(error_of(EkfConfig{}), "");
  Eigen::Isometry3d skewed = Eigen::Isometry3d::Identity();
  skewed.linear()(0, 1) = 0.5;
  EXPECT_THROW(EkfSlam(EkfConfig{}, skewed), std::invalid_argument);
}

// config/default.yaml lists every field of the section with the struct's default.
TEST(EkfSlam, DefaultYamlMatchesTheDefaults) {
  const auto yaml = YamlParamSource::from_file(test::repo_file("config/default.yaml"));
  EXPECT_EQ(yaml.keys(EkfConfig::kSection), field_names(EkfConfig{}));
  EkfConfig changed;
  changed.pose_model = "6dof";
  changed.gate_chi2 = 1.0;
  changed.max_active_landmarks = 3;
  fill_config(yaml, changed);
  const EkfConfig d;
  EXPECT_EQ(changed.pose_model, d.pose_model);
  EXPECT_EQ(changed.gate_chi2, d.gate_chi2);
  EXPECT_EQ(changed.max_active_landmarks, d.max_active_landmarks);
  EXPECT_EQ(changed.meas_depth_coeff, d.meas_depth_coeff);
  EXPECT_EQ(changed.odom_rot_per_m, d.odom_rot_per_m);
  EXPECT_THROW((void)load_config<EkfConfig>(YamlParamSource::from_string("ekf: {meas_floor: 0}")),
               ConfigError);
}

// With no pose uncertainty a landmark's covariance is the measurement noise R, and a second,
// equally noisy measurement halves it and averages the positions (information fusion).
TEST(EkfSlam, TwoMeasurementsFuseInClosedForm) {
  const EkfConfig cfg;
  EkfSlam ekf(cfg);
  const LandmarkMeasurement a = base_measurement(7, {2.0, 0.5, 0.3});
  LandmarkMeasurement b = a;
  b.position = {2.02, 0.49, 0.32};
  const Eigen::Matrix3d R = ekf::measurement_noise(cfg, a.covariance, a.n_points, 0.3);
  ASSERT_EQ(ekf.add_landmarks(0, {a}).outcomes.at(0).status, MeasurementStatus::kAdded);
  EXPECT_TRUE(ekf.landmark_covariance(7).isApprox(R, 1e-12));
  // depth = z of the base-frame point: T_base_camera is the identity here; b's depth is 0.32.
  const Eigen::Matrix3d Rb = ekf::measurement_noise(cfg, b.covariance, b.n_points, 0.32);
  const EkfFrameResult r = ekf.update(0, {b});
  ASSERT_EQ(r.outcomes.at(0).status, MeasurementStatus::kAccepted);
  const Eigen::Matrix3d fused = (R.inverse() + Rb.inverse()).inverse();
  EXPECT_TRUE(ekf.landmark_covariance(7).isApprox(fused, 1e-10));
  const Eigen::Vector3d mean = fused * (R.inverse() * a.position + Rb.inverse() * b.position);
  EXPECT_TRUE(ekf.landmark_position(7).isApprox(mean, 1e-10));
  const Eigen::Vector3d nu = b.position - a.position;
  EXPECT_NEAR(r.outcomes[0].mahalanobis2, nu.dot((R + Rb).inverse() * nu), 1e-9);
  EXPECT_NEAR(ekf.pose_covariance().norm(), 0.0, 1e-15);
}

// The structured O(n^2) update equals the textbook EKF with the dense H and Joseph form.
void expect_matches_dense_update(const EkfConfig& cfg) {
  EkfSlam ekf = correlated_filter(cfg);
  const Eigen::Index p = ekf::pose_dim(ekf.pose_model());
  const Eigen::Isometry3d T = ekf.T_map_base();
  const Eigen::MatrixXd P = ekf.error_covariance();
  const Eigen::Vector3d m2 = ekf.landmark_position(2);
  const LandmarkMeasurement z =
      base_measurement(2, ekf::observe(T, m2) + Eigen::Vector3d(0.03, -0.02, 0.01));
  const Eigen::Matrix3d R = ekf::measurement_noise(cfg, z.covariance, z.n_points, z.position.z());
  const ekf::ObservationJacobians J = ekf::observation_jacobians(ekf.pose_model(), T);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(3, P.rows());
  H.leftCols(p) = J.H_pose;
  H.block(0, p + 3, 3, 3) = J.H_landmark;  // landmark 2 is the second slot
  const Eigen::MatrixXd S = H * P * H.transpose() + R;
  const Eigen::MatrixXd K = P * H.transpose() * S.inverse();
  const Eigen::MatrixXd IKH = Eigen::MatrixXd::Identity(P.rows(), P.cols()) - K * H;
  const Eigen::MatrixXd P_ref = IKH * P * IKH.transpose() + K * R * K.transpose();
  const Eigen::VectorXd dx = K * (z.position - ekf::observe(T, m2));

  ASSERT_EQ(ekf.update(3 * kSecond, {z}).outcomes.at(0).status, MeasurementStatus::kAccepted);
  EXPECT_LT((ekf.error_covariance() - P_ref).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_TRUE(ekf::local(ekf.pose_model(), T, ekf.T_map_base()).isApprox(dx.head(p), 1e-9));
  const Eigen::Vector3d m3 = Snapshot(correlated_filter(cfg)).positions[2];
  EXPECT_TRUE(ekf.landmark_position(3).isApprox(
      ekf::retract_landmark(ekf.pose_model(), dx.head(p), m3, dx.segment<3>(p + 6)), 1e-9));
}

TEST(EkfSlam, StructuredUpdateMatchesDenseJosephForm) {
  EkfConfig cfg;
  expect_matches_dense_update(cfg);
  cfg.pose_model = "6dof";
  expect_matches_dense_update(cfg);
}

// The same cluster given in the camera frame (with its spread) or in the base frame gives the
// same filter state.
TEST(EkfSlam, CameraAndBaseFrameMeasurementsAgree) {
  Eigen::Isometry3d T_bc = Eigen::Isometry3d::Identity();
  T_bc.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // optical frame: z forward, x right, y down
  T_bc.translation() = Eigen::Vector3d(0.1, 0.0, 0.5);
  const EkfConfig cfg;
  EkfSlam via_camera(cfg, T_bc);
  EkfSlam via_base(cfg, T_bc);
  LandmarkMeasurement cam = base_measurement(4, {0.2, -0.1, 2.5});
  cam.frame = MeasurementFrame::kCamera;
  cam.covariance << 0.02, 0.005, 0.0, 0.005, 0.03, 0.001, 0.0, 0.001, 0.01;
  LandmarkMeasurement base = cam;
  base.frame = MeasurementFrame::kBase;
  base.position = T_bc * cam.position;
  base.covariance = T_bc.linear() * cam.covariance * T_bc.linear().transpose();
  for (EkfSlam* e : {&via_camera, &via_base}) e->predict(ekf::planar_pose(0.2, 0.0, 0.1), 1);
  via_camera.add_landmarks(1, {cam});
  via_base.add_landmarks(1, {base});
  EXPECT_TRUE(via_camera.error_covariance().isApprox(via_base.error_covariance(), 1e-12));
  EXPECT_TRUE(via_camera.landmark_position(4).isApprox(via_base.landmark_position(4), 1e-12));
  // The depth floor uses the camera depth 2.5 m: sigma = 0.01 + 1.425e-3 * 6.25.
  const double s = 0.01 + 1.425e-3 * 6.25;
  const Eigen::Matrix3d R =
      T_bc.linear() *
      ((cfg.meas_view_share + 1.0 / 50.0) * cam.covariance + s * s * Eigen::Matrix3d::Identity()) *
      T_bc.linear().transpose();
  // The landmark's physical covariance, from the physical pose covariance and the plain inverse
  // model m = (x, y, 0) + Rz(yaw) z: dm/dx = e1, dm/dy = e2, dm/dyaw = dRz/dyaw z.
  const Eigen::Matrix3d Rz = via_base.T_map_base().linear();
  Eigen::Matrix3d dRz = Eigen::Matrix3d::Zero();
  dRz.topLeftCorner<2, 2>() << -Rz(1, 0), -Rz(0, 0), Rz(0, 0), -Rz(1, 0);
  Eigen::Matrix3d Jx = Eigen::Matrix3d::Identity();
  Jx.col(2) = dRz * base.position;
  const Eigen::Matrix3d expected =
      Jx * via_base.pose_covariance() * Jx.transpose() + Rz * R * Rz.transpose();
  EXPECT_TRUE(via_base.landmark_covariance(4).isApprox(expected, 1e-12));
}

TEST(EkfSlam, GatingRejectsAnInconsistentAssociation) {
  EkfSlam ekf = correlated_filter(EkfConfig{});
  const Snapshot before(ekf);
  // Landmark 1 predicted near (1.3, 0.2, 0.3) in the base frame; 1.5 m away is beyond the gate.
  const Eigen::Vector3d z =
      ekf::observe(ekf.T_map_base(), ekf.landmark_position(1)) + Eigen::Vector3d(1.5, 0.0, 0.0);
  const EkfFrameResult r = ekf.update(3 * kSecond, {base_measurement(1, z)});
  ASSERT_EQ(r.outcomes.size(), 1u);
  EXPECT_EQ(r.outcomes[0].status, MeasurementStatus::kGated);
  EXPECT_GT(r.outcomes[0].mahalanobis2, EkfConfig{}.gate_chi2);
  EXPECT_EQ(ekf.counters().gated, 1u);
  before.expect_same(ekf);
}

TEST(EkfSlam, BadOdometryAndStampsThrowAndLeaveTheState) {
  EkfSlam ekf = correlated_filter(EkfConfig{});
  const Snapshot before(ekf);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Isometry3d u = Eigen::Isometry3d::Identity();
  u.translation().x() = nan;
  EXPECT_THROW(ekf.predict(u, 3 * kSecond), std::invalid_argument);
  u.translation().x() = inf;
  EXPECT_THROW(ekf.predict(u, 3 * kSecond), std::invalid_argument);
  u = Eigen::Isometry3d::Identity();
  u.linear() *= 2.0;
  EXPECT_THROW(ekf.predict(u, 3 * kSecond), std::invalid_argument);
  EXPECT_THROW(ekf.predict(Eigen::Isometry3d::Identity(), kSecond), std::invalid_argument);
  const LandmarkMeasurement m = base_measurement(1, {1.3, 0.2, 0.3});
  EXPECT_THROW(ekf.update(kSecond, {m}), std::invalid_argument);
  EXPECT_THROW(ekf.add_landmarks(kSecond, {base_measurement(9, {1.0, 0.0, 0.0})}),
               std::invalid_argument);
  before.expect_same(ekf);
  EXPECT_EQ(ekf.counters().predictions, 2u);
}

TEST(EkfSlam, BadMeasurementsAreRejectedCountedAndLeaveTheState) {
  EkfSlam ekf = correlated_filter(EkfConfig{});
  const Snapshot before(ekf);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<LandmarkMeasurement> bad(5, base_measurement(1, {1.3, 0.2, 0.3}));
  bad[0].position.y() = nan;
  bad[1].position.z() = std::numeric_limits<double>::infinity();
  bad[2].covariance(1, 1) = nan;
  bad[3].n_points = 0;
  bad[4].covariance(0, 0) = -0.5;  // not positive semi-definite
  const EkfFrameResult r = ekf.update(3 * kSecond, bad);
  for (const MeasurementOutcome& o : r.outcomes) EXPECT_EQ(o.status, MeasurementStatus::kInvalid);
  EXPECT_EQ(ekf.counters().invalid, 5u);
  const EkfFrameResult unknown = ekf.update(3 * kSecond, {base_measurement(99, {1.0, 0.0, 0.0})});
  EXPECT_EQ(unknown.outcomes.at(0).status, MeasurementStatus::kUnknownLandmark);
  EXPECT_EQ(ekf.counters().unknown, 1u);
  const EkfFrameResult again =
      ekf.add_landmarks(3 * kSecond, {base_measurement(2, {1.0, 0.0, 0.0})});
  EXPECT_EQ(again.outcomes.at(0).status, MeasurementStatus::kDuplicate);
  bad[0].landmark_id = 50;
  const LandmarkMeasurement overflowing = base_measurement(51, {1.0, 0.0, 1e160});  // depth^2 = inf
  const EkfFrameResult bad_new = ekf.add_landmarks(3 * kSecond, {bad[0], overflowing});
  EXPECT_EQ(bad_new.outcomes.at(0).status, MeasurementStatus::kInvalid);
  EXPECT_EQ(bad_new.outcomes.at(1).status, MeasurementStatus::kInvalid);
  before.expect_same(ekf);
  EXPECT_THROW(ekf.landmark_position(99), std::out_of_range);
}

}  // namespace
}  // namespace signature_slam
