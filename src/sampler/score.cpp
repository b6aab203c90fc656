// The log posterior of one frame's partition (sampler.hpp, log_partition_posterior): the first
// frame's target of the sweeps and split-merge moves (split_merge.cpp).
#include <cmath>
#include <map>
#include <stdexcept>

#include "sampler/internal.hpp"

namespace signature_slam {

double log_partition_posterior(const Observations& obs,
                               const std::vector<std::int64_t>& cluster_of_row,
                               const SamplerConfig& config) {
  if (cluster_of_row.size() != obs.size()) {
    throw std::invalid_argument("log_partition_posterior: one cluster label per row is needed");
  }
  detail::check_observations(obs, "log_partition_posterior");
  PredictiveTables tables;
  detail::Frame frame;
  detail::prepare_frame(obs, config, tables, frame);
  std::map<std::int64_t, ClusterStats> clusters;
  for (std::size_t i = 0; i < frame.n_points; ++i) {
    clusters.try_emplace(cluster_of_row[i], frame.colour_bins)
        .first->second.add(Eigen::Map<const Eigen::Vector3d>(frame.position(i)), frame.colour(i),
                           frame.angles[i]);
  }
  double log_p = 0.0;
  for (std::size_t i = 0; i < frame.n_points; ++i)
    log_p -= std::log(config.alpha + static_cast<double>(i));
  const double log_alpha = std::log(config.alpha);
  const ClusterPrior prior = config.prior;
  for (const auto& [label, stats] : clusters) {
    log_p += detail::log_urn_factor(stats.n(), log_alpha) +
             log_marginal(prior, stats, frame.colour_bins > 0);
  }
  return log_p;
}

}  // namespace signature_slam
