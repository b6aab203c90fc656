// The pipeline hands the decision layer each cluster's mixture component (docs/model.md section 8,
// step 6): a partial view that the mixture tracks is no second landmark of its object.
//
// The data: the first 13 frames of the simulator's one_room at seed 71, 640x480, the defaults
// throughout. A green box (object 1, 0.54 x 0.30 x 0.64 m) is mapped whole in frames 1-3; from
// frame 4 on one flat face of it stays in view, and the mixture carries the same component over.
// The face's angle rate grows frame by frame (about 39 in frame 4 to 163 in frame 9, against the
// box's 15: a face has no edges), until the angle gates reject it against the box's landmark in
// frame 9. Without the component's continuation it becomes a second landmark of the box there.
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
  run.scores = test::one_room_run(71, 12, config, [&](const FrameReport& report) {
    for (const ClusterDecision& d : report.decisions) run.continued += d.continued;
  });
  return run;
}

TEST(PipelineContinuation, APartialViewTheMixtureTracksIsNoSecondLandmark) {
  const Outcome with = first_frames(true);
  EXPECT_EQ(with.scores.objects, 1u);
  EXPECT_EQ(with.scores.object_landmarks, 1u);
  EXPECT_GE(with.continued, 1u);
  // The same frames without it: the face is a second landmark of the box.
  const Outcome without = first_frames(false);
  EXPECT_EQ(without.scores.objects, 1u);
  EXPECT_EQ(without.scores.object_landmarks, 2u);
  EXPECT_EQ(without.continued, 0u);
}

}  // namespace
}  // namespace signature_slam
