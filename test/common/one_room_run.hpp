// The first frames of the simulator's one_room (640x480, one lap of 100 frames) through a
// pipeline, its associations scored against the simulator's labels: the pipeline tests of how
// the decision layer treats pieces and parts of an object.
#pragma once

#include <cstdint>

#include "signature_slam/eval/association_evaluation.hpp"
#include "signature_slam/pipeline/pipeline.hpp"
#include "signature_slam/sim/simulator.hpp"

namespace signature_slam::test {

/// Frames 0..last_frame of one_room at `seed` through a pipeline of `config`; `each` sees every
/// frame's report.
template <class Each>
AssociationScores one_room_run(std::uint64_t seed, std::size_t last_frame,
                               const PipelineConfig& config, Each&& each) {
  SimulatorConfig sim;
  sim.layout = "one_room";
  sim.laps = 1;
  sim.frames_per_lap = 100;
  Rng rng(seed);
  Simulator simulator(sim, rng);
  Pipeline pipeline(config, simulator.T_base_camera());
  AssociationScorer scorer(AssociationScorer::kVisitGapS,
                           static_cast<std::size_t>(config.pipeline.min_landmark_points));
  SimulatedFrame frame;
  while (frame.index < last_frame && simulator.next(frame)) {
    const FrameReport report = pipeline.process(frame.cloud, frame.T_odom_base);
    scorer.add(frame.cloud, report);
    each(report);
  }
  return scorer.scores();
}

}  // namespace signature_slam::test
