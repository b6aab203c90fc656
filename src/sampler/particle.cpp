// One particle through one frame: deletion and transition (MODEL.md section 3, steps 1-2), the
// collapsed sequential assignment with its incremental weight, S - 1 Gibbs sweeps, size update.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "sampler/internal.hpp"

namespace signature_slam::detail {

namespace {

constexpr double kNegligible = 40.0;  // log of the weight ratio below which a term is dropped

// The next state of one cluster's statistics: z_1..M ~ F(. | theta), theta ~ posterior (T2 o T1).
// Colour transitions only in a frame with colour; otherwise its counts are carried over.
ClusterStats transition(const ClusterStats& stats, const ClusterPrior& prior, int m,
                        int colour_bins, int colour_k, Rng& rng) {
  Theta theta = draw_theta(posterior(prior, stats), rng);
  ClusterStats next = stats;
  next.clear_position_and_angle();
  if (colour_bins > 0) {
    const bool same_bins = static_cast<int>(stats.colour().size()) == colour_bins;
    next.reset_colour(colour_bins);
    if (!same_bins) theta.delta.resize(0);
    add_auxiliary_points(theta, m, same_bins ? colour_k : 0, rng, next);
  } else {
    add_auxiliary_points(theta, m, 0, rng, next);
  }
  return next;
}

struct Sweeper {
  Particle& p;
  const Frame& frame;
  const ClusterPrior& prior;
  std::vector<double> log_prob;  // per cluster slot, then the new-cluster term last
  long long mass = 0;            // sum over clusters of m + n_frame

  // log of the urn x predictive terms of point i into log_prob; returns their maximum. Terms
  // below max - kNegligible are -infinity (relative weight < e^-40 = 4e-18). The cluster `hint`
  // (the point's previous one) is scored first so that the bound prunes early.
  double score(std::size_t i, int hint) {
    const std::size_t k_count = p.clusters.size();
    log_prob.resize(k_count + 1);
    log_prob[k_count] = frame.log_new[i];
    double top = frame.log_new[i];
    const SparseColour c = frame.colour(i);
    const double* s = frame.position(i);
    const double colour_max = -frame.log_coef[i];
    const auto eval = [&](std::size_t k) {
      const Cluster& cl = p.clusters[k];
      if (!cl.alive) return -std::numeric_limits<double>::infinity();
      ++p.evaluations;
      return cl.log_urn + cl.cache.log_predictive(s, c, frame.angles[i], cl.stats.colour(),
                                                  *frame.tables, top - kNegligible - cl.log_urn,
                                                  colour_max);
    };
    const auto first = static_cast<std::size_t>(hint);
    if (hint >= 0 && first < k_count) top = std::max(top, log_prob[first] = eval(first));
    for (std::size_t k = 0; k < k_count; ++k) {
      if (hint >= 0 && k == first) continue;
      top = std::max(top, log_prob[k] = eval(k));
    }
    return top;
  }

  // Draws a slot from exp(log_prob); k_count = new cluster. Returns it and log sum exp.
  std::pair<std::size_t, double> choose(double top, Rng& rng) {
    double total = 0.0;
    for (double& v : log_prob) total += (v = v < top - kNegligible ? 0.0 : std::exp(v - top));
    double u = std::uniform_real_distribution<double>(0.0, total)(rng);
    std::size_t k = 0;
    while (k + 1 < log_prob.size() && (u -= log_prob[k]) >= 0.0) ++k;
    return {k, top + std::log(total)};
  }

  void join(std::size_t k, std::size_t i) {
    Cluster& cl = p.clusters[k];
    cl.stats.add(Eigen::Vector3d(frame.position(i)), frame.colour(i), frame.angles[i]);
    cl.cache.update(prior, cl.stats, *frame.tables);
    ++cl.n_frame;
    cl.log_urn = std::log(static_cast<double>(cl.m + cl.n_frame));
    p.assignment[i] = static_cast<int>(k);
    ++mass;
  }

  void place(std::size_t k, std::size_t i) {
    join(k == p.clusters.size() ? open_cluster(p, frame.colour_bins) : k, i);
  }

  // One Gibbs move of point i: remove, rescore, reassign (MODEL.md section 3, step 4).
  void move(std::size_t i, Rng& rng) {
    const auto k_old = static_cast<std::size_t>(p.assignment[i]);
    Cluster& cl = p.clusters[k_old];
    const ClusterStats::Moments saved = cl.stats.moments();
    const PredictiveCache saved_cache = cl.cache;
    const Eigen::Vector3d s(frame.position(i));
    cl.stats.remove(s, frame.colour(i), frame.angles[i]);
    --cl.n_frame;
    --mass;
    if (cl.m + cl.n_frame == 0) {
      cl.alive = false;
    } else {
      cl.log_urn = std::log(static_cast<double>(cl.m + cl.n_frame));
      cl.cache.update(prior, cl.stats, *frame.tables);
    }
    const std::size_t k_new = choose(score(i, static_cast<int>(k_old)), rng).first;
    if (k_new == k_old) {
      cl.stats.restore(saved, frame.colour(i));
      cl.cache = saved_cache;
      ++cl.n_frame;
      cl.log_urn = std::log(static_cast<double>(cl.m + cl.n_frame));
      ++mass;
      return;
    }
    place(k_new, i);
  }
};

// Removes dead slots, renumbering the assignment.
void compact(Particle& p) {
  std::vector<int> remap(p.clusters.size(), -1);
  std::size_t kept = 0;
  for (std::size_t k = 0; k < p.clusters.size(); ++k) {
    if (!p.clusters[k].alive) continue;
    remap[k] = static_cast<int>(kept);
    if (kept != k) p.clusters[kept] = std::move(p.clusters[k]);
    ++kept;
  }
  p.clusters.resize(kept);
  for (int& a : p.assignment) a = remap[static_cast<std::size_t>(a)];
}

}  // namespace

std::size_t open_cluster(Particle& p, int colour_bins) {
  Cluster fresh;
  fresh.stats = ClusterStats(colour_bins);
  for (std::size_t k = 0; k < p.clusters.size(); ++k) {
    if (!p.clusters[k].alive) {
      p.clusters[k] = std::move(fresh);
      return k;
    }
  }
  p.clusters.push_back(std::move(fresh));
  return p.clusters.size() - 1;
}

void age_particle(Particle& p, const SamplerConfig& config, const ClusterPrior& prior,
                  int colour_bins, int colour_k, Rng& rng) {
  for (Cluster& cl : p.clusters) {
    cl.n_frame = 0;
    cl.m -= std::binomial_distribution<std::int64_t>(cl.m, config.rho)(rng);
    cl.alive = cl.m > 0;
    if (cl.alive) cl.stats = transition(cl.stats, prior, config.M, colour_bins, colour_k, rng);
  }
  p.assignment.clear();
  compact(p);
}

void sample_frame(Particle& p, const Frame& frame, const SamplerConfig& config,
                  const ClusterPrior& prior, Rng& rng) {
  Sweeper sw{p, frame, prior, {}, 0};
  for (Cluster& cl : p.clusters) {
    if (frame.colour_bins > 0 && static_cast<int>(cl.stats.colour().size()) != frame.colour_bins)
      cl.stats.reset_colour(frame.colour_bins);
    cl.cache.update(prior, cl.stats, *frame.tables);
    cl.log_urn = std::log(static_cast<double>(cl.m));
    sw.mass += cl.m;
  }
  p.assignment.assign(frame.n_points, -1);
  p.increment = 0.0;
  p.evaluations = 0;
  // Sequential pass: log w_t = sum_n log sum_k P(c_n = k) p(x_n | ...) (MODEL.md section 4).
  for (std::size_t i = 0; i < frame.n_points; ++i) {
    const double top = sw.score(i, i > 0 ? p.assignment[i - 1] : -1);
    const auto [k, log_sum] = sw.choose(top, rng);
    p.increment +=
        log_sum - std::log(config.alpha + static_cast<double>(sw.mass)) + frame.log_coef[i];
    sw.place(k, i);
  }
  // Rejuvenation: split-merge moves, then a Gibbs sweep; both leave the target invariant.
  for (int sweep = 1; sweep < config.S; ++sweep) {
    split_merge(p, frame, prior, config.alpha, config.split_merge_radius, config.split_merge, rng);
    for (std::size_t i = 0; i < frame.n_points; ++i) sw.move(i, rng);
  }
  for (Cluster& cl : p.clusters) cl.m += cl.n_frame;
  compact(p);
}

}  // namespace signature_slam::detail
