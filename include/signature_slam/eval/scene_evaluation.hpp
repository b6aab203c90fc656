// Clustering quality of one frame against the labels of a labelled scene (mOSD, or the
// simulator's object ids), measured on the voxel grid so that points the pipeline dropped still
// count: each voxel of the input takes the majority ground-truth label and the majority cluster
// of its raw points; a voxel whose points were all dropped (plane, outlier, range) is assigned
// one extra "dropped" cluster.
// Diagnostics for the rows of one frame: their objects, the sampler's partition with every row
// that straddles moved to its own object, and colour signatures counted within groups of rows.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "signature_slam/common/types.hpp"
#include "signature_slam/eval/clustering_metrics.hpp"
#include "signature_slam/features/features.hpp"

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

/// The same scores for any labelling of the raw points (one label per point of `cloud`, e.g. a
/// peer's segments): each voxel takes the majority label of its finite points. evaluate_scene is
/// this with the label of a point the one of its row's cluster (-1 when dropped).
SceneScores evaluate_point_labels(const RawCloud& cloud,
                                  const std::vector<std::int64_t>& label_of_point, double leaf,
                                  const std::function<std::int64_t(std::uint32_t)>& object_of,
                                  const std::function<bool(std::int64_t)>& keep);

/// Per row of `features.obs`: the majority object (object_of of the labels) of its raw points.
std::vector<std::int64_t> object_of_rows(
    const RawCloud& cloud, const FeatureResult& features,
    const std::function<std::int64_t(std::uint32_t)>& object_of);

/// Per row of `features.obs`: the id of the cluster that holds it, -1 for a row in none.
std::vector<std::int64_t> cluster_of_rows(const FeatureResult& features,
                                          const std::vector<ClusterSummary>& clusters);

/// The partition `cluster_of_row` made homogeneous on the rows whose object passes `keep` (as in
/// evaluate_scene), with the fewest moves: such a row whose object differs from the majority
/// object of its cluster (over the kept rows) moves to the largest cluster whose majority object
/// is its own; the rows of an object that no cluster has as its majority move to one new cluster
/// per object. Other rows stay. Throws std::invalid_argument when the sizes differ.
std::vector<std::int64_t> without_straddling(const std::vector<std::int64_t>& cluster_of_row,
                                             const std::vector<std::int64_t>& object_of_row,
                                             const std::function<bool(std::int64_t)>& keep);

/// Colour signatures c (as Observations::colour_counts, N x kColourBins, rows summing to
/// obs.colour_k) whose neighbours come from the row's own group first: the colour_k nearest rows
/// of the group (the row itself included), then the nearest other rows when the group has fewer.
/// Ties by row, as the features stage; with one group for all rows it is that stage's c. With the
/// ground-truth objects as groups it is an oracle of what the colour term gives when no
/// neighbourhood crosses an object boundary. `rgb` holds 3 bytes per row (FeatureResult::rgb).
/// O(N^2). Throws std::invalid_argument for a frame without colour or sizes that differ.
ColourCounts colour_signatures_within_groups(const Observations& obs,
                                             const std::vector<std::uint8_t>& rgb,
                                             const std::vector<std::int64_t>& group_of_row);

}  // namespace signature_slam
