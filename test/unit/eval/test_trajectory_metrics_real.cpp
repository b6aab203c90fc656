// Trajectory accuracy on the TUM RGB-D benchmark's real trajectories: the figures evo 1.38.1
// gives (`evo_ape tum GT EST -a`, `evo_rpe tum GT EST -as -d 0.1 -u m`, stats.json of
// --save_results), reproduced. test/evo/evo_crosscheck.py runs evo itself in the catkin build.
#include <gtest/gtest.h>

#include "common/test_data.hpp"
#include "signature_slam/eval/trajectory_metrics.hpp"

namespace signature_slam {
namespace {

struct Expected {
  double rmse, mean, median, std, min, max;
  std::size_t count;
};

void expect_stats(const ErrorStats& s, const Expected& e) {
  constexpr double kTol = 1e-9;  // m; evo's figures printed with 17 digits
  EXPECT_EQ(s.count, e.count);
  EXPECT_NEAR(s.rmse, e.rmse, kTol);
  EXPECT_NEAR(s.mean, e.mean, kTol);
  EXPECT_NEAR(s.median, e.median, kTol);
  EXPECT_NEAR(s.std, e.std, kTol);
  EXPECT_NEAR(s.min, e.min, kTol);
  EXPECT_NEAR(s.max, e.max, kTol);
}

TrajectoryEvaluation evaluate(const std::string& ref, const std::string& est,
                              const EvaluationOptions& options) {
  return evaluate_trajectory(read_tum(test::data_file("tum_groundtruth/" + ref)),
                             read_tum(test::data_file("tum_groundtruth/" + est)), options);
}

TEST(TrajectoryMetricsReal, Fr1XyzRgbdslamAteAsEvoApe) {
  const TrajectoryEvaluation e =
      evaluate("freiburg1_xyz-groundtruth.txt", "freiburg1_xyz-rgbdslam.txt", {});
  expect_stats(e.ate_stats,
               {0.013470088849733684, 0.012024498709110237, 0.011183186775061079,
                0.0060708092058905936, 0.0009550461813175756, 0.03475954589500906, 785});
}

TEST(TrajectoryMetricsReal, Fr2DeskOrbAteAndMetreRpeAsEvo) {
  EvaluationOptions options;
  const TrajectoryEvaluation se3 = evaluate("fr2_desk_groundtruth.txt", "fr2_desk_ORB.txt", {});
  expect_stats(se3.ate_stats,
               {0.008118977562044926, 0.0074917768702161495, 0.007414629829316952,
                0.00312906950703932, 0.0003496361984068482, 0.024299593694385276, 2174});
  options.alignment = Alignment::kSim3;
  options.delta = 0.1;
  options.delta_unit = DeltaUnit::kMetres;
  const TrajectoryEvaluation sim3 =
      evaluate("fr2_desk_groundtruth.txt", "fr2_desk_ORB.txt", options);
  expect_stats(sim3.rpe_stats,
               {0.006512114323032815, 0.0057778659000630285, 0.005292215832319119,
                0.0030039804588475596, 0.0008532771073444307, 0.018419854930223557, 169});
}

}  // namespace
}  // namespace signature_slam
