// EkfSlam::association_covariance against the filter's own gate: the Mahalanobis distance of a
// pair's offset under the covariance it returns must be the one the update then reports, for a
// landmark in the state (correlated with the pose), a dormant one of an earlier session, and in
// both pose models.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "ekf_fixtures.hpp"

namespace signature_slam {
namespace {

using test::base_measurement;
using test::kSecond;

// The squared Mahalanobis distance of the measurement's map position from `landmark` under C.
double mahalanobis2(const EkfSlam& ekf, const LandmarkMeasurement& m,
                    const Eigen::Vector3d& landmark, const Eigen::Matrix3d& C) {
  const Eigen::Vector3d offset = ekf.T_map_base() * m.position - landmark;
  return offset.dot(C.llt().solve(offset));
}

TEST(EkfAssociation, InStateCovarianceIsTheUpdatesInnovationCovariance) {
  for (const char* model : {"planar", "6dof"}) {
    EkfConfig cfg;
    cfg.pose_model = model;
    EkfSlam ekf = test::correlated_filter(cfg);
    const LandmarkMeasurement m =
        base_measurement(2, ekf::observe(ekf.T_map_base(), {3.05, -0.97, 0.62}));
    const std::optional<Eigen::Matrix3d> C = ekf.association_covariance(m);
    ASSERT_TRUE(C.has_value()) << model;
    EXPECT_TRUE(C->isApprox(C->transpose(), 1e-12)) << model;
    const double expected = mahalanobis2(ekf, m, ekf.landmark_position(2), *C);
    const EkfFrameResult r = ekf.update(3 * kSecond, {m});
    EXPECT_NEAR(r.outcomes.at(0).mahalanobis2, expected, 1e-9 * (1.0 + expected)) << model;
    // The pose's uncertainty widens it beyond the measurement noise and the landmark's own.
    EXPECT_GT(C->trace(), m.covariance.trace() * cfg.meas_view_share) << model;
  }
}

TEST(EkfAssociation, DormantCovarianceIsTheReEntrysInnovationCovariance) {
  for (const char* model : {"planar", "6dof"}) {
    EkfConfig cfg;
    cfg.pose_model = model;
    EkfSlam ekf = test::correlated_filter(cfg);
    const Eigen::Vector3d stored(2.5, 1.5, 0.4);
    const Eigen::Matrix3d stored_cov = 4e-4 * Eigen::Matrix3d::Identity();
    const LandmarkMeasurement m =
        base_measurement(9, ekf::observe(ekf.T_map_base(), {2.55, 1.45, 0.4}));
    // Unknown: nothing; the explicit form still gives the covariance it would enter with.
    EXPECT_FALSE(ekf.association_covariance(m).has_value()) << model;
    const std::optional<Eigen::Matrix3d> before = ekf.association_covariance(m, stored, stored_cov);
    ASSERT_TRUE(before.has_value()) << model;
    ekf.add_known_landmark(9, stored, stored_cov);
    const std::optional<Eigen::Matrix3d> C = ekf.association_covariance(m);
    ASSERT_TRUE(C.has_value()) << model;
    EXPECT_TRUE(C->isApprox(*before, 1e-12)) << model;
    const double expected = mahalanobis2(ekf, m, stored, *C);
    const EkfFrameResult r = ekf.update(3 * kSecond, {m});
    ASSERT_EQ(r.outcomes.at(0).status, MeasurementStatus::kReinserted) << model;
    EXPECT_NEAR(r.outcomes.at(0).mahalanobis2, expected, 1e-9 * (1.0 + expected)) << model;
  }
}

TEST(EkfAssociation, ARefusedMeasurementHasNoCovariance) {
  EkfSlam ekf = test::correlated_filter(EkfConfig{});
  LandmarkMeasurement m = base_measurement(1, {1.0, 0.0, 0.0});
  m.n_points = 0;
  EXPECT_FALSE(ekf.association_covariance(m).has_value());
}

}  // namespace
}  // namespace signature_slam
