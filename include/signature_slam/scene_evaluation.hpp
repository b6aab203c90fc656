// Clustering quality of one frame against the labels of a labelled scene (mOSD, or the
// simulator's object ids), measured on the voxel grid so that points the pipeline dropped still
// count: each voxel of the input takes the majority ground-truth label and the majority cluster
// of its raw points; a voxel whose points were all dropped (plane, outlier, range) is assigned
// one extra "dropped" cluster.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "signature_slam/clustering_metrics.hpp"
#include "signature_slam/features.hpp"
#include "signature_slam/types.hpp"

namespace signature_slam {

/// mOSD object-level ground truth (data README): 0 invalid (-1 here), 1-9 the table (0 here),
/// L >= 10 the object L / 10.
std::int64_t mosd_object_label(std::uint32_t label);

struct SceneScores {
  ClusteringScores scores;   // over the evaluated voxels
  std::size_t voxels = 0;    // voxels evaluated
  std::size_t objects = 0;   // distinct ground-truth objects among them
  std::size_t clusters = 0;  // distinct predicted clusters among them (dropped included)
};

/// Evaluates over the voxels (edge `leaf`, sensor frame) whose majority object label passes
/// `keep` (e.g. "is an object": label >= 2 after mosd_object_label). `cloud.labels` must be set.
SceneScores evaluate_scene(const RawCloud& cloud, const FeatureResult& features,
                           const std::vector<ClusterSummary>& clusters, double leaf,
                           const std::function<std::int64_t(std::uint32_t)>& object_of,
                           const std::function<bool(std::int64_t)>& keep);

}  // namespace signature_slam
