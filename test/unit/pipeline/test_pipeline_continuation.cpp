// The pipeline hands the decision layer each cluster's mixture component (docs/model.md section 8,
// step 6): a view that the mixture tracks is no new landmark.
//
// The data: the first 40 frames of the simulator's one_room at seed 15, 640x480, the defaults
// throughout. Six objects get landmarks; in frame 39, where the sixth is first mapped, one cluster
// is absorbed as the continuation of a landmark its mixture component was associated with.
// Without the continuation that cluster is one more landmark.
#include <gtest/gtest.h>

#include "common/one_room_run.hpp"

namespace signature_slam {
namespace {

struct Outcome {
  AssociationScores scores;
  std::size_t continued = 0;  // decisions absorbed as a continuation
};

Outcome first_frames(bool use_continuation) {
  PipelineConfig config;
  config.decision.use_continuation = use_continuation;
  Outcome run;
  run.scores = test::one_room_run(15, 39, config, [&](const FrameReport& report) {
    for (const ClusterDecision& d : report.decisions) run.continued += d.continued;
  });
  return run;
}

TEST(PipelineContinuation, AViewTheMixtureTracksIsNoNewLandmark) {
  const Outcome with = first_frames(true);
  EXPECT_EQ(with.scores.objects, 6u);
  EXPECT_GE(with.continued, 1u);
  // The same frames without it: the cluster it absorbed is one more landmark.
  const Outcome without = first_frames(false);
  EXPECT_EQ(without.scores.objects, 6u);
  EXPECT_EQ(without.scores.object_landmarks, with.scores.object_landmarks + 1);
  EXPECT_EQ(without.continued, 0u);
}

}  // namespace
}  // namespace signature_slam
