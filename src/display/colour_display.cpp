#include "signature_slam/display/colour_display.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "signature_slam/features/features.hpp"

namespace signature_slam {

Eigen::Vector3f bin_colour(int bin) {
  static const float table[kColourBins][3] = {
      {0.1f, 0.1f, 0.1f},   {0.5f, 0.5f, 0.5f},   {0.95f, 0.95f, 0.95f},
      {0.85f, 0.1f, 0.1f},  {0.85f, 0.85f, 0.1f}, {0.1f, 0.85f, 0.1f},
      {0.1f, 0.85f, 0.85f}, {0.1f, 0.1f, 0.85f},  {0.85f, 0.1f, 0.85f}};
  if (bin < 0 || bin >= kColourBins) throw std::out_of_range("bin_colour: no such colour bin");
  return {table[bin][0], table[bin][1], table[bin][2]};
}

Eigen::Vector3f display_colour(const Eigen::VectorXf& probs) {
  if (probs.size() == 0) return Eigen::Vector3f::Constant(0.6f);
  Eigen::Vector3f mix = Eigen::Vector3f::Zero();
  for (int bin = 0; bin < probs.size() && bin < kColourBins; ++bin)
    mix += probs(bin) * bin_colour(bin);
  return mix / std::max(probs.sum(), 1e-6f);
}

Eigen::Vector3f cluster_colour(std::uint64_t id) {
  const double hue = std::fmod(static_cast<double>(id % 100000) * 137.508, 360.0) / 60.0;
  const auto x = static_cast<float>(1.0 - std::abs(std::fmod(hue, 2.0) - 1.0));
  const Eigen::Vector3f sextant[6] = {{1, x, 0}, {x, 1, 0}, {0, 1, x},
                                      {0, x, 1}, {x, 0, 1}, {1, 0, x}};
  return sextant[static_cast<int>(hue) % 6];
}

std::vector<std::uint8_t> cluster_rgb(std::size_t rows, const std::vector<ClusterSummary>& clusters,
                                      std::uint8_t unclustered) {
  std::vector<std::uint8_t> rgb(3 * rows, unclustered);
  for (const ClusterSummary& cluster : clusters) {
    const Eigen::Vector3f c = 255.0f * cluster_colour(cluster.id);
    for (const std::uint32_t row : cluster.point_indices)
      for (int k = 0; k < 3; ++k)
        rgb.at(3 * std::size_t{row} + k) = static_cast<std::uint8_t>(c(k));
  }
  return rgb;
}

}  // namespace signature_slam
