// Quantiles and run summaries against values worked by hand.
#include <gtest/gtest.h>

#include "signature_slam/pipeline/pipeline.hpp"
#include "signature_slam/pipeline/run_statistics.hpp"

namespace signature_slam {
namespace {

TEST(Quantile, InterpolatesOrderStatistics) {
  // Sorted {1, 2, 3, 4, 10}: median = 3; p95 sits at position 0.95 * 4 = 3.8, between 4 and 10:
  // 4 + 0.8 * 6 = 8.8.
  EXPECT_DOUBLE_EQ(quantile({10, 3, 1, 4, 2}, 0.5), 3.0);
  EXPECT_DOUBLE_EQ(quantile({10, 3, 1, 4, 2}, 0.95), 8.8);
  EXPECT_DOUBLE_EQ(quantile({7}, 0.95), 7.0);
  EXPECT_DOUBLE_EQ(quantile({}, 0.5), 0.0);
  // Median of an even count is the mean of the middle two.
  EXPECT_DOUBLE_EQ(quantile({1, 2, 3, 4}, 0.5), 2.5);
}

TEST(RunStatistics, MeansAndStages) {
  RunStatistics run;
  for (int i = 1; i <= 3; ++i) {
    FrameStats f;
    f.input_points = static_cast<std::size_t>(100 * i);
    f.output_points = static_cast<std::size_t>(10 * i);
    f.clusters = static_cast<std::size_t>(i);
    f.raw_bytes = 1000;
    f.ms = {{"total", 10.0 * i}};
    run.add(f);
  }
  EXPECT_DOUBLE_EQ(run.mean_input_points(), 200.0);
  EXPECT_DOUBLE_EQ(run.mean_output_points(), 20.0);
  EXPECT_DOUBLE_EQ(run.mean_clusters(), 2.0);
  EXPECT_EQ(run.raw_bytes(), 3000u);
  const auto stages = run.stage_ms();
  ASSERT_EQ(stages.count("total"), 1u);
  EXPECT_DOUBLE_EQ(stages.at("total").median, 20.0);
  EXPECT_DOUBLE_EQ(stages.at("total").p95, 29.0);  // position 1.9: 20 + 0.9 * 10
}

// A frame's decisions counted by kind (new, unmatched in localisation mode, matched, absorbed),
// its gated outcomes and its tracking state.
TEST(RunStatistics, FrameStatsCountDecisionsByKind) {
  FrameReport report;
  report.decisions.resize(6);
  report.decisions[0].is_new = true;
  report.decisions[0].landmark_id = 7;
  report.decisions[5].is_new = true;  // no landmark made: unmatched
  report.decisions[2].absorbed = true;
  report.decisions[3].absorbed = true;
  report.outcomes.resize(5);
  report.outcomes[1].status = MeasurementStatus::kGated;
  report.outcomes[4].status = MeasurementStatus::kAccepted;
  report.clusters.resize(7);
  const FrameStats s = frame_stats(report, 12, 3000);
  EXPECT_EQ(s.new_landmarks, 1u);
  EXPECT_EQ(s.matched, 2u);
  EXPECT_EQ(s.absorbed, 2u);
  EXPECT_EQ(s.gated, 1u);
  EXPECT_EQ(s.clusters, 7u);
  EXPECT_EQ(s.landmarks, 12u);
  EXPECT_EQ(s.raw_bytes, 3000u);
  EXPECT_EQ(s.unmatched, 1u);
  EXPECT_TRUE(s.localized);
  EXPECT_EQ(s.search, "");
  report.localized = false;
  report.searched = true;
  report.relocalization.message = "2 landmarks in view, 3 needed";
  const FrameStats searching = frame_stats(report, 12, 3000);
  EXPECT_FALSE(searching.localized);
  EXPECT_FALSE(searching.relocalized);
  EXPECT_EQ(searching.search, "2 landmarks in view, 3 needed");
}

}  // namespace
}  // namespace signature_slam
