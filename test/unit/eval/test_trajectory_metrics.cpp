// Trajectory accuracy: alignment recovering a known transform, ATE of known offsets, stamp
// association within and outside the tolerance, RPE of a known drift, and refused input.
#include <gtest/gtest.h>

#include <cmath>

#include "signature_slam/common/config.hpp"
#include "signature_slam/eval/trajectory_metrics.hpp"

namespace signature_slam {
namespace {

constexpr StampNs kStart = 1305031102160407000;  // an epoch-sized stamp, as in the TUM files
constexpr StampNs kFrame = 100000000;            // ns, 10 Hz

Eigen::Isometry3d pose(const Eigen::Vector3d& t, double yaw = 0.0) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  out.translation() = t;
  return out;
}

// A 3-D path that is neither straight nor planar, turning as it goes.
Trajectory wavy_path(std::size_t n) {
  Trajectory out;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = 0.1 * static_cast<double>(i);
    out.push_back({kStart + static_cast<StampNs>(i) * kFrame,
                   pose({std::cos(s), 2.0 * std::sin(s), 0.3 * s * s}, 0.5 * s)});
  }
  return out;
}

Trajectory moved(const Trajectory& trajectory, const Similarity& g) {
  Trajectory out = trajectory;
  for (auto& p : out) p.pose = g.apply(p.pose);
  return out;
}

Similarity some_similarity(double scale) {
  Similarity g;
  g.rotation = Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  g.translation = Eigen::Vector3d(3.0, -1.0, 0.25);
  g.scale = scale;
  return g;
}

TEST(TrajectoryMetrics, RigidlyMovedCopyHasZeroErrorAndTheInverseTransform) {
  const Trajectory reference = wavy_path(60);
  const Similarity g = some_similarity(1.0);
  const TrajectoryEvaluation e =
      evaluate_trajectory(reference, moved(reference, g), EvaluationOptions{});
  EXPECT_EQ(e.ate.size(), 60u);
  EXPECT_LT(e.ate_stats.max, 1e-12);
  EXPECT_LT(e.rpe_stats.max, 1e-12);
  EXPECT_EQ(e.rpe_stats.count, 59u);
  // est = g(ref), so the alignment est -> ref is g^-1: R^T, -R^T t.
  EXPECT_TRUE(e.alignment.rotation.isApprox(g.rotation.transpose(), 1e-12));
  EXPECT_TRUE(e.alignment.translation.isApprox(-(g.rotation.transpose() * g.translation), 1e-12));
  EXPECT_EQ(e.alignment.scale, 1.0);
}

TEST(TrajectoryMetrics, Sim3RecoversTheScaleThatSe3Cannot) {
  const Trajectory reference = wavy_path(60);
  const Trajectory estimate = moved(reference, some_similarity(2.5));
  EvaluationOptions options;
  options.alignment = Alignment::kSim3;
  const TrajectoryEvaluation sim3 = evaluate_trajectory(reference, estimate, options);
  EXPECT_NEAR(sim3.alignment.scale, 1.0 / 2.5, 1e-12);
  EXPECT_LT(sim3.ate_stats.max, 1e-11);
  EXPECT_LT(sim3.rpe_stats.max, 1e-11);
  const TrajectoryEvaluation se3 = evaluate_trajectory(reference, estimate, EvaluationOptions{});
  EXPECT_GT(se3.ate_stats.rmse, 0.1);
}

TEST(TrajectoryMetrics, KnownOffsetsGiveTheirStatistics) {
  // Unaligned: errors are the offset lengths 1, 2, 2, 3, 4 (m).
  const Trajectory reference = wavy_path(5);
  Trajectory estimate = reference;
  const double lengths[5] = {1.0, 2.0, 2.0, 3.0, 4.0};
  const Eigen::Vector3d direction = Eigen::Vector3d(2, -1, 2) / 3.0;
  for (std::size_t i = 0; i < 5; ++i) estimate[i].pose.translation() += lengths[i] * direction;
  EvaluationOptions options;
  options.alignment = Alignment::kNone;
  const ErrorStats s = evaluate_trajectory(reference, estimate, options).ate_stats;
  EXPECT_NEAR(s.rmse, std::sqrt(34.0 / 5.0), 1e-12);
  EXPECT_NEAR(s.mean, 2.4, 1e-12);
  EXPECT_NEAR(s.median, 2.0, 1e-12);
  EXPECT_NEAR(s.std, std::sqrt(34.0 / 5.0 - 2.4 * 2.4), 1e-12);
  EXPECT_NEAR(s.min, 1.0, 1e-12);
  EXPECT_NEAR(s.max, 4.0, 1e-12);
  EXPECT_DOUBLE_EQ(error_stats({1.0, 4.0, 2.0, 3.0}).median, 2.5);
}

TEST(TrajectoryMetrics, OffsetsUncorrelatedWithThePathSurviveAlignment) {
  // Box corners moved by +-d along u with the parity sign sx*sy*sz: the offsets have zero mean
  // and zero cross covariance with the positions, so the best alignment is the identity and
  // every error is d.
  const double d = 0.05;
  const Eigen::Vector3d u = Eigen::Vector3d(1, 2, 2) / 3.0;
  Trajectory reference, estimate;
  for (int k = 0; k < 8; ++k) {
    const double sx = (k & 1) ? 1 : -1, sy = (k & 2) ? 1 : -1, sz = (k & 4) ? 1 : -1;
    const Eigen::Vector3d r(2.0 * sx, 1.0 * sy, 0.5 * sz);
    reference.push_back({kStart + k * kFrame, pose(r)});
    estimate.push_back({kStart + k * kFrame, pose(r + d * sx * sy * sz * u)});
  }
  const TrajectoryEvaluation e = evaluate_trajectory(reference, estimate, EvaluationOptions{});
  EXPECT_TRUE(e.alignment.rotation.isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  EXPECT_LT(e.alignment.translation.norm(), 1e-12);
  EXPECT_NEAR(e.ate_stats.rmse, d, 1e-12);
  EXPECT_NEAR(e.ate_stats.std, 0.0, 1e-12);
}

Trajectory shifted(const Trajectory& trajectory, StampNs shift) {
  Trajectory out = trajectory;
  for (auto& p : out) p.stamp_ns += shift;
  return out;
}

TEST(TrajectoryMetrics, StampsAssociateWithinTheToleranceOnly) {
  const Trajectory reference = wavy_path(20);
  EXPECT_EQ(associate(reference, shifted(reference, 9900000), 0.01).estimate.size(), 20u);
  EXPECT_EQ(associate(reference, shifted(reference, -9900000), 0.01).estimate.size(), 20u);
  EXPECT_THROW(associate(reference, shifted(reference, 10100000), 0.01), TrajectoryEvaluationError);
  EXPECT_EQ(associate(reference, shifted(reference, 10100000), 0.0102).estimate.size(), 20u);
  // Half the estimate shifted out of tolerance: only the other half pairs.
  Trajectory estimate = reference;
  for (std::size_t i = 10; i < 20; ++i) estimate[i].stamp_ns += 20000000;
  const PosePairs pairs = associate(reference, estimate, 0.01);
  ASSERT_EQ(pairs.estimate.size(), 10u);
  for (std::size_t k = 0; k < 10; ++k)
    EXPECT_EQ(pairs.reference[k].stamp_ns, reference[k].stamp_ns);
}

TEST(TrajectoryMetrics, NearestStampWinsAndTheEarlierOnATie) {
  // Stamps 0.25 s apart from 1 s, so that halfway (0.125 s off each) is an exact tie in doubles.
  Trajectory reference = wavy_path(10);
  for (std::size_t i = 0; i < reference.size(); ++i)
    reference[i].stamp_ns = 1000000000 + static_cast<StampNs>(i) * 250000000;
  Trajectory estimate = {reference[3], reference[6]};
  estimate[0].stamp_ns = reference[3].stamp_ns + 100000000;  // 0.1 s after 3, 0.15 s before 4
  estimate[1].stamp_ns = reference[6].stamp_ns + 125000000;  // halfway between 6 and 7
  const PosePairs pairs = associate(reference, estimate, 0.2);
  ASSERT_EQ(pairs.reference.size(), 2u);
  EXPECT_EQ(pairs.reference[0].stamp_ns, reference[3].stamp_ns);
  EXPECT_EQ(pairs.reference[1].stamp_ns, reference[6].stamp_ns);
  estimate[0].stamp_ns = reference[3].stamp_ns + 150000000;  // now nearer 4
  EXPECT_EQ(associate(reference, estimate, 0.2).reference[0].stamp_ns, reference[4].stamp_ns);
}

TEST(TrajectoryMetrics, TheShorterTrajectoryIsTheOnePaired) {
  // A reference at 10 Hz against an estimate at 40 Hz: each reference pose finds one estimate
  // pose; the other way round, one reference pose serves several estimate poses (as evo).
  const Trajectory slow = wavy_path(10);
  Trajectory fast;
  for (StampNs t = slow.front().stamp_ns; t <= slow.back().stamp_ns; t += kFrame / 4)
    fast.push_back({t, pose(Eigen::Vector3d::Zero())});
  EXPECT_EQ(associate(slow, fast, 0.01).reference.size(), 10u);
  const PosePairs reversed = associate(fast, slow, 0.01);
  ASSERT_EQ(reversed.reference.size(), 10u);
  for (std::size_t k = 0; k < 10; ++k)
    EXPECT_EQ(reversed.reference[k].stamp_ns, reversed.estimate[k].stamp_ns);
  EXPECT_EQ(associate(fast, slow, 0.05).reference.size(), 10u);
  EXPECT_EQ(associate(slow, fast, 0.05).reference.size(), 10u);
}

// Constant body-frame velocity, v dt forward and theta of yaw per frame; the estimate moves
// (1 + drift) times as far each frame with the same turn.
Trajectory arc(std::size_t n, double step, double theta) {
  Trajectory out;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < n; ++i) {
    out.push_back({kStart + static_cast<StampNs>(i) * kFrame, T});
    T = T * pose({step, 0.0, 0.0}, theta);
  }
  return out;
}

// |translation of (Q_i^-1 Q_j)^-1 (P_i^-1 P_j)| = drift * |sum_k Rz(k theta) e_x| * step
// = drift * step * |sin(delta theta / 2) / sin(theta / 2)| for a step of delta frames.
double arc_rpe(double drift, double step, double theta, int delta) {
  return drift * step * std::abs(std::sin(delta * theta / 2.0) / std::sin(theta / 2.0));
}

TEST(TrajectoryMetrics, RpeOfAConstantDriftInFramesMetresAndSeconds) {
  const double step = 0.1, theta = 0.05, drift = 0.25;
  const Trajectory reference = arc(41, step, theta);
  const Trajectory estimate = moved(arc(41, step * (1.0 + drift), theta), some_similarity(1.0));
  EvaluationOptions options;
  options.delta = 4;
  TrajectoryEvaluation e = evaluate_trajectory(reference, estimate, options);
  EXPECT_EQ(e.rpe_stats.count, 10u);
  EXPECT_NEAR(e.rpe_stats.rmse, arc_rpe(drift, step, theta, 4), 1e-12);
  EXPECT_NEAR(e.rpe_stats.std, 0.0, 1e-12);
  options.alignment = Alignment::kNone;  // a rigid alignment does not change the RPE
  EXPECT_NEAR(evaluate_trajectory(reference, estimate, options).rpe_stats.rmse, e.rpe_stats.rmse,
              1e-12);
  // Metres along the estimate: 3.5 frames' travel, so every 4th frame again.
  options.delta = 3.5 * step * (1.0 + drift);
  options.delta_unit = DeltaUnit::kMetres;
  e = evaluate_trajectory(reference, estimate, options);
  EXPECT_EQ(e.rpe_stats.count, 10u);
  EXPECT_NEAR(e.rpe_stats.rmse, arc_rpe(drift, step, theta, 4), 1e-12);
  // Seconds: 0.35 s at 10 Hz is every 4th frame too; 0.25 s every 3rd.
  options.delta = 0.35;
  options.delta_unit = DeltaUnit::kSeconds;
  EXPECT_NEAR(evaluate_trajectory(reference, estimate, options).rpe_stats.rmse,
              arc_rpe(drift, step, theta, 4), 1e-12);
  options.delta = 0.25;
  e = evaluate_trajectory(reference, estimate, options);
  EXPECT_EQ(e.rpe_stats.count, 13u);
  EXPECT_NEAR(e.rpe_stats.rmse, arc_rpe(drift, step, theta, 3), 1e-12);
}

TEST(TrajectoryMetrics, RpeStepsAreConsecutiveAndDisjoint) {
  const Trajectory path = arc(10, 0.1, 0.0);
  using Steps = std::vector<std::pair<std::size_t, std::size_t>>;
  EXPECT_EQ(rpe_index_pairs(path, 3, DeltaUnit::kFrames), (Steps{{0, 3}, {3, 6}, {6, 9}}));
  EXPECT_EQ(rpe_index_pairs(path, 0.25, DeltaUnit::kMetres), (Steps{{0, 3}, {3, 6}, {6, 9}}));
  EXPECT_THROW(rpe_index_pairs(path, 10, DeltaUnit::kFrames), TrajectoryEvaluationError);
  EXPECT_THROW(rpe_index_pairs(path, 1.5, DeltaUnit::kFrames), ConfigError);
}

std::string error_of(const Trajectory& reference, const Trajectory& estimate,
                     const EvaluationOptions& options = {}) {
  try {
    evaluate_trajectory(reference, estimate, options);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(TrajectoryMetrics, BadInputIsRefusedWithAReason) {
  const Trajectory path = wavy_path(10);
  EXPECT_NE(error_of(path, shifted(path, 50000000)).find("within 0.01 s"), std::string::npos);
  EXPECT_NE(error_of(path, Trajectory(path.begin(), path.begin() + 2)).find("at least 3 pairs"),
            std::string::npos);
  EXPECT_NE(error_of(arc(10, 0.1, 0.0), arc(10, 0.1, 0.0)).find("degenerate"), std::string::npos);
  EXPECT_NE(error_of(path, {}).find("estimate trajectory has no poses"), std::string::npos);
  EXPECT_NE(error_of({}, path).find("reference trajectory has no poses"), std::string::npos);
  Trajectory still = path;
  for (auto& p : still) p.pose.translation().setConstant(1.0);
  EXPECT_NE(error_of(path, still).find("degenerate"), std::string::npos);
  Trajectory unsorted = path;
  std::swap(unsorted[2].stamp_ns, unsorted[3].stamp_ns);
  EXPECT_NE(error_of(path, unsorted).find("not in order"), std::string::npos);
  EvaluationOptions options;
  options.delta = 0;
  EXPECT_NE(error_of(path, path, options).find("delta"), std::string::npos);
  options = {};
  options.max_diff_s = -1;
  EXPECT_NE(error_of(path, path, options).find("max_diff_s"), std::string::npos);
  EXPECT_THROW(parse_alignment("se2"), std::invalid_argument);
  EXPECT_THROW(parse_delta_unit("f"), std::invalid_argument);
  EXPECT_THROW(error_stats({}), std::invalid_argument);
}

}  // namespace
}  // namespace signature_slam
