// Merging the maps of two sessions (docs/model.md section 11): the landmarks of one map, moved
// into the other's frame, are matched to it by the decision layer's test; a landmark seen in
// both is merged, one seen in only one is kept.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "signature_slam/matching/decision.hpp"
#include "signature_slam/matching/map_store.hpp"

namespace signature_slam {

struct MapMergeResult {
  std::size_t merged = 0;     // landmarks of `other` pooled with the one they matched
  std::size_t replaced = 0;   // later versions of a target landmark (same first_seen) taken over
  std::size_t unchanged = 0;  // matched the same landmark at the same or an older version
  std::size_t added = 0;      // matched nothing: added under a new id
};

/// `landmarks` moved by T (means and covariances; the rest as it was).
std::vector<Landmark> transformed(const std::vector<Landmark>& landmarks,
                                  const Eigen::Isometry3d& T);

/// Merges `other` (in the target's frame) into `target`. Its landmarks are matched to the
/// target's together, one-to-one, as the decision layer matches the clusters of a frame (a piece
/// whose landmark another took is absorbed by it). A matched pair created in the same frame
/// (equal first_seen: one map continues the other, e.g. a later session that loaded it) is one
/// landmark in two versions: the one with more observations stays. Otherwise the two are pooled:
/// the decayed merge of decision.hpp with decay 1, weights and observations added, first_seen
/// and last_seen widened. An unmatched landmark is added with its own stamps and counts. A map
/// merged with itself is therefore left as it was. Throws std::invalid_argument, the target
/// unchanged, for landmarks whose colour bins are not the target's.
MapMergeResult merge_maps(MapStore& target, const std::vector<Landmark>& other,
                          const DecisionConfig& decision);

}  // namespace signature_slam
