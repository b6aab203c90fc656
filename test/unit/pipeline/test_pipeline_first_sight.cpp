// The pipeline hands the decision layer a contact test between the frame's clusters (docs/model.md
// section 6, step 3): an object that the sampler cuts in the frame it is first seen is one
// landmark, not two.
//
// The data: the first 22 frames of the simulator's one_room at seed 161, 640x480, the defaults
// throughout. Three objects come into view. One of them is cut at first sight into a large
// piece and a small one of a few dozen points that touches it (frame 16); the small piece is
// absorbed by the landmark the large one becomes. Without the rule the small piece is a second
// landmark of its object.
#include <gtest/gtest.h>

#include "common/one_room_run.hpp"

namespace signature_slam {
namespace {

AssociationScores first_frames(bool new_landmark_pieces) {
  PipelineConfig config;
  config.decision.new_landmark_pieces = new_landmark_pieces;
  return test::one_room_run(161, 21, config, [](const FrameReport&) {});
}

TEST(PipelineFirstSight, AnObjectCutAtFirstSightIsOneLandmark) {
  const AssociationScores with = first_frames(true);
  EXPECT_EQ(with.objects, 3u);
  EXPECT_EQ(with.object_landmarks, 3u);
  const AssociationScores without = first_frames(false);
  EXPECT_EQ(without.objects, 3u);
  EXPECT_EQ(without.object_landmarks, 4u);
}

}  // namespace
}  // namespace signature_slam
