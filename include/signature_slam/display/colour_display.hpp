// A display colour for a colour signature: the mix of the bins' representative colours weighted
// by the signature's probabilities. The bins are the features module's (features.hpp): black,
// grey, white, then six hue sectors centred on red, yellow, green, cyan, blue and magenta.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "signature_slam/common/types.hpp"

namespace signature_slam {

/// RGB in [0, 1] of one bin (0..kColourBins-1).
Eigen::Vector3f bin_colour(int bin);

/// RGB in [0, 1]; a neutral grey when `probs` is empty (a cloud without colour).
Eigen::Vector3f display_colour(const Eigen::VectorXf& probs);

/// A distinct, repeatable RGB in [0, 1] per cluster id (fully saturated hues a golden angle
/// apart), for showing clusters.
Eigen::Vector3f cluster_colour(std::uint64_t id);

/// Packed 0-255 RGB (3 bytes a row) for `rows` observations: each cluster's rows in its
/// cluster_colour, the others grey at level `unclustered`.
std::vector<std::uint8_t> cluster_rgb(std::size_t rows, const std::vector<ClusterSummary>& clusters,
                                      std::uint8_t unclustered);

}  // namespace signature_slam
