// The SMC sampler (docs/model.md sections 3-4) on data drawn from the model itself: recovery of
// known clusters, cluster death and id stability across frames, the incremental weight against its
// closed form, determinism, weights and ESS, bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <set>

#include "common/config_values.hpp"
#include "sampler/internal.hpp"
#include "signature_slam/common/yaml_params.hpp"
#include "signature_slam/eval/clustering_metrics.hpp"
#include "signature_slam/sampler/sampler.hpp"

namespace signature_slam {
namespace {

struct TrueCluster {
  Eigen::Vector3d mu;
  double sd;                  // m, isotropic spread
  std::vector<double> delta;  // colour probabilities over V bins
  double lambda;              // angle rate
};

struct Scene {
  Observations obs;
  std::vector<std::int64_t> truth;
};

// Points drawn from F(. | theta_k) (docs/model.md section 2), in random order; colour_k = 10.
Scene draw_scene(const std::vector<TrueCluster>& clusters, int per_cluster, Rng& rng,
                 bool colour = true) {
  const int v = static_cast<int>(clusters.front().delta.size());
  const int n = per_cluster * static_cast<int>(clusters.size());
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  Scene scene;
  scene.obs.positions.resize(n, 3);
  scene.obs.angles.resize(n);
  if (colour) scene.obs.colour_counts = ColourCounts::Zero(n, v);
  scene.obs.colour_k = colour ? 10 : 0;
  scene.truth.resize(static_cast<std::size_t>(n));
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int i = 0; i < n; ++i) {
    const int row = order[static_cast<std::size_t>(i)];
    const auto k = static_cast<std::size_t>(i / per_cluster);
    const TrueCluster& c = clusters[k];
    scene.truth[static_cast<std::size_t>(row)] = static_cast<std::int64_t>(k);
    for (int d = 0; d < 3; ++d) scene.obs.positions(row, d) = c.mu[d] + c.sd * normal(rng);
    scene.obs.angles[row] = std::exponential_distribution<double>(c.lambda)(rng);
    std::discrete_distribution<int> bin(c.delta.begin(), c.delta.end());
    for (int j = 0; colour && j < 10; ++j) ++scene.obs.colour_counts(row, bin(rng));
  }
  return scene;
}

std::vector<double> peaked(int bin, int v = 8) {
  std::vector<double> delta(static_cast<std::size_t>(v), 0.02);
  delta[static_cast<std::size_t>(bin)] = 1.0 - 0.02 * (v - 1);
  return delta;
}

std::vector<TrueCluster> separated() {
  return {{{0.0, 0.0, 1.0}, 0.03, peaked(0), 4.0},
          {{0.4, 0.0, 1.2}, 0.03, peaked(1), 1.0},
          {{-0.4, 0.1, 1.1}, 0.04, peaked(2), 2.0},
          {{0.0, 0.4, 1.5}, 0.03, peaked(3), 3.0},
          {{0.3, -0.4, 0.9}, 0.02, peaked(4), 1.5}};
}

std::vector<std::int64_t> predicted_labels(const FrameResult& r, std::size_t n) {
  std::vector<std::int64_t> out(n, -1);
  for (const ClusterSummary& c : r.clusters)
    for (std::uint32_t i : c.point_indices) out[i] = static_cast<std::int64_t>(c.id);
  return out;
}

struct RunScores {
  std::size_t clusters;
  double ari;
};

// One first-frame step on each of `runs` scenes drawn with their own seeds.
std::vector<RunScores> score_runs(const std::vector<TrueCluster>& truth, int per_cluster,
                                  bool colour, int runs, const SamplerConfig& config) {
  std::vector<RunScores> out;
  for (int seed = 0; seed < runs; ++seed) {
    Rng data_rng(static_cast<std::uint64_t>(1000 + seed));
    const Scene scene = draw_scene(truth, per_cluster, data_rng, colour);
    SmcSampler sampler{config};
    Rng rng(static_cast<std::uint64_t>(seed));
    const FrameResult r = sampler.step(scene.obs, rng);
    out.push_back({r.clusters.size(),
                   clustering_scores(scene.truth, predicted_labels(r, scene.obs.size())).ari});
  }
  return out;
}

TEST(Sampler, RecoversWellSeparatedClusters) {
  Rng data_rng(1);
  const Scene scene = draw_scene(separated(), 200, data_rng);
  SmcSampler sampler{SamplerConfig{}};
  Rng rng(42);
  const FrameResult r = sampler.step(scene.obs, rng);
  const auto labels = predicted_labels(r, scene.obs.size());
  EXPECT_EQ(std::count(labels.begin(), labels.end(), -1), 0);  // every point in one cluster
  std::size_t total = 0;
  for (const ClusterSummary& c : r.clusters) {
    total += c.n_points;
    EXPECT_EQ(c.stats.n, static_cast<double>(c.n_points));
    EXPECT_NEAR(c.colour_probs.sum(), 1.0, 1e-12);
    EXPECT_GT(c.lambda, 0.0);
    EXPECT_TRUE(c.sigma.allFinite());
  }
  EXPECT_EQ(total, scene.obs.size());
}

// The model-level tests below run at the tuned defaults and at neutral priors: the weakest proper
// shape prior (nu0 = d + 2 = 5 pseudo-points, the same (2 cm)^2 prior mean of Sigma), a flat
// colour prior (q0 = 1) and a unit Gamma(1, 1) angle prior. Their requirements are the same for
// both; the figures in the comments are the defaults', the neutral priors' where they differ.
class SamplerAtPriors : public ::testing::TestWithParam<bool> {
 protected:
  static SamplerConfig config() {
    SamplerConfig c;
    if (!GetParam()) return c;
    c.prior.nu0 = 5.0;
    c.prior.psi0 = Eigen::Matrix3d::Identity() * 0.0004;  // (nu0 - 4) (2 cm)^2
    c.prior.q0 = 1.0;
    c.prior.a0 = 1.0;
    c.prior.b0 = 1.0;
    return c;
  }
};

INSTANTIATE_TEST_SUITE_P(Priors, SamplerAtPriors, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& param) {
                           return param.param ? "Neutral" : "Defaults";
                         });

TEST_P(SamplerAtPriors, RecoversWellSeparatedClusters) {
  // Over 10 scenes: the right number of clusters in at least 9 and ARI >= 0.95 in those (on 30
  // scenes one run split a cluster: 6 clusters, ARI 0.945; neutral: 10 of 10 exact), ARI >= 0.9
  // in every run.
  int right = 0;
  for (const RunScores& run : score_runs(separated(), 200, true, 10, config())) {
    EXPECT_GE(run.ari, 0.9);
    right += run.clusters == 5 && run.ari >= 0.95;
  }
  EXPECT_GE(right, 9);
}

TEST_P(SamplerAtPriors, SeparatesClustersOverlappingInSpaceByColourAndAngle) {
  // Two clusters at the same place with the same 5 cm spread: only colour tells them apart. At
  // the defaults (q0 = 4) 9 of the 10 scenes come out exact; in the other the (2 cm)^2 shape prior
  // of nu0 = 50 pseudo-points cuts spatial pieces off (5 clusters, ARI 0.74); neutral: 8 exact,
  // two of 3 clusters (ARI 0.997, 0.899). Required: ARI >= 0.7 in every run, exact (2 clusters,
  // ARI >= 0.95) in at least 8, mean >= 0.9.
  const std::vector<TrueCluster> truth = {{{0.0, 0.0, 1.0}, 0.05, peaked(0), 1.0},
                                          {{0.0, 0.0, 1.0}, 0.05, peaked(5), 1.0}};
  double sum = 0.0;
  int exact = 0;
  for (const RunScores& run : score_runs(truth, 300, true, 10, config())) {
    EXPECT_GE(run.ari, 0.7);
    sum += run.ari;
    exact += run.clusters == 2 && run.ari >= 0.95;
  }
  EXPECT_GE(exact, 8);
  EXPECT_GE(sum / 10.0, 0.9);
}

TEST_P(SamplerAtPriors, OverlappingClustersWithoutColourResolvedByPosition) {
  // Two Gaussians of sd 3 cm whose centres are 4 sd apart, no colour, equal angle rates: their
  // tails overlap. The Bayes classifier errs on e = Phi(-2) = 2.3 % of the points, an ARI of
  // about (1 - 2e)^2 = 0.91 for two equal clusters. Known limitation: when the sequential pass
  // starts a cluster between the two, it absorbs both and single-site Gibbs sweeps cannot split
  // it again (11 of 30 scenes ended as one cluster; neutral: 6 of 10 resolved). Required: two
  // clusters with ARI >= 0.81 in at least half of 10 runs.
  const std::vector<TrueCluster> truth = {{{0.0, 0.0, 1.0}, 0.03, peaked(0), 2.0},
                                          {{0.12, 0.0, 1.0}, 0.03, peaked(0), 2.0}};
  int resolved = 0;
  for (const RunScores& run : score_runs(truth, 300, false, 10, config())) {
    EXPECT_LE(run.clusters, 3u);
    resolved += run.clusters == 2 && run.ari >= 0.81;
  }
  EXPECT_GE(resolved, 5);
}

TEST(Sampler, HeavilyOverlappingClustersAreNotFragmented) {
  // Centres 1.5 sd apart: the pair is close to one Gaussian. Whether it is one or two clusters,
  // it must not be shattered into many: at most two clusters of 30 points or more, holding at
  // least 97 % of the points (a tail point may open a cluster of its own, as the DP allows).
  const std::vector<TrueCluster> truth = {{{0.0, 0.0, 1.0}, 0.04, peaked(0), 2.0},
                                          {{0.06, 0.0, 1.0}, 0.04, peaked(0), 2.0}};
  Rng data_rng(3);
  const Scene scene = draw_scene(truth, 300, data_rng, false);
  SmcSampler sampler{SamplerConfig{}};
  Rng rng(5);
  const FrameResult r = sampler.step(scene.obs, rng);
  std::size_t big = 0;
  std::size_t in_big = 0;
  for (const ClusterSummary& c : r.clusters) {
    if (c.n_points < 30) continue;
    ++big;
    in_big += c.n_points;
  }
  EXPECT_GE(big, 1u);
  EXPECT_LE(big, 2u);
  EXPECT_GE(static_cast<double>(in_big), 0.97 * static_cast<double>(scene.obs.size()));
}

TEST(Sampler, ClusterThatStopsReceivingPointsDiesAndItsIdIsNotReused) {
  const std::vector<TrueCluster> all = separated();
  const std::vector<TrueCluster> first_two(all.begin(), all.begin() + 2);
  const std::vector<TrueCluster> only_first(all.begin(), all.begin() + 1);
  SamplerConfig cfg;
  cfg.rho = 0.5;
  SmcSampler sampler(cfg);
  Rng rng(8);
  Rng data_rng(9);
  const Scene both = draw_scene(first_two, 150, data_rng);
  const FrameResult r0 = sampler.step(both.obs, rng);
  ASSERT_EQ(r0.clusters.size(), 2u);
  std::set<std::uint64_t> seen;
  for (const auto& c : r0.clusters) seen.insert(c.id);
  // Which id holds the first cluster's points (truth label 0)?
  const auto labels0 = predicted_labels(r0, both.obs.size());
  const auto at = std::find(both.truth.begin(), both.truth.end(), 0) - both.truth.begin();
  const std::uint64_t first_id = static_cast<std::uint64_t>(labels0[static_cast<std::size_t>(at)]);
  // 150 remembered points halve every frame: after 12 frames E[m] = 150 / 4096 < 0.04, and the
  // probability that any one of the 150 survives is 1 - (1 - 2^-12)^150 < 4 %; 25 frames make it
  // < 1e-5.
  std::size_t alive_before = 0;
  for (int t = 0; t < 25; ++t) {
    const Scene one = draw_scene(only_first, 150, data_rng);
    const FrameResult r = sampler.step(one.obs, rng);
    ASSERT_EQ(r.clusters.size(), 1u);
    EXPECT_EQ(r.clusters.front().id, first_id) << "frame " << t;
    if (t == 0) alive_before = r.diag.clusters_alive;
    seen.insert(r.clusters.front().id);
  }
  EXPECT_EQ(alive_before, 2u);
  // The second object comes back: a new cluster with a new id.
  const FrameResult back = sampler.step(both.obs, rng);
  ASSERT_EQ(back.clusters.size(), 2u);
  for (const auto& c : back.clusters) {
    if (c.id == first_id) continue;
    EXPECT_EQ(seen.count(c.id), 0u) << "id " << c.id << " reused";
  }
}

TEST(Sampler, EmptyFrameOnlyAgesClusters) {
  SamplerConfig cfg;
  cfg.rho = 0.5;
  SmcSampler sampler(cfg);
  Rng rng(10);
  Rng data_rng(11);
  const Scene scene = draw_scene(separated(), 100, data_rng);
  sampler.step(scene.obs, rng);
  Observations empty;
  empty.angles.resize(0);
  std::size_t alive = 5;
  for (int t = 0; t < 30 && alive > 0; ++t) {
    const FrameResult r = sampler.step(empty, rng);
    EXPECT_TRUE(r.clusters.empty());
    EXPECT_FALSE(r.diag.resampled);
    EXPECT_LE(r.diag.clusters_alive, alive);
    alive = r.diag.clusters_alive;
  }
  // 100 points halving per frame: all forgotten within 30 frames with probability > 1 - 1e-6.
  EXPECT_EQ(alive, 0u);
}

TEST(Sampler, FrameWithoutColourAfterColourFrames) {
  Rng data_rng(12);
  const Scene with = draw_scene(separated(), 100, data_rng);
  const Scene without = draw_scene(separated(), 100, data_rng, false);
  SmcSampler sampler{SamplerConfig{}};
  Rng rng(13);
  sampler.step(with.obs, rng);
  const FrameResult r = sampler.step(without.obs, rng);
  EXPECT_GE(clustering_scores(without.truth, predicted_labels(r, without.obs.size())).ari, 0.95);
  const FrameResult again = sampler.step(with.obs, rng);
  EXPECT_GE(clustering_scores(with.truth, predicted_labels(again, with.obs.size())).ari, 0.95);
}

// First frame, two points, L = S = 1: the incremental weight is
// log p(x1 | G0) + log[(1 p(x2 | x1) + alpha p(x2 | G0)) / (1 + alpha)] (docs/model.md section 4),
// computed here with the reference predictives.
TEST(Sampler, IncrementalWeightIsTheSequentialPredictive) {
  SamplerConfig cfg;
  cfg.L = 1;
  cfg.S = 1;
  cfg.alpha = 0.7;
  Observations obs;
  obs.positions.resize(2, 3);
  obs.positions << 0.1, 0.0, 1.0, 0.13, 0.02, 1.01;
  obs.angles = Eigen::Vector2d(0.3, 0.5);
  obs.colour_counts.resize(2, 3);
  obs.colour_counts << 2, 1, 0, 0, 3, 0;
  obs.colour_k = 3;
  const ClusterPrior prior = cfg.prior;
  const Eigen::VectorXi c1 = Eigen::Vector3i(2, 1, 0);
  const Eigen::VectorXi c2 = Eigen::Vector3i(0, 3, 0);
  ClusterStats empty(3);
  ClusterStats one(3);
  const std::int32_t bins[2] = {0, 1};
  const std::int32_t counts[2] = {2, 1};
  one.add(obs.positions.row(0).transpose(), SparseColour{bins, counts, 2}, 0.3);
  const Eigen::Vector3d s1 = obs.positions.row(0).transpose();
  const Eigen::Vector3d s2 = obs.positions.row(1).transpose();
  const double p1 = log_predictive(posterior(prior, empty), s1, c1, 0.3);
  const double p2_join = log_predictive(posterior(prior, one), s2, c2, 0.5);
  const double p2_new = log_predictive(posterior(prior, empty), s2, c2, 0.5);
  const double expected =
      p1 + std::log((std::exp(p2_join) + cfg.alpha * std::exp(p2_new)) / (1.0 + cfg.alpha));
  SmcSampler sampler(cfg);
  Rng rng(1);
  EXPECT_NEAR(sampler.step(obs, rng).diag.log_evidence, expected, 1e-9);
}

// A frame after the first, L = S = 1, M = 0 (the transition keeps only a cluster's size m, so
// every surviving cluster predicts as G0 before it gets this frame's points). Frame 1 is one point,
// one cluster with m = 1; deletion (rho = 0.5) leaves m = 1 or kills it. Frame 2 is x2, x3. With
// p0 = p(. | G0) and p23 = p(x3 | x2) (docs/model.md section 4):
//   x2 joins the old cluster (m = 1):
//     log w = log p0(x2) + log[(2 p23 + alpha p0(x3)) / (alpha + 2)]
//   x2 opens a new one, the old cluster kept (m = 1) or deleted (m = 0):
//     log w = log p0(x2) + log[(m p0(x3) + p23 + alpha p0(x3)) / (alpha + m + 1)]
// (the first point's normaliser (m + alpha) p0(x2) / (alpha + m) is p0(x2) whatever m). Every run
// must give one of these to 1e-9, and the old cluster must survive in about half of 400 runs:
// P = 1 - rho = 0.5, standard error 0.025, bound 4 of them.
TEST(Sampler, IncrementalWeightAfterDeletionIsTheSequentialPredictive) {
  SamplerConfig cfg;
  cfg.L = 1;
  cfg.S = 1;
  cfg.M = 0;
  cfg.alpha = 0.7;
  const auto frame = [](std::initializer_list<double> xyz, std::initializer_list<double> angles,
                        std::initializer_list<int> colours) {
    Observations obs;
    const auto n = static_cast<Eigen::Index>(angles.size());
    obs.positions = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(
        xyz.begin(), n, 3);
    obs.angles = Eigen::Map<const Eigen::VectorXd>(angles.begin(), n);
    obs.colour_counts.resize(n, 3);
    for (Eigen::Index i = 0; i < 3 * n; ++i) obs.colour_counts(i / 3, i % 3) = colours.begin()[i];
    obs.colour_k = 3;
    return obs;
  };
  const Observations first = frame({0.1, 0.0, 1.0}, {0.3}, {2, 1, 0});
  const Observations second =
      frame({0.12, 0.01, 1.0, 0.13, 0.02, 1.01}, {0.4, 0.5}, {1, 2, 0, 0, 3, 0});
  const ClusterPrior& prior = cfg.prior;
  const ClusterStats empty(3);
  ClusterStats with_x2(3);
  const std::int32_t bins[2] = {0, 1};
  const std::int32_t counts[2] = {1, 2};
  const Eigen::Vector3d s2 = second.positions.row(0).transpose();
  const Eigen::Vector3d s3 = second.positions.row(1).transpose();
  with_x2.add(s2, SparseColour{bins, counts, 2}, 0.4);
  const double a = cfg.alpha;
  const double p0_x2 =
      std::exp(log_predictive(posterior(prior, empty), s2, Eigen::Vector3i(1, 2, 0), 0.4));
  const double p0_x3 =
      std::exp(log_predictive(posterior(prior, empty), s3, Eigen::Vector3i(0, 3, 0), 0.5));
  const double p23 =
      std::exp(log_predictive(posterior(prior, with_x2), s3, Eigen::Vector3i(0, 3, 0), 0.5));
  const double joined = std::log(p0_x2 * (2.0 * p23 + a * p0_x3) / (a + 2.0));
  const auto opened = [&](double m) {
    return std::log(p0_x2 * (m * p0_x3 + p23 + a * p0_x3) / (a + m + 1.0));
  };
  constexpr int kRuns = 400;
  int survived = 0;
  for (int seed = 0; seed < kRuns; ++seed) {
    SmcSampler sampler(cfg);
    Rng rng(static_cast<std::uint64_t>(seed));
    const std::uint64_t old_id = sampler.step(first, rng).clusters.at(0).id;
    const FrameResult r = sampler.step(second, rng);
    const double log_w = r.diag.log_evidence;
    const bool x2_joined_old =
        std::any_of(r.clusters.begin(), r.clusters.end(), [&](const ClusterSummary& c) {
          return c.id == old_id &&
                 std::count(c.point_indices.begin(), c.point_indices.end(), 0u) > 0;
        });
    if (x2_joined_old) {
      EXPECT_NEAR(log_w, joined, 1e-9) << "seed " << seed;
      ++survived;
    } else if (std::abs(log_w - opened(1.0)) < 1e-9) {
      ++survived;
    } else {
      EXPECT_NEAR(log_w, opened(0.0), 1e-9) << "seed " << seed;
    }
  }
  EXPECT_NEAR(static_cast<double>(survived) / kRuns, 1.0 - cfg.rho, 0.1);
}

// log marginal likelihood of a set of points: the chain rule over reference predictives.
double log_marginal(const ClusterPrior& prior, const Observations& obs,
                    const std::vector<int>& members) {
  ClusterStats stats(obs.colour_bins());
  double out = 0.0;
  for (int i : members) {
    const Eigen::Vector3d s = obs.positions.row(i).transpose();
    const Eigen::VectorXi c = obs.colour_counts.row(i).transpose();
    out += log_predictive(posterior(prior, stats), s, c, obs.angles[i]);
    std::vector<std::int32_t> bins, counts;
    for (int j = 0; j < c.size(); ++j) {
      if (c[j] == 0) continue;
      bins.push_back(j);
      counts.push_back(c[j]);
    }
    stats.add(s, SparseColour{bins.data(), counts.data(), static_cast<int>(bins.size())},
              obs.angles[i]);
  }
  return out;
}

// Canonical form of a partition: each point's label renumbered by first appearance.
std::vector<int> canonical(const std::vector<std::int64_t>& labels) {
  std::vector<int> out;
  std::vector<std::int64_t> seen;
  for (std::int64_t l : labels) {
    const auto it = std::find(seen.begin(), seen.end(), l);
    out.push_back(static_cast<int>(it - seen.begin()));
    if (it == seen.end()) seen.push_back(l);
  }
  return out;
}

// One particle, many sweeps, and a prior that spreads the posterior over many partitions (so
// that the exact-posterior tests below have power).
SamplerConfig exact_posterior_config() {
  SamplerConfig cfg;
  cfg.L = 1;
  cfg.S = 12;
  cfg.threads = 1;
  cfg.alpha = 1.0;
  cfg.prior.mu0 = Eigen::Vector3d(0.04, 0.0, 1.0);
  cfg.prior.kappa0 = 0.5;
  cfg.prior.nu0 = 6.0;
  cfg.prior.psi0 = Eigen::Matrix3d::Identity() * 0.0008;
  return cfg;
}

// After many rejuvenation sweeps (split-merge moves, then a Gibbs sweep; the moves alone are
// checked in test_split_merge) the partition of a first frame is a draw from the exact posterior
// p(partition | x) ∝ alpha^K prod_k (n_k - 1)! p(x_k) (CRP prior x collapsed marginals),
// enumerated here over the 15 partitions of 4 points. Frequencies within 5 binomial standard
// errors (plus 0.005 for the finite burn-in).
TEST(Sampler, GibbsSweepsSampleTheExactPartitionPosterior) {
  const SamplerConfig cfg = exact_posterior_config();
  Observations obs;
  obs.positions.resize(4, 3);
  obs.positions << 0.0, 0.0, 1.0, 0.02, 0.01, 1.0, 0.05, 0.0, 1.02, 0.08, -0.02, 1.0;
  obs.angles = Eigen::Vector4d(0.2, 0.4, 0.3, 0.9);
  obs.colour_counts.resize(4, 2);
  obs.colour_counts << 2, 0, 1, 1, 0, 2, 0, 2;
  obs.colour_k = 2;
  const ClusterPrior prior = cfg.prior;
  // All partitions of {0, 1, 2, 3} as restricted growth strings.
  std::map<std::vector<int>, double> exact;
  double total = 0.0;
  for (int code = 0; code < 256; ++code) {
    std::vector<int> labels = {0, (code >> 0) & 3, (code >> 2) & 3, (code >> 4) & 3};
    if ((code >> 6) != 0) continue;
    bool valid = true;
    int top = 0;
    for (int i = 1; i < 4; ++i) {
      valid = valid && labels[i] <= top + 1;
      top = std::max(top, labels[i]);
    }
    if (!valid) continue;
    double log_p = 0.0;
    for (int k = 0; k <= top; ++k) {
      std::vector<int> members;
      for (int i = 0; i < 4; ++i)
        if (labels[i] == k) members.push_back(i);
      log_p += std::log(cfg.alpha) + std::lgamma(static_cast<double>(members.size())) +
               log_marginal(prior, obs, members);
    }
    exact[labels] = std::exp(log_p);
    total += std::exp(log_p);
  }
  ASSERT_EQ(exact.size(), 15u);
  double largest = 0.0;
  for (const auto& entry : exact) largest = std::max(largest, entry.second / total);
  ASSERT_LT(largest, 0.5);  // mass spread over several partitions
  std::map<std::vector<int>, int> counts;
  const int runs = 3000;
  Rng rng(77);
  for (int r = 0; r < runs; ++r) {
    SmcSampler sampler(cfg);
    const FrameResult res = sampler.step(obs, rng);
    ++counts[canonical(predicted_labels(res, 4))];
  }
  for (const auto& [labels, p] : exact) {
    const double prob = p / total;
    const double freq = static_cast<double>(counts[labels]) / runs;
    EXPECT_NEAR(freq, prob, 5.0 * std::sqrt(prob * (1.0 - prob) / runs) + 0.005)
        << "partition " << labels[0] << labels[1] << labels[2] << labels[3];
  }
}

// With segments (docs/model.md section 1b) the sweeps move a segment's points together: the
// partition of a first frame is then a draw from the same exact posterior restricted to the
// partitions that keep each segment whole. Five points, the first two one segment: the 15
// partitions of 5 points with points 0 and 1 together, enumerated over all 52.
TEST(Sampler, BlockMovesOverSegmentsSampleTheRestrictedExactPosterior) {
  const SamplerConfig cfg = exact_posterior_config();
  constexpr int kPoints = 5;
  Observations obs;
  obs.positions.resize(kPoints, 3);
  obs.positions << 0.0, 0.0, 1.0, 0.01, 0.01, 1.0, 0.02, 0.01, 1.0, 0.05, 0.0, 1.02, 0.08, -0.02,
      1.0;
  obs.angles.resize(kPoints);
  obs.angles << 0.2, 0.25, 0.4, 0.3, 0.9;
  obs.colour_counts.resize(kPoints, 2);
  obs.colour_counts << 2, 0, 2, 0, 1, 1, 0, 2, 0, 2;
  obs.colour_k = 2;
  obs.segment = {0, 0, 1, 2, 3};
  std::map<std::vector<int>, double> exact;
  double total = 0.0;
  int partitions = 0;
  std::vector<int> labels(kPoints, 0);
  for (int code = 0; code < 625; ++code) {  // labels 1..4 in base 5, restricted growth strings
    bool valid = true;
    int top = 0;
    for (int i = 1, c = code; i < kPoints; ++i, c /= 5) {
      labels[static_cast<std::size_t>(i)] = c % 5;
      valid = valid && labels[static_cast<std::size_t>(i)] <= top + 1;
      top = std::max(top, labels[static_cast<std::size_t>(i)]);
    }
    if (!valid) continue;
    ++partitions;
    if (labels[0] != labels[1]) continue;
    double log_p = 0.0;
    for (int k = 0; k <= top; ++k) {
      std::vector<int> members;
      for (int i = 0; i < kPoints; ++i)
        if (labels[static_cast<std::size_t>(i)] == k) members.push_back(i);
      log_p += std::log(cfg.alpha) + std::lgamma(static_cast<double>(members.size())) +
               log_marginal(cfg.prior, obs, members);
    }
    exact[labels] = std::exp(log_p);
    total += std::exp(log_p);
  }
  ASSERT_EQ(partitions, 52);
  ASSERT_EQ(exact.size(), 15u);
  double largest = 0.0;
  for (const auto& entry : exact) largest = std::max(largest, entry.second / total);
  ASSERT_LT(largest, 0.5);
  std::map<std::vector<int>, int> counts;
  const int runs = 2000;
  Rng rng(78);
  for (int r = 0; r < runs; ++r) {
    SmcSampler sampler(cfg);
    ++counts[canonical(predicted_labels(sampler.step(obs, rng), kPoints))];
  }
  int outside = runs;
  for (const auto& [partition, p] : exact) {
    const double prob = p / total;
    const double freq = static_cast<double>(counts[partition]) / runs;
    outside -= counts[partition];
    EXPECT_NEAR(freq, prob, 5.0 * std::sqrt(prob * (1.0 - prob) / runs) + 0.005);
  }
  EXPECT_EQ(outside, 0);  // never a partition that splits the segment
}

TEST(Sampler, SameSeedSameOutputWhateverTheThreads) {
  Rng data_rng(14);
  const Scene a = draw_scene(separated(), 80, data_rng);
  const Scene b = draw_scene(separated(), 80, data_rng);
  const auto run = [&](int threads) {
    SamplerConfig cfg;
    cfg.threads = threads;
    SmcSampler sampler(cfg);
    Rng rng(99);
    std::vector<FrameResult> out;
    for (const Scene* s : {&a, &b, &a}) out.push_back(sampler.step(s->obs, rng));
    return out;
  };
  const auto one = run(1);
  const auto two = run(2);
  const auto again = run(2);
  for (const auto* other : {&two, &again}) {
    for (std::size_t t = 0; t < one.size(); ++t) {
      const FrameResult& x = one[t];
      const FrameResult& y = (*other)[t];
      EXPECT_EQ(x.diag.log_weights, y.diag.log_weights);
      ASSERT_EQ(x.clusters.size(), y.clusters.size());
      for (std::size_t k = 0; k < x.clusters.size(); ++k) {
        EXPECT_EQ(x.clusters[k].id, y.clusters[k].id);
        EXPECT_EQ(x.clusters[k].point_indices, y.clusters[k].point_indices);
        EXPECT_EQ(x.clusters[k].mu, y.clusters[k].mu);
        EXPECT_EQ(x.clusters[k].sigma, y.clusters[k].sigma);
      }
    }
  }
}

TEST(Sampler, WeightsNormalisedAndEssInRange) {
  SamplerConfig cfg;
  cfg.L = 6;
  cfg.ess_fraction = 0.9;
  SmcSampler sampler(cfg);
  Rng rng(15);
  Rng data_rng(16);
  bool resampled = false;
  for (int t = 0; t < 5; ++t) {
    const Scene s = draw_scene(separated(), 60, data_rng);
    const FrameResult r = sampler.step(s.obs, rng);
    ASSERT_EQ(r.diag.log_weights.size(), 6u);
    double sum = 0.0;
    double sum_sq = 0.0;
    for (double lw : r.diag.log_weights) {
      sum += std::exp(lw);
      sum_sq += std::exp(2.0 * lw);
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
    EXPECT_NEAR(r.diag.ess, 1.0 / sum_sq, 1e-9);
    EXPECT_GE(r.diag.ess, 1.0);
    EXPECT_LE(r.diag.ess, 6.0);
    EXPECT_EQ(r.diag.resampled, r.diag.ess < 0.9 * 6);
    EXPECT_EQ(r.diag.log_weights[r.diag.best_particle],
              *std::max_element(r.diag.log_weights.begin(), r.diag.log_weights.end()));
    EXPECT_GT(r.diag.evaluations, 0u);
    resampled = resampled || r.diag.resampled;
  }
  EXPECT_TRUE(resampled);
}

TEST(Sampler, TheTransitionLeavesTheBaseMeasureInvariant) {
  // docs/model.md section 3, step 2: from theta ~ G0 (a cluster with no points), M = 20 auxiliary
  // points z ~ F(. | theta) and theta' ~ G0 | z, theta' ~ G0 again, however often it is applied.
  // Over 20,000 chains of two transitions the draws of theta' must have G0's moments (defaults:
  // mu0 = 0, E Sigma = Psi0 / (nu0 - 4) = 0.0004 I m^2, E delta = 1 / V, E lambda = a0 / b0 = 2).
  // Standard errors of the means: mu 0.0032 m (Var mu = E Sigma / kappa0 = 0.2 m^2), Sigma's
  // diagonal 0.15 % (IW variance 2 Psi^2 / ((nu0 - 4)^2 (nu0 - 6))), lambda 0.01 (Var = a0 / b0^2);
  // the bounds are 4 to 8 of them. A transition that kept the old statistics or drew z from the
  // wrong theta would pile points up and shrink Sigma and the spread of mu.
  const SamplerConfig cfg;
  const ClusterPrior& prior = cfg.prior;
  constexpr int kBins = 9, kColourK = 10, kChains = 20000;
  Rng rng(33);
  Eigen::Vector3d mu_sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sigma_sum = Eigen::Matrix3d::Zero();
  Eigen::VectorXd delta_sum = Eigen::VectorXd::Zero(kBins);
  double lambda_sum = 0.0, mu_sq = 0.0;
  for (int c = 0; c < kChains; ++c) {
    ClusterStats stats(kBins);
    for (int step = 0; step < 2; ++step) {
      stats = detail::transition(stats, prior, cfg.M, kBins, kColourK, rng);
    }
    ASSERT_EQ(stats.n(), static_cast<double>(cfg.M));
    const Theta theta = draw_theta(posterior(prior, stats), rng);
    mu_sum += theta.mu;
    mu_sq += theta.mu.squaredNorm();
    sigma_sum += theta.sigma;
    delta_sum += theta.delta;
    lambda_sum += theta.lambda;
  }
  const Eigen::Matrix3d expected_sigma = prior.psi0 / (prior.nu0 - 4.0);
  EXPECT_LT((mu_sum / kChains - prior.mu0).cwiseAbs().maxCoeff(), 0.013);
  EXPECT_NEAR(mu_sq / kChains, expected_sigma.trace() / prior.kappa0,
              0.05 * expected_sigma.trace() / prior.kappa0);
  EXPECT_LT((sigma_sum / kChains - expected_sigma).norm(), 0.01 * expected_sigma.norm());
  for (int j = 0; j < kBins; ++j) EXPECT_NEAR(delta_sum[j] / kChains, 1.0 / kBins, 0.003);
  EXPECT_NEAR(lambda_sum / kChains, prior.a0 / prior.b0, 0.04);
}

TEST(Sampler, SystematicResamplingPicksInProportionToTheWeights) {
  // L = 7 particles. Over R draws of the one uniform u in [0, 1/L), particle i must be picked
  // L w_i times on average (the expectation over u is exact: its pointers cover L w_i of [0, 1)
  // in length 1/L each), and floor(L w_i) or ceil(L w_i) times in every draw. Pearson's statistic
  // of the total picks against R L w_i, 6 degrees of freedom: below 22.46, the 99.9 % quantile of
  // chi-square(6) (systematic resampling has less variance than multinomial, so its statistic is
  // well below; picking by sqrt(w) instead gives 22,000 here, uniformly 160,000).
  const std::vector<double> w = {0.02, 0.08, 0.30, 0.05, 0.25, 0.20, 0.10};
  const std::size_t L = w.size();
  std::vector<double> log_w(L);
  for (std::size_t i = 0; i < L; ++i) log_w[i] = std::log(w[i]);
  Rng rng(21);
  std::uniform_real_distribution<double> uniform(0.0, 1.0 / static_cast<double>(L));
  constexpr int kDraws = 20000;
  std::vector<double> total(L, 0.0);
  for (int r = 0; r < kDraws; ++r) {
    const std::vector<std::size_t> picks = detail::systematic_picks(log_w, uniform(rng));
    ASSERT_EQ(picks.size(), L);
    std::vector<int> count(L, 0);
    for (const std::size_t j : picks) ++count[j];
    for (std::size_t i = 0; i < L; ++i) {
      const double expected = static_cast<double>(L) * w[i];
      EXPECT_GE(count[i], static_cast<int>(std::floor(expected + 1e-9))) << "particle " << i;
      EXPECT_LE(count[i], static_cast<int>(std::ceil(expected - 1e-9))) << "particle " << i;
      total[i] += count[i];
    }
  }
  double chi2 = 0.0;
  for (std::size_t i = 0; i < L; ++i) {
    const double expected = kDraws * static_cast<double>(L) * w[i];
    chi2 += (total[i] - expected) * (total[i] - expected) / expected;
  }
  EXPECT_LT(chi2, 22.46);
}

std::string config_error(SamplerConfig cfg) {
  try {
    SmcSampler sampler(cfg);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// The keys of earlier versions (the thesis's symbols) are refused with the key that replaced them.
TEST(Sampler, OldKeysNameTheirNewName) {
  const auto error = test::config_error<SamplerConfig>;
  EXPECT_EQ(error("sampler: {L: 8}"), "sampler/L: renamed to sampler/particles");
  EXPECT_EQ(error("sampler: {S: 3}"), "sampler/S: renamed to sampler/sweeps");
  EXPECT_EQ(error("sampler: {M: 10}"), "sampler/M: renamed to sampler/aux_points");
  EXPECT_EQ(error("sampler: {q0: 2}"), "sampler/q0: renamed to sampler/prior_colour_counts");
  EXPECT_EQ(error("sampler: {Psi0: [1, 0, 0, 0, 1, 0, 0, 0, 1]}"),
            "sampler/Psi0: renamed to sampler/prior_cov_scale");
  const SamplerConfig loaded = load_config<SamplerConfig>(YamlParamSource::from_string(
      "sampler: {particles: 8, sweeps: 3, aux_points: 10, prior_colour_counts: 2}"));
  EXPECT_EQ(loaded.L, 8);
  EXPECT_EQ(loaded.S, 3);
  EXPECT_EQ(loaded.M, 10);
  EXPECT_EQ(loaded.prior.q0, 2.0);
}

TEST(Sampler, RefusesBadParameters) {
  EXPECT_EQ(config_error(SamplerConfig{}), "");
  SamplerConfig c;
  c.alpha = 0.0;
  EXPECT_NE(config_error(c).find("sampler/concentration"), std::string::npos);
  c = SamplerConfig{};
  c.rho = 1.0;
  EXPECT_NE(config_error(c).find("sampler/deletion_probability"), std::string::npos);
  c.rho = -0.1;
  EXPECT_NE(config_error(c).find("sampler/deletion_probability"), std::string::npos);
  c = SamplerConfig{};
  c.L = 0;
  EXPECT_NE(config_error(c).find("sampler/particles"), std::string::npos);
  c = SamplerConfig{};
  c.S = 0;
  EXPECT_NE(config_error(c).find("sampler/sweeps"), std::string::npos);
  c = SamplerConfig{};
  c.M = -1;
  EXPECT_NE(config_error(c).find("sampler/aux_points"), std::string::npos);
  c = SamplerConfig{};
  c.prior.nu0 = 4.0;
  EXPECT_NE(config_error(c).find("sampler/prior_cov_dof"), std::string::npos);
  c = SamplerConfig{};
  c.prior.psi0(1, 1) = 0.0;
  EXPECT_NE(config_error(c).find("sampler/prior_cov_scale"), std::string::npos);
  c = SamplerConfig{};
  c.ess_fraction = 1.5;
  EXPECT_NE(config_error(c).find("sampler/ess_fraction"), std::string::npos);
  c = SamplerConfig{};
  c.threads = 0;
  EXPECT_NE(config_error(c).find("sampler/threads"), std::string::npos);
}

std::string step_error(const Observations& obs) {
  SmcSampler sampler{SamplerConfig{}};
  Rng rng(1);
  try {
    sampler.step(obs, rng);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Sampler, RefusesMalformedObservations) {
  Rng data_rng(17);
  const Scene good = draw_scene(separated(), 10, data_rng);
  EXPECT_EQ(step_error(good.obs), "");
  Observations o = good.obs;
  o.positions(3, 1) = std::nan("");
  EXPECT_NE(step_error(o).find("positions contain NaN"), std::string::npos);
  o = good.obs;
  o.positions(0, 2) = 2e4;
  EXPECT_NE(step_error(o).find("within 10 km"), std::string::npos);
  o = good.obs;
  o.angles[2] = std::numeric_limits<double>::infinity();
  EXPECT_NE(step_error(o).find("angles contain NaN"), std::string::npos);
  o = good.obs;
  o.angles[2] = -0.1;
  EXPECT_NE(step_error(o).find("angles must be >= 0"), std::string::npos);
  o = good.obs;
  o.angles[1] = 2e6;
  EXPECT_NE(step_error(o).find("angles must be <= 1e6"), std::string::npos);
  o = good.obs;
  o.colour_k = 5000;
  EXPECT_NE(step_error(o).find("colour_k must be <= 1000"), std::string::npos);
  o = good.obs;
  o.angles.resize(4);
  EXPECT_NE(step_error(o).find("angles has 4 entries"), std::string::npos);
  o = good.obs;
  o.colour_counts(0, 0) += 1;
  EXPECT_NE(step_error(o).find("do not sum to colour_k"), std::string::npos);
  o = good.obs;
  o.colour_counts(0, 0) = -o.colour_counts(0, 0) - 1;
  EXPECT_NE(step_error(o).find("negative colour count"), std::string::npos);
  o = good.obs;
  o.colour_k = 0;
  EXPECT_NE(step_error(o).find("colour_k must be > 0"), std::string::npos);
  o = good.obs;
  o.colour_counts.conservativeResize(5, Eigen::NoChange);
  EXPECT_NE(step_error(o).find("colour_counts has 5 rows"), std::string::npos);
}

}  // namespace
}  // namespace signature_slam
