// EKF-SLAM on the simulated loop (ekf_sim.hpp), ground truth known: NEES consistency over 100
// seeded runs, accuracy against dead reckoning, loop closure, PSD covariance, for both pose
// models (the PSD check of the joint covariance in its own test).
#include <gtest/gtest.h>

#include <cstdio>

#include "ekf_sim.hpp"

namespace signature_slam::test {
namespace {

constexpr int kRuns = 100;

struct Summary {
  std::vector<double> mean_nees;  // per frame, over the runs
  double final_error = 0.0;       // m, mean over runs
  double final_dr_error = 0.0;    // m, mean over runs
  double before_closure = 0.0;    // m, mean error on the frame before the first re-observation
  double after_closure = 0.0;     // m, mean error a few frames after it
  std::size_t gated = 0;
};

double position_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

Summary simulate(const SimWorld& w, const EkfConfig& cfg) {
  Summary s;
  for (int r = 0; r < kRuns; ++r) {
    const SimRun run = run_sim(w, cfg, 1000 + static_cast<std::uint64_t>(r));
    if (s.mean_nees.empty()) s.mean_nees.assign(run.frames.size(), 0.0);
    for (std::size_t k = 0; k < run.frames.size(); ++k)
      s.mean_nees[k] += pose_nees(w.model, run.frames[k]) / kRuns;
    const SimFrame& last = run.frames.back();
    s.final_error += position_error(last.estimate, last.truth) / kRuns;
    s.final_dr_error += position_error(last.dead_reckoning, last.truth) / kRuns;
    std::size_t closure = 0;
    while (closure < run.frames.size() && run.frames[closure].reobserved_first == 0) ++closure;
    EXPECT_LT(closure, run.frames.size())
        << "run " << r << " never re-observed the first landmarks";
    if (closure == 0 || closure + 5 >= run.frames.size()) continue;
    const SimFrame& before = run.frames[closure - 1];
    const SimFrame& after = run.frames[closure + 5];
    s.before_closure += position_error(before.estimate, before.truth) / kRuns;
    s.after_closure += position_error(after.estimate, after.truth) / kRuns;
    s.gated += run.counters.gated;
  }
  return s;
}

// The mean NEES of kRuns runs times kRuns is chi-square with kRuns * dof degrees of freedom when
// the filter is consistent, so it lies in [q(2.5 %), q(97.5 %)] / kRuns at 95 % on each frame.
void expect_consistent(const Summary& s, double dof) {
  const double k = kRuns * dof;
  const double lo = chi2_quantile(k, -1.959964) / kRuns;
  const double hi = chi2_quantile(k, 1.959964) / kRuns;
  std::size_t inside = 0;
  for (double nees : s.mean_nees) inside += (nees >= lo && nees <= hi) ? 1 : 0;
  const double fraction = static_cast<double>(inside) / static_cast<double>(s.mean_nees.size());
  double average = 0.0;
  for (double nees : s.mean_nees) average += nees / static_cast<double>(s.mean_nees.size());
  std::printf("NEES: %.3f of the frames in [%.3f, %.3f], mean over frames %.3f (dof %.0f)\n",
              fraction, lo, hi, average, dof);
  // 95 % of the frames are expected inside, but successive frames share their runs, so the
  // fraction swings with the seed set, and the loop closure's large correction is where the
  // linearisation shows (planar: 0.907 inside, mean 3.17 of 3; 6dof: 0.979, mean 5.76 of 6).
  // The plain (non-invariant) EKF's 6dof NEES ended near 7.6 of 6, outside the band.
  EXPECT_GE(fraction, 0.85) << "NEES bounds [" << lo << ", " << hi << "], final mean NEES "
                            << s.mean_nees.back();
  EXPECT_GE(s.mean_nees.back(), lo);
  EXPECT_LE(s.mean_nees.back(), hi);
  EXPECT_NEAR(average, dof, 0.08 * dof) << "mean NEES over the frames";
}

void expect_slam_behaviour(const Summary& s) {
  EXPECT_LE(s.final_error, 0.5 * s.final_dr_error)
      << "EKF " << s.final_error << " m, dead reckoning " << s.final_dr_error << " m";
  EXPECT_LT(s.after_closure, s.before_closure) << "loop closure does not pull the pose back";
}

TEST(EkfSim, PlanarLoopIsConsistentAndClosesTheLoop) {
  SimWorld w;
  const Summary s = simulate(w, EkfConfig{});
  expect_consistent(s, 3.0);
  expect_slam_behaviour(s);
}

TEST(EkfSim, SixDofLoopIsConsistentAndClosesTheLoop) {
  SimWorld w;
  w.model = PoseModel::kSixDof;
  EkfConfig cfg;
  cfg.pose_model = "6dof";
  const Summary s = simulate(w, cfg);
  expect_consistent(s, 6.0);
  expect_slam_behaviour(s);
}

// Thousands of updates: five laps, the joint covariance checked for PSD every 50 frames, with
// landmarks leaving the state and re-entering it.
TEST(EkfSim, CovarianceStaysPsdOverThousandsOfUpdates) {
  for (const char* model : {"planar", "6dof"}) {
    SimWorld w;
    w.laps = 5.0;
    EkfConfig cfg;
    cfg.pose_model = model;
    cfg.eviction_age_s = 20.0;  // one lap takes 34 s: every landmark leaves and re-enters
    w.model = cfg.model();
    const SimRun run = run_sim(w, cfg, 7, 50);
    EXPECT_GE(run.counters.accepted, 2000u) << model;
    EXPECT_GE(run.counters.reinserted, 1u) << model;
    EXPECT_GE(run.min_eigenvalue, -1e-9) << model;
  }
}

}  // namespace
}  // namespace signature_slam::test
