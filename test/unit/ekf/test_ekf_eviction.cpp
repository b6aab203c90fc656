// EkfSlam's bounded state: landmarks unseen too long leave and re-enter under the same id; at the
// cap the least recently seen landmark leaves and the rest of the joint covariance is kept.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ekf_fixtures.hpp"

namespace signature_slam {
namespace {

using test::base_measurement;
using test::kSecond;
using test::Snapshot;

TEST(EkfSlam, LongUnseenLandmarksLeaveAndReEnterByTheSameId) {
  EkfConfig cfg;
  cfg.eviction_age_s = 5.0;
  EkfSlam ekf(cfg);
  ekf.add_landmarks(0,
                    {base_measurement(1, {2.0, 0.5, 0.3}), base_measurement(2, {3.0, -1.0, 0.6})});
  EkfFrameResult r;
  for (int k = 1; k <= 5; ++k) {
    ekf.predict(Eigen::Isometry3d::Identity(), k * kSecond);
    r = ekf.update(k * kSecond, {base_measurement(2, {3.0, -1.0, 0.6})});
    EXPECT_TRUE(r.evicted.empty()) << k;  // landmark 1 unseen for 5 s, not more
  }
  ekf.predict(Eigen::Isometry3d::Identity(), 5 * kSecond + 1);
  r = ekf.update(5 * kSecond + 1, {base_measurement(2, {3.0, -1.0, 0.6})});
  ASSERT_EQ(r.evicted, std::vector<std::uint64_t>{1});
  EXPECT_FALSE(ekf.has_landmark(1));
  EXPECT_EQ(ekf.state_dimension(), 3 + 3);
  r = ekf.update(7 * kSecond, {base_measurement(1, {2.0, 0.5, 0.3})});
  EXPECT_EQ(r.outcomes.at(0).status, MeasurementStatus::kReinserted);
  EXPECT_TRUE(ekf.has_landmark(1));
  EXPECT_EQ(ekf.counters().evicted, 1u);
  EXPECT_EQ(ekf.counters().reinserted, 1u);
}

// An evicted landmark keeps the estimate of the frame it left in: the same calls on a filter that
// keeps it in the state give its position and marginal covariance after that frame's update.
// Landmark 1 is seen once more after the start, so that it is correlated with the pose and each
// update of landmark 2 moves it; it is last seen at 1 s and leaves at 7 s.
void drive_seeing_landmark_two(EkfSlam& ekf, int last_update) {
  const Eigen::Isometry3d step(Eigen::Translation3d(0.1, 0.0, 0.0));
  ekf.add_landmarks(0,
                    {base_measurement(1, {2.0, 0.5, 0.3}), base_measurement(2, {3.0, -1.0, 0.6})});
  for (int k = 1; k <= 7; ++k) {
    ekf.predict(step, k * kSecond);
    std::vector<LandmarkMeasurement> seen = {base_measurement(2, {2.95 - 0.1 * k, -1.0, 0.6})};
    if (k == 1) seen.push_back(base_measurement(1, {1.9, 0.5, 0.3}));
    if (k <= last_update) ekf.update(k * kSecond, seen);
  }
}

TEST(EkfSlam, AnEvictedLandmarkKeepsItsEstimateOfTheFrameItLeft) {
  EkfConfig evicting;
  evicting.eviction_age_s = 5.5;
  EkfConfig keeping = evicting;
  keeping.eviction_age_s = 100.0;
  EkfSlam a(evicting), b(keeping), before_last(keeping);
  drive_seeing_landmark_two(a, 7);
  drive_seeing_landmark_two(b, 7);
  drive_seeing_landmark_two(before_last, 6);
  ASSERT_FALSE(a.has_landmark(1));
  ASSERT_TRUE(b.has_landmark(1));
  EXPECT_TRUE(a.landmark_position(1).isApprox(b.landmark_position(1), 1e-12));
  EXPECT_TRUE(a.landmark_covariance(1).isApprox(b.landmark_covariance(1), 1e-12));
  // The last update moved it, so this is not the estimate of an earlier frame.
  EXPECT_GT((before_last.landmark_position(1) - a.landmark_position(1)).norm(), 1e-6);
}

// The robot stands at the origin; odometry claims it drove 1 m along x. A landmark seen before
// the drift re-enters from its stored estimate (evicted, or of an earlier session) and pulls the
// pose back: with prior variance Pl, pose variance Pp and noise R on x, the pose moves back by
// Pp / (Pp + Pl + R) of the error, nearly all of it here: odometry noise 0.4 m per metre gives
// Pp ~ 0.4^2 (the 1 m innovation passes the gate: 1 / 0.16 = 6.25 < 11.345), Pl and R ~ 0.01^2.
EkfConfig reentry_config() {
  EkfConfig cfg;
  cfg.odom_trans_per_m = 0.4;
  cfg.eviction_age_s = 5.0;
  cfg.meas_view_share = 0.0;
  return cfg;
}

LandmarkMeasurement precise(std::uint64_t id, const Eigen::Vector3d& z) {
  LandmarkMeasurement m = base_measurement(id, z);
  m.covariance = 1e-4 * Eigen::Matrix3d::Identity();
  return m;
}

// One odometry increment of 1 m at 6 s (one increment: its variance is (0.4 m)^2).
void drive_one_metre(EkfSlam& ekf) {
  ekf.predict(Eigen::Isometry3d(Eigen::Translation3d(1.0, 0, 0)), 6 * kSecond);
}

TEST(EkfSlam, AnEvictedLandmarkReEntersWithItsEstimateAndCorrectsThePose) {
  EkfSlam ekf(reentry_config());
  ekf.add_landmarks(0, {precise(1, {2.0, 0.5, 0.3})});
  const Eigen::Vector3d stored = ekf.landmark_position(1);
  drive_one_metre(ekf);
  EkfFrameResult r = ekf.add_landmarks(6 * kSecond + 1, {precise(2, {1.0, -1.0, 0.2})});
  ASSERT_EQ(r.evicted, std::vector<std::uint64_t>{1});
  EXPECT_TRUE(ekf.knows_landmark(1));
  const double before = ekf.T_map_base().translation().x();
  r = ekf.update(7 * kSecond, {precise(1, {2.0, 0.5, 0.3})});
  EXPECT_EQ(r.outcomes.at(0).status, MeasurementStatus::kReinserted);
  EXPECT_LT(std::abs(ekf.T_map_base().translation().x()), 0.5 * std::abs(before));
  EXPECT_LT((ekf.landmark_position(1) - stored).norm(), 0.05);
  EXPECT_EQ(ekf.counters().reinserted, 1u);
}

TEST(EkfSlam, ALandmarkOfAnEarlierSessionRelocalises) {
  EkfSlam ekf(reentry_config());
  drive_one_metre(ekf);
  ekf.add_known_landmark(9, {2.0, 0.5, 0.3}, 1e-4 * Eigen::Matrix3d::Identity());
  EXPECT_FALSE(ekf.has_landmark(9));
  EXPECT_TRUE(ekf.knows_landmark(9));
  const EkfFrameResult r = ekf.update(7 * kSecond, {precise(9, {2.0, 0.5, 0.3})});
  EXPECT_EQ(r.outcomes.at(0).status, MeasurementStatus::kReinserted);
  EXPECT_LT(std::abs(ekf.T_map_base().translation().x()), 0.5);
  EXPECT_TRUE(ekf.has_landmark(9));
}

// A stored landmark enters physically uncorrelated with the pose. In the filter's invariant
// coordinates that makes it correlated with the rotation error (rho_m = dm - A phi, A =
// rotation_action(m)); mapped back to physical coordinates the joint covariance is block-diagonal,
// with the stored block. A gated first match leaves the landmark in the state as it entered.
TEST(EkfSlam, AKnownLandmarkEntersUncorrelatedInPhysicalCoordinates) {
  for (const char* model : {"planar", "6dof"}) {
    EkfConfig cfg = reentry_config();
    cfg.pose_model = model;
    EkfSlam ekf(cfg);
    ekf.predict(ekf::planar_pose(1.0, 0.2, 0.5), 6 * kSecond);  // some heading uncertainty
    const Eigen::Matrix3d C = Eigen::Vector3d(1e-4, 2e-4, 3e-4).asDiagonal();
    const Eigen::Vector3d m(2.0, 0.5, 0.3);
    ekf.add_known_landmark(9, m, C);
    const Eigen::Vector3d far = ekf::observe(ekf.T_map_base(), m) + Eigen::Vector3d(5.0, 0, 0);
    const EkfFrameResult r = ekf.update(7 * kSecond, {precise(9, far)});
    ASSERT_EQ(r.outcomes.at(0).status, MeasurementStatus::kGated) << model;
    ASSERT_TRUE(ekf.has_landmark(9));
    const PoseModel pm = ekf.pose_model();
    const Eigen::Index p = ekf::pose_dim(pm);
    const Eigen::Index rot = ekf::rotation_dim(pm);
    Eigen::MatrixXd to_physical = Eigen::MatrixXd::Identity(p + 3, p + 3);
    to_physical.topLeftCorner(p, p) = ekf::physical_pose_jacobian(pm, ekf.T_map_base());
    to_physical.block(p, p - rot, 3, rot) = ekf::rotation_action(pm, m);
    const Eigen::MatrixXd physical = to_physical * ekf.error_covariance() * to_physical.transpose();
    EXPECT_LT((physical.bottomRightCorner(3, 3) - C).cwiseAbs().maxCoeff(), 1e-15) << model;
    EXPECT_LT(physical.topRightCorner(p, 3).cwiseAbs().maxCoeff(), 1e-15) << model;
    EXPECT_GT(ekf.error_covariance().topRightCorner(p, 3).cwiseAbs().maxCoeff(), 1e-4) << model;
    EXPECT_TRUE(physical.topLeftCorner(p, p).isApprox(ekf.pose_covariance(), 1e-12)) << model;
    EXPECT_TRUE(ekf.landmark_covariance(9).isApprox(C, 1e-12)) << model;
    EXPECT_EQ(ekf.landmark_position(9), m);
  }
}

TEST(EkfSlam, BadKnownLandmarksAreRefusedAndLeaveTheStateUnchanged) {
  EkfSlam ekf(reentry_config());
  ekf.add_landmarks(0, {precise(1, {2.0, 0.5, 0.3})});
  const Snapshot before(ekf);
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  EXPECT_THROW(ekf.add_known_landmark(1, {1, 0, 0}, I), std::invalid_argument);  // in the state
  EXPECT_THROW(ekf.add_known_landmark(2, {std::nan(""), 0, 0}, I), std::invalid_argument);
  EXPECT_THROW(ekf.add_known_landmark(2, {1, 0, 0}, -I), std::invalid_argument);
  Eigen::Matrix3d skew = I;
  skew(0, 1) = 0.5;
  EXPECT_THROW(ekf.add_known_landmark(2, {1, 0, 0}, skew), std::invalid_argument);
  ekf.add_known_landmark(2, {1, 0, 0}, I);
  EXPECT_THROW(ekf.add_known_landmark(2, {1, 0, 0}, I), std::invalid_argument);  // dormant
  before.expect_same(ekf);
}

// The 3 x 3 block of P between landmarks a and b, the landmarks ordered as `ids`.
Eigen::Matrix3d block_of(const Eigen::MatrixXd& P, const std::vector<std::uint64_t>& ids,
                         std::uint64_t a, std::uint64_t b) {
  const auto slot = [&](std::uint64_t id) {
    return 3 + 3 * static_cast<Eigen::Index>(std::find(ids.begin(), ids.end(), id) - ids.begin());
  };
  return P.block<3, 3>(slot(a), slot(b));
}

LandmarkMeasurement predicted(const EkfSlam& ekf, std::uint64_t id) {
  return base_measurement(id, ekf::observe(ekf.T_map_base(), ekf.landmark_position(id)));
}

// At the cap the least recently seen landmark leaves; the rest of the joint covariance is kept
// exactly (the last slot moves into the freed one).
// A relocalisation moves the robot: the pose and its covariance are the given ones exactly, every
// landmark leaves the state keeping its estimate and physical covariance, and re-enters at its
// next match. Bad input throws and changes nothing.
TEST(EkfSlam, AResetPoseMakesTheLandmarksDormantAndSetsTheCovariance) {
  for (const char* model : {"planar", "6dof"}) {
    EkfConfig cfg = reentry_config();
    cfg.pose_model = model;
    EkfSlam ekf = test::correlated_filter(cfg);
    const Eigen::Matrix3d C2 = ekf.landmark_covariance(2);
    const Eigen::Vector3d m2 = ekf.landmark_position(2);
    const Eigen::Index p = ekf::pose_dim(ekf.pose_model());
    const Eigen::MatrixXd bad_size = Eigen::MatrixXd::Identity(p + 1, p + 1);
    Eigen::MatrixXd indefinite = Eigen::MatrixXd::Identity(p, p);
    indefinite(0, 0) = -0.01;
    Eigen::Isometry3d skewed = ekf::planar_pose(1.0, 2.0, 0.3);
    skewed.linear()(0, 1) += 0.2;
    const test::Snapshot before(ekf);
    EXPECT_THROW(ekf.reset_pose(ekf::planar_pose(1, 2, 0.3), bad_size), std::invalid_argument);
    EXPECT_THROW(ekf.reset_pose(ekf::planar_pose(1, 2, 0.3), indefinite), std::invalid_argument);
    EXPECT_THROW(ekf.reset_pose(skewed, Eigen::MatrixXd::Identity(p, p)), std::invalid_argument);
    before.expect_same(ekf);

    Eigen::MatrixXd P = 1e-3 * Eigen::MatrixXd::Identity(p, p);
    P(0, 1) = P(1, 0) = 4e-4;
    const Eigen::Isometry3d T = ekf::planar_pose(-3.0, 1.5, 2.5);
    ekf.reset_pose(T, P);
    EXPECT_TRUE(ekf.T_map_base().isApprox(T, 1e-12)) << model;
    EXPECT_EQ(ekf.state_dimension(), p);
    EXPECT_EQ(ekf.error_covariance(), P);
    EXPECT_FALSE(ekf.has_landmark(2));
    EXPECT_TRUE(ekf.knows_landmark(2));
    // Observed again from the new pose where it is: it re-enters with its estimate and physical
    // covariance (then updated by the measurement, which can only shrink it).
    const EkfFrameResult r = ekf.update(3 * kSecond, {precise(2, ekf::observe(T, m2))});
    EXPECT_EQ(r.outcomes.at(0).status, MeasurementStatus::kReinserted) << model;
    EXPECT_LT(ekf.landmark_covariance(2).trace(), C2.trace()) << model;
    EXPECT_LT((ekf.landmark_position(2) - m2).norm(), 1e-9) << model;
  }
}

TEST(EkfSlam, CapEvictsTheLeastRecentlySeenAndKeepsTheRest) {
  EkfConfig cfg;
  cfg.max_active_landmarks = 4;
  EkfSlam ekf(cfg);
  for (std::uint64_t id = 1; id <= 4; ++id) {
    const StampNs t = static_cast<StampNs>(id) * kSecond;
    ekf.predict(ekf::planar_pose(0.3, 0.05, 0.1), t);
    ekf.add_landmarks(t, {base_measurement(id, {2.0, 0.3 * static_cast<double>(id), 0.3})});
  }
  const Snapshot before(ekf);
  const EkfFrameResult r = ekf.add_landmarks(5 * kSecond, {base_measurement(5, {2.0, 0.0, 0.5})});
  EXPECT_EQ(r.outcomes.at(0).status, MeasurementStatus::kAdded);
  ASSERT_EQ(r.evicted, std::vector<std::uint64_t>{1});
  EXPECT_EQ(ekf.landmark_ids(), (std::vector<std::uint64_t>{4, 2, 3, 5}));
  const Eigen::MatrixXd P = ekf.error_covariance();
  for (std::uint64_t a : {2u, 3u, 4u}) {
    for (std::uint64_t b : {2u, 3u, 4u}) {
      EXPECT_EQ(block_of(P, ekf.landmark_ids(), a, b), block_of(before.P, before.ids, a, b));
    }
    EXPECT_EQ(ekf.landmark_position(a), before.positions[a - 1]);
  }
  EXPECT_EQ(ekf.error_covariance().topLeftCorner(3, 3), before.P.topLeftCorner(3, 3));
  // Every landmark seen at this stamp: no room for another one.
  ekf.update(5 * kSecond, {predicted(ekf, 2), predicted(ekf, 3), predicted(ekf, 4)});
  const EkfFrameResult none =
      ekf.add_landmarks(5 * kSecond, {base_measurement(6, {1.0, 0.0, 0.2})});
  EXPECT_EQ(none.outcomes.at(0).status, MeasurementStatus::kStateFull);
  EXPECT_EQ(ekf.counters().state_full, 1u);
  EXPECT_FALSE(ekf.has_landmark(6));
}

}  // namespace
}  // namespace signature_slam
