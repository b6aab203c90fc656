// Colour signatures c_n: the colour bins of the colour_k nearest points counted (docs/model.md
// section 1, c).
#include <algorithm>

#include "features/stages.hpp"
#include "signature_slam/features/features.hpp"

namespace signature_slam::features {

ColourCounts colour_signatures(const PointGrid& grid, const Neighbourhoods& nb,
                               const std::vector<std::uint8_t>& rgb,
                               const std::vector<std::uint8_t>& usable, int k, int threads) {
  const auto n = static_cast<std::ptrdiff_t>(usable.size());
  std::vector<std::uint8_t> bins(usable.size());
  for (std::size_t p = 0; p < usable.size(); ++p) {
    bins[p] = static_cast<std::uint8_t>(colour_bin(rgb[3 * p], rgb[3 * p + 1], rgb[3 * p + 2]));
  }
  ColourCounts counts = ColourCounts::Zero(n, kColourBins);
  const auto want = static_cast<std::size_t>(k);
#pragma omp parallel num_threads(threads) if (n > 1000)
  {
    std::vector<std::pair<float, std::uint32_t>> best;  // (squared distance, point), ascending
#pragma omp for schedule(dynamic, 128)
    for (std::ptrdiff_t p = 0; p < n; ++p) {
      const auto u = static_cast<std::size_t>(p);
      if (usable[u] == 0) continue;
      // The radius neighbourhood holds the k nearest whenever it holds k usable points; they
      // are kept by insertion into a sorted list of k (k is small).
      best.clear();
      for (std::uint32_t i = nb.begin[u]; i < nb.end[u]; ++i) {
        if (usable[nb.index[i]] == 0) continue;
        const std::pair<float, std::uint32_t> candidate(nb.sq_dist[i], nb.index[i]);
        if (best.size() == want && !(candidate < best.back())) continue;
        if (best.size() == want) best.pop_back();
        best.insert(std::upper_bound(best.begin(), best.end(), candidate), candidate);
      }
      if (best.size() == want) {
        for (const auto& entry : best) ++counts(p, bins[entry.second]);
      } else {
        for (const std::uint32_t q : grid.k_nearest(static_cast<std::uint32_t>(p), k, usable)) {
          ++counts(p, bins[q]);
        }
      }
    }
  }
  return counts;
}

}  // namespace signature_slam::features
