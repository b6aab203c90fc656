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

#include <cstdint>
#include <vector>

#include "signature_slam/eval/association_evaluation.hpp"
#include "signature_slam/pipeline/pipeline.hpp"
#include "signature_slam/sim/simulator.hpp"

namespace signature_slam {
namespace {

struct Outcome {
  AssociationScores scores;
  std::size_t continued = 0;  // decisions absorbed as a continuation
};

Outcome first_frames(bool use_continuation) {
  SimulatorConfig sim;
  sim.layout = "one_room";
  sim.laps = 1;
  sim.frames_per_lap = 100;
  Rng rng(71);
  Simulator simulator(sim, rng);
  PipelineConfig config;
  config.decision.use_continuation = use_continuation;
  Pipeline pipeline(config, simulator.T_base_camera());
  AssociationScorer scorer(AssociationScorer::kVisitGapS,
                           static_cast<std::size_t>(config.pipeline.min_landmark_points));
  Outcome run;
  SimulatedFrame frame;
  while (frame.index < 12 && simulator.next(frame)) {
    const FrameReport report = pipeline.process(frame.cloud, frame.T_odom_base);
    scorer.add(frame.cloud, report);
    for (const ClusterDecision& d : report.decisions) run.continued += d.continued;
  }
  run.scores = scorer.scores();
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
