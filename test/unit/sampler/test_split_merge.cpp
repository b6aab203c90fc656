// The split-merge kernel alone (src/sampler/split_merge.cpp; white-box, through the sampler's
// private header): chains of split-merge moves only, without Gibbs sweeps, end in the exact
// posterior of the frame's assignment (docs/model.md section 3), enumerated here with the reference
// predictives; with a radius that holds every point and with one that holds only the
// neighbours of a point (the local form), in a first frame and beside a cluster from an earlier
// frame (urn size m, auxiliary points z), which the moves leave alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "sampler/internal.hpp"

namespace signature_slam {
namespace {

using detail::Cluster;
using detail::Particle;

struct Point {
  Eigen::Vector3d s;
  Eigen::VectorXi c;  // colour counts over 2 bins, colour_k = 2
  double a;
};

SparseColour sparse(const Eigen::VectorXi& c, std::vector<std::int32_t>& bins,
                    std::vector<std::int32_t>& counts) {
  bins.clear();
  counts.clear();
  for (int j = 0; j < c.size(); ++j) {
    if (c[j] == 0) continue;
    bins.push_back(j);
    counts.push_back(c[j]);
  }
  return SparseColour{bins.data(), counts.data(), static_cast<int>(bins.size())};
}

void add(ClusterStats& stats, const Point& x) {
  std::vector<std::int32_t> bins, counts;
  stats.add(x.s, sparse(x.c, bins, counts), x.a);
}

// Frame points on a line 2 cm apart, and two auxiliary points of the earlier cluster.
std::vector<Point> frame_points(int n) {
  const double angles[5] = {0.2, 0.5, 0.3, 0.9, 0.4};
  const int first_bin[5] = {2, 1, 0, 0, 1};
  std::vector<Point> out;
  for (int i = 0; i < n; ++i)
    out.push_back({Eigen::Vector3d(0.02 * i, 0.005 * (i % 2), 1.0),
                   Eigen::Vector2i(first_bin[i], 2 - first_bin[i]), angles[i]});
  return out;
}

std::vector<Point> auxiliary_points() {
  return {{Eigen::Vector3d(0.01, 0.0, 1.0), Eigen::Vector2i(2, 0), 0.3},
          {Eigen::Vector3d(0.03, 0.01, 1.0), Eigen::Vector2i(1, 1), 0.6}};
}

SamplerConfig config(double radius) {
  SamplerConfig cfg;
  cfg.alpha = 0.8;
  cfg.prior.mu0 = Eigen::Vector3d(0.04, 0.0, 1.0);
  cfg.prior.kappa0 = 0.5;
  cfg.prior.nu0 = 6.0;
  cfg.prior.psi0 = Eigen::Matrix3d::Identity() * 0.0008;
  cfg.split_merge_radius = radius;
  return cfg;
}

// log pi of labels (0 = the earlier cluster, 1.. = clusters born in this frame): the urn factors
// times the chain rule of the reference predictives, each cluster starting from its z.
double log_target(const std::vector<int>& labels, const std::vector<Point>& points,
                  const SamplerConfig& cfg, std::int64_t m) {
  std::map<int, std::vector<int>> blocks;
  for (std::size_t i = 0; i < labels.size(); ++i) blocks[labels[i]].push_back(static_cast<int>(i));
  double out = 0.0;
  for (const auto& [label, members] : blocks) {
    const auto n = static_cast<double>(members.size());
    ClusterStats stats(2);
    if (label == 0) {
      for (const Point& z : auxiliary_points()) add(stats, z);
      out += std::lgamma(static_cast<double>(m) + n) - std::lgamma(static_cast<double>(m));
    } else {
      out += std::log(cfg.alpha) + std::lgamma(n);
    }
    for (int i : members) {
      const Point& x = points[static_cast<std::size_t>(i)];
      out += log_predictive(posterior(cfg.prior, stats), x.s, x.c, x.a);
      add(stats, x);
    }
  }
  return out;
}

// Every labelling of n points whose first `old` points have label 0 (the earlier cluster) and the
// others new labels 1, 2, .. in order of first appearance.
std::vector<std::vector<int>> labellings(int n, int old) {
  std::vector<std::vector<int>> out;
  std::vector<int> labels(static_cast<std::size_t>(n), 0);
  const auto recurse = [&](auto&& self, int i, int top) -> void {
    if (i == n) {
      out.push_back(labels);
      return;
    }
    for (int l = 1; l <= top + 1; ++l) {
      labels[static_cast<std::size_t>(i)] = l;
      self(self, i + 1, std::max(top, l));
    }
  };
  recurse(recurse, old, 0);
  return out;
}

// The cluster holding points first .. last - 1 (and the auxiliary points z when m > 0).
Cluster cluster_of(const std::vector<Point>& points, int first, int last, std::int64_t m,
                   const ClusterPrior& prior, const PredictiveTables& tables) {
  Cluster out;
  out.m = m;
  out.stats = ClusterStats(2);
  if (m > 0)
    for (const Point& z : auxiliary_points()) add(out.stats, z);
  for (int i = first; i < last; ++i) add(out.stats, points[static_cast<std::size_t>(i)]);
  out.n_frame = last - first;
  out.log_urn = std::log(static_cast<double>(m + out.n_frame));
  out.cache.update(prior, out.stats, tables);
  return out;
}

// Runs `runs` chains of `moves` split-merge moves from "points 0 .. old - 1 in a cluster from an
// earlier frame (urn size m), the others in one new cluster" and compares the end states'
// frequencies with the enumerated posterior, given that the earlier cluster keeps its points.
void expect_exact(int n, int old, std::int64_t m, double radius) {
  const SamplerConfig cfg = config(radius);
  const std::vector<Point> points = frame_points(n);
  Observations obs;
  obs.positions.resize(n, 3);
  obs.angles.resize(n);
  obs.colour_counts.resize(n, 2);
  obs.colour_k = 2;
  for (int i = 0; i < n; ++i) {
    obs.positions.row(i) = points[static_cast<std::size_t>(i)].s.transpose();
    obs.angles[i] = points[static_cast<std::size_t>(i)].a;
    obs.colour_counts.row(i) = points[static_cast<std::size_t>(i)].c.transpose();
  }
  PredictiveTables tables;
  detail::Frame frame;
  detail::prepare_frame(obs, cfg, tables, frame);
  const ClusterPrior prior = cfg.prior;
  Particle start;
  if (old > 0) start.clusters.push_back(cluster_of(points, 0, old, m, prior, tables));
  start.clusters.push_back(cluster_of(points, old, n, 0, prior, tables));
  for (int i = 0; i < n; ++i) start.assignment.push_back(old > 0 && i >= old ? 1 : 0);

  std::map<std::vector<int>, double> exact;
  double total = 0.0;
  for (const auto& labels : labellings(n, old)) {
    total += exact[labels] = std::exp(log_target(labels, points, cfg, m));
  }
  std::map<std::vector<int>, int> counts;
  const int runs = 8000;
  Rng rng(31);
  for (int r = 0; r < runs; ++r) {
    Particle p = start;
    detail::split_merge(p, frame, prior, cfg.alpha, cfg.split_merge_radius, 60, rng);
    // Canonical labels: slot 0 is the earlier cluster if any; new clusters by first appearance.
    std::map<int, int> names;
    if (old > 0) names[0] = 0;
    std::vector<int> labels;
    for (int slot : p.assignment) {
      if (names.count(slot) == 0) {
        const int next = static_cast<int>(names.size()) + (old > 0 ? 0 : 1);
        names[slot] = next;
      }
      labels.push_back(names[slot]);
    }
    ++counts[labels];
  }
  double largest = 0.0;
  for (const auto& [labels, weight] : exact) {
    const double prob = weight / total;
    largest = std::max(largest, prob);
    const double freq = static_cast<double>(counts[labels]) / runs;
    EXPECT_NEAR(freq, prob, 5.0 * std::sqrt(prob * (1.0 - prob) / runs) + 0.003);
  }
  EXPECT_LT(largest, 0.6);  // 40 % of the mass or more elsewhere, so the test has power
  int seen = 0;
  for (const auto& entry : counts) seen += exact.count(entry.first) > 0 ? entry.second : 0;
  EXPECT_EQ(seen, runs);  // no end state outside the enumerated support
}

TEST(SplitMerge, FirstFrameGlobalMovesSampleTheExactPosterior) {
  expect_exact(5, 0, 0, 1.0);
}

TEST(SplitMerge, FirstFrameLocalMovesSampleTheExactPosterior) {
  expect_exact(5, 0, 0, 0.05);
}

// The earlier cluster holds point 0 (and its auxiliary points) throughout; the new points next to
// it are partitioned as the posterior says.
TEST(SplitMerge, ClusterFromAnEarlierFrameIsLeftAlone) {
  expect_exact(5, 1, 3, 1.0);
  expect_exact(5, 1, 3, 0.05);
}

}  // namespace
}  // namespace signature_slam
