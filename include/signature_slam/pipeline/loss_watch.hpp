// Whether tracking is lost (docs/model.md section 11, "Losing track"), from the associations of
// the frames tracked one after another.
#pragma once

#include <cstddef>
#include <cstdint>
#include <set>
#include <vector>

#include "signature_slam/ekf/ekf.hpp"
#include "signature_slam/matching/decision.hpp"

namespace signature_slam {

/// Tracking is lost after `frames` frames in a row in which associations failed and none
/// succeeded, with two landmarks or more among the failures. An association fails when the
/// filter gates a match, or a cluster has landmarks within the search radius and matches none of
/// them (the robot carried away, or the odometry failing); it succeeds when the filter accepts a
/// match or takes a dormant landmark back. A pose error moves every landmark, while one landmark
/// failing alone is as well explained by its own estimate (made from a partial view, or the
/// object moved), so one landmark is not enough.
class LossWatch {
 public:
  /// `frames` >= 1 (relocalization/lost_after_frames).
  explicit LossWatch(int frames) : frames_(static_cast<std::size_t>(frames)) {}

  /// One tracked frame's filter outcomes and decisions; true when tracking is lost, and the watch
  /// then starts over.
  bool add(const std::vector<MeasurementOutcome>& outcomes,
           const std::vector<ClusterDecision>& decisions);
  /// Starts over (a pose found or given).
  void reset();

 private:
  std::size_t frames_;
  std::size_t failed_frames_ = 0;             // frames in a row whose associations all failed
  std::set<std::uint64_t> failed_landmarks_;  // the landmarks that failed in those frames
};

}  // namespace signature_slam
