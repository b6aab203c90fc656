// log_partition_posterior (sampler.hpp) against the sequential form of the same probability:
// points taken one by one, each joining an earlier cluster k with probability n_k / (alpha + i)
// times the reference posterior predictive given k's earlier points, or opening a cluster with
// alpha / (alpha + i) times the prior predictive (docs/model.md sections 2-3). log_predictive holds
// the multinomial coefficient k_c! / prod c_j!, which the score leaves out, so it is taken off.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <stdexcept>

#include "signature_slam/sampler/cluster_model.hpp"
#include "signature_slam/sampler/sampler.hpp"

namespace signature_slam {
namespace {

Observations random_frame(int n, int bins, int colour_k, std::mt19937& gen) {
  std::normal_distribution<double> position(0.0, 0.05);
  std::uniform_real_distribution<double> angle(0.0, 1.0);
  std::uniform_int_distribution<int> bin(0, bins - 1);
  Observations obs;
  obs.positions.resize(n, 3);
  obs.angles.resize(n);
  obs.colour_counts = ColourCounts::Zero(n, bins);
  obs.colour_k = colour_k;
  for (int i = 0; i < n; ++i) {
    obs.positions.row(i) << position(gen), position(gen), 1.0 + position(gen);
    obs.angles[i] = angle(gen);
    for (int j = 0; j < colour_k; ++j) ++obs.colour_counts(i, bin(gen));
  }
  return obs;
}

double log_multinomial_coefficient(const Eigen::VectorXi& c) {
  double out = std::lgamma(c.sum() + 1.0);
  for (int j = 0; j < c.size(); ++j) out -= std::lgamma(c[j] + 1.0);
  return out;
}

double sequential_score(const Observations& obs, const std::vector<std::int64_t>& labels,
                        const SamplerConfig& config) {
  std::map<std::int64_t, std::vector<int>> earlier;
  double out = 0.0;
  for (int i = 0; i < static_cast<int>(obs.size()); ++i) {
    std::vector<int>& members = earlier[labels[static_cast<std::size_t>(i)]];
    ClusterStats stats(obs.colour_bins());
    for (const int m : members) {
      std::vector<std::int32_t> bins;
      std::vector<std::int32_t> counts;
      for (int b = 0; b < obs.colour_bins(); ++b) {
        if (obs.colour_counts(m, b) == 0) continue;
        bins.push_back(b);
        counts.push_back(obs.colour_counts(m, b));
      }
      stats.add(obs.positions.row(m).transpose(),
                SparseColour{bins.data(), counts.data(), static_cast<int>(bins.size())},
                obs.angles[m]);
    }
    const double urn = members.empty() ? config.alpha : static_cast<double>(members.size());
    const Eigen::VectorXi c = obs.colour_counts.row(i).transpose();
    out += std::log(urn / (config.alpha + i));
    out += log_predictive(posterior(config.prior, stats), obs.positions.row(i).transpose(), c,
                          obs.angles[i]);
    if (obs.has_colour()) out -= log_multinomial_coefficient(c);
    members.push_back(i);
  }
  return out;
}

// With colour, and without it (a frame without colour: the colour term leaves the score).
TEST(PartitionPosterior, EqualsTheSequentialUrnTimesPredictives) {
  SamplerConfig config;
  config.alpha = 0.6;
  for (const bool colour : {true, false}) {
    std::mt19937 gen(5);
    Observations obs = random_frame(30, 9, 10, gen);
    if (!colour) {
      obs.colour_counts.resize(0, 0);
      obs.colour_k = 0;
    }
    std::uniform_int_distribution<int> cluster(0, 3);
    for (int trial = 0; trial < 5; ++trial) {
      std::vector<std::int64_t> labels(obs.size());
      for (auto& l : labels) l = 100 * cluster(gen) - 7;  // arbitrary label values
      const double expected = sequential_score(obs, labels, config);
      EXPECT_NEAR(log_partition_posterior(obs, labels, config), expected, 1e-8 * std::abs(expected))
          << (colour ? "with" : "without") << " colour, trial " << trial;
    }
  }
}

// Two tight groups 30 cm apart: the partition into the groups must score above both the
// single cluster and a partition that swaps one point of each group.
TEST(PartitionPosterior, PrefersTheGeneratingPartition) {
  std::mt19937 gen(3);
  SamplerConfig config;
  Observations obs = random_frame(40, 9, 10, gen);
  std::vector<std::int64_t> groups(obs.size(), 0);
  for (Eigen::Index i = 0; i < 40; ++i) {
    obs.positions.row(i) *= 0.2;
    if (i >= 20) {
      obs.positions(i, 0) += 0.3;
      groups[static_cast<std::size_t>(i)] = 1;
    }
  }
  std::vector<std::int64_t> swapped = groups;
  std::swap(swapped[0], swapped[39]);
  const double best = log_partition_posterior(obs, groups, config);
  EXPECT_GT(best, log_partition_posterior(obs, std::vector<std::int64_t>(40, 0), config));
  EXPECT_GT(best, log_partition_posterior(obs, swapped, config));
}

TEST(PartitionPosterior, RefusesALabelCountThatDiffers) {
  std::mt19937 gen(1);
  const Observations obs = random_frame(5, 9, 10, gen);
  EXPECT_THROW(log_partition_posterior(obs, std::vector<std::int64_t>(4, 0), SamplerConfig{}),
               std::invalid_argument);
}

}  // namespace
}  // namespace signature_slam
