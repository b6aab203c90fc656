// A display colour for a colour signature: the mix of the bins' representative colours weighted
// by the signature's probabilities. The bins are the features module's (features.hpp): black,
// grey, white, then six hue sectors centred on red, yellow, green, cyan, blue and magenta.
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace signature_slam {

/// RGB in [0, 1] of one bin (0..kColourBins-1).
Eigen::Vector3f bin_colour(int bin);

/// RGB in [0, 1]; a neutral grey when `probs` is empty (a cloud without colour).
Eigen::Vector3f display_colour(const Eigen::VectorXf& probs);

/// A distinct, repeatable RGB in [0, 1] per cluster id (fully saturated hues a golden angle
/// apart), for showing clusters.
Eigen::Vector3f cluster_colour(std::uint64_t id);

}  // namespace signature_slam
