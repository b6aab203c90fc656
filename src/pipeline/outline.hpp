// What the depth image shows around a cluster (docs/model.md section 8, step 4): whether it is cut
// by the image border, and whether it stands in front of what surrounds it (an object) or is
// surrounded by the same surface (a piece of a wall or the floor). Organised clouds only.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "signature_slam/common/types.hpp"
#include "signature_slam/features/features.hpp"

namespace signature_slam::outline {

/// Pixels between a cluster's pixel and the pixel it is compared with: two, past the mixed depths
/// of the edge itself.
constexpr int kStepPixels = 2;

/// How much farther than the cluster's surface (extended to it) the pixel outside must be to lie
/// behind it: `gap` (m) plus three standard deviations of the difference. With the depth noise
/// sigma(z) = noise z^2 (noise in 1/m) on each of the three depths (the outside pixel, p and the
/// pixel inward of p; the extension 2 z_p - z_inward to first order), that difference has the
/// variance (1 + 4 + 1) sigma^2; (1 + 1) sigma^2 when the surface is extended without the inward
/// pixel.
struct DepthStep {
  double gap;    // m (pipeline/outline_gap)
  double noise;  // 1/m (ekf/meas_depth_coeff)
  double at(double z, bool from_two_pixels) const {
    return gap + 3.0 * std::sqrt(from_two_pixels ? 6.0 : 2.0) * noise * z * z;
  }
};

/// Per observation row: whether a raw point of its voxel lies within `margin` pixels of the border
/// of the organised cloud (all false for an unorganised cloud or margin 0).
std::vector<bool> rows_at_border(const RawCloud& cloud, const FeatureResult& features, int margin);

/// Per cluster c of `cluster_of_raw` (the cluster of each raw point, -1 for none; clusters
/// 0 .. clusters - 1): of its outline samples, the pairs (p, q) with p a pixel of c and q the
/// pixel kStepPixels away in one of the four image directions, inside the image and not in c,
/// the share where q lies behind the cluster's surface extended to it (farther than that surface
/// by step.at; the surface through p and the pixel as far inward when that is in c, a plane:
/// 1/z affine in the pixel coordinates) or has no depth (no return: out of the sensor's range, or
/// the shadow an object casts). -1 for a cluster with no outline sample and for every cluster of an
/// unorganised cloud.
std::vector<double> edge_shares(const RawCloud& cloud,
                                const std::vector<std::int32_t>& cluster_of_raw,
                                std::size_t clusters, const DepthStep& step);

}  // namespace signature_slam::outline
