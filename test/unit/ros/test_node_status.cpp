// The node's counters and measures (NodeStatus): silent inputs after the timeout, rates over
// the window, stage medians over the latest frames.
#include <gtest/gtest.h>

#include "ros/node_status.hpp"

namespace signature_slam::ros_glue {
namespace {

using Clock = NodeStatus::Clock;
using std::chrono::milliseconds;
using std::chrono::seconds;

FrameStats frame(double features_ms, std::size_t landmarks) {
  FrameStats f;
  f.ms["features"] = features_ms;
  f.landmarks = landmarks;
  return f;
}

TEST(NodeStatus, NamesTheTopicsSilentForTheTimeout) {
  const Clock::time_point t0 = Clock::now();
  NodeStatus status({"/depth", "/info"}, 5, t0);
  EXPECT_TRUE(status.silent(5.0, t0 + milliseconds(4999)).empty());
  status.message("/info", t0 + seconds(3));
  const auto silent = status.silent(5.0, t0 + seconds(6));
  ASSERT_EQ(silent.size(), 1u);
  EXPECT_EQ(silent[0].first, "/depth");
  EXPECT_DOUBLE_EQ(silent[0].second, 6.0);
  EXPECT_EQ(status.silent(5.0, t0 + seconds(8)).size(), 2u);
}

TEST(NodeStatus, CountsAndRatesOverTheWindow) {
  const Clock::time_point t0 = Clock::now();
  NodeStatus status({"/cloud"}, 5, t0);
  // 30 frames in, one every 100 ms from t = 20 s; every third replaced a waiting one.
  for (int i = 0; i < 30; ++i)
    status.received(i % 3 == 2, t0 + seconds(20) + milliseconds(100 * i));
  for (int i = 0; i < 10; ++i)
    status.processed(frame(1.0, 7), t0 + seconds(21) + milliseconds(200 * i));
  status.skipped();
  status.tf_failure();
  status.error();
  const NodeStatus::Snapshot s = status.snapshot(t0 + seconds(23));
  EXPECT_EQ(s.received, 30u);
  EXPECT_EQ(s.dropped, 10u);
  EXPECT_EQ(s.processed, 10u);
  EXPECT_EQ(s.skipped, 1u);
  EXPECT_EQ(s.tf_failures, 1u);
  EXPECT_EQ(s.errors, 1u);
  EXPECT_EQ(s.landmarks, 7u);
  EXPECT_DOUBLE_EQ(s.input_hz, 30.0 / NodeStatus::kRateWindowS);
  EXPECT_DOUBLE_EQ(s.processing_hz, 10.0 / NodeStatus::kRateWindowS);
  // 15 s later the window holds none of them.
  EXPECT_DOUBLE_EQ(status.snapshot(t0 + seconds(38)).input_hz, 0.0);
}

TEST(NodeStatus, StageMediansCoverOnlyTheLatestFrames) {
  NodeStatus status({"/cloud"}, 3);
  for (const double ms : {100.0, 200.0, 1.0, 3.0, 2.0}) status.processed(frame(ms, 1));
  // The latest three: 1, 3, 2 -> median 2 (the first two are outside the window).
  EXPECT_DOUBLE_EQ(status.snapshot().stage_median_ms.at("features"), 2.0);
  status.reset_frames();
  EXPECT_TRUE(status.snapshot().stage_median_ms.empty());
}

}  // namespace
}  // namespace signature_slam::ros_glue
