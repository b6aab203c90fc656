// The log posterior of one frame's partition (sampler.hpp, log_partition_posterior).
#include <cmath>
#include <map>
#include <stdexcept>

#include "signature_slam/sampler.hpp"

namespace signature_slam {

double log_partition_posterior(const Observations& obs,
                               const std::vector<std::int64_t>& cluster_of_row,
                               const SamplerConfig& config) {
  if (cluster_of_row.size() != obs.size()) {
    throw std::invalid_argument("log_partition_posterior: one cluster label per row is needed");
  }
  std::map<std::int64_t, ClusterStats> clusters;
  std::vector<std::int32_t> bins;
  std::vector<std::int32_t> counts;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    ClusterStats& stats = clusters.try_emplace(cluster_of_row[i], obs.colour_bins()).first->second;
    bins.clear();
    counts.clear();
    for (int b = 0; b < obs.colour_bins(); ++b) {
      const std::int32_t count = obs.colour_counts(static_cast<Eigen::Index>(i), b);
      if (count == 0) continue;
      bins.push_back(b);
      counts.push_back(count);
    }
    const SparseColour colour{bins.data(), counts.data(), static_cast<int>(bins.size())};
    stats.add(obs.positions.row(static_cast<Eigen::Index>(i)).transpose(), colour,
              obs.angles[static_cast<Eigen::Index>(i)]);
  }
  double log_p = 0.0;
  for (std::size_t i = 0; i < obs.size(); ++i)
    log_p -= std::log(config.alpha + static_cast<double>(i));
  const ClusterPrior prior = config.prior();
  for (const auto& [label, stats] : clusters) {
    log_p += std::log(config.alpha) + std::lgamma(static_cast<double>(stats.n())) +
             log_marginal(prior, stats, obs.has_colour());
  }
  return log_p;
}

}  // namespace signature_slam
