// Agreement of a clustering with ground truth: adjusted Rand index, homogeneity, completeness
// (the definitions of Hubert & Arabie 1985 and Rosenberg & Hirschberg 2007, as in scikit-learn).
#pragma once

#include <cstdint>
#include <vector>

namespace signature_slam {

struct ClusteringScores {
  double ari = 0.0;           // adjusted Rand index, 1 = identical partitions, ~0 = chance
  double homogeneity = 0.0;   // 1 - H(truth | predicted) / H(truth): each cluster one class
  double completeness = 0.0;  // 1 - H(predicted | truth) / H(predicted): each class one cluster
};

/// Scores `predicted` against `truth` (one label per point; label values are arbitrary).
/// Conventions as scikit-learn: ARI = 1 when the expected and maximum index coincide (both
/// partitions trivial), homogeneity = 1 when truth has one class, completeness = 1 when
/// predicted has one cluster. Throws std::invalid_argument for different sizes or no points.
ClusteringScores clustering_scores(const std::vector<std::int64_t>& truth,
                                   const std::vector<std::int64_t>& predicted);

}  // namespace signature_slam
