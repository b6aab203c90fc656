// One particle through one frame: deletion and transition (docs/model.md section 3, steps 1-2), the
// collapsed sequential assignment with its incremental weight, S - 1 Gibbs sweeps, size update.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "sampler/internal.hpp"

namespace signature_slam::detail {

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

namespace {

constexpr double kNegligible = 40.0;  // log of the weight ratio below which a term is dropped

struct Sweeper {
  Particle& p;
  const Frame& frame;
  const ClusterPrior& prior;
  std::vector<double> log_prob;  // per cluster slot, then the new-cluster term last
  long long mass = 0;            // sum over clusters of m + n_frame

  // log of the urn x predictive terms of point i into log_prob; returns their maximum. Terms
  // below max - kNegligible are -infinity (relative weight < e^-40 = 4e-18). The cluster `hint`
  // (the point's previous one) is scored first so that the bound prunes early.
  double score_point(std::size_t i, int hint) {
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

  // The same for unit u (docs/model.md section 1b): a block of b points joins cluster k with
  // the rising factorial of its urn mass times f(B | k) = f(k ∪ B) / f(k), or a new cluster with
  // alpha Gamma(b) f(B). A one-point unit is scored as a point.
  double score(std::size_t u, int hint) {
    const std::uint32_t b = frame.unit_size(u);
    if (b == 1) return score_point(frame.first_point(u), hint);
    const std::size_t k_count = p.clusters.size();
    log_prob.resize(k_count + 1);
    double top = log_prob[k_count] = frame.unit_log_new[u];
    const ClusterStats& block = frame.unit_stats[u];
    for (std::size_t k = 0; k < k_count; ++k) {
      Cluster& cl = p.clusters[k];
      if (!cl.alive) {
        log_prob[k] = -std::numeric_limits<double>::infinity();
        continue;
      }
      ++p.evaluations;
      log_prob[k] = log_rising(static_cast<double>(cl.m + cl.n_frame), b) +
                    log_marginal_union(prior, cl.stats, block, *frame.tables) -
                    cl.marginal(prior, *frame.tables);
      top = std::max(top, log_prob[k]);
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

  void join(std::size_t k, std::size_t u) {
    Cluster& cl = p.clusters[k];
    const std::uint32_t b = frame.unit_size(u);
    if (b == 1) {
      const std::uint32_t i = frame.first_point(u);
      cl.stats.add(Eigen::Vector3d(frame.position(i)), frame.colour(i), frame.angles[i]);
    } else {
      cl.stats.add(frame.unit_stats[u]);
    }
    cl.cache.update(prior, cl.stats, *frame.tables);
    cl.log_f_valid = false;
    cl.n_frame += static_cast<int>(b);
    cl.log_urn = std::log(static_cast<double>(cl.m + cl.n_frame));
    for (std::uint32_t r = frame.unit_begin[u]; r < frame.unit_begin[u + 1]; ++r)
      p.assignment[frame.unit_points[r]] = static_cast<int>(k);
    mass += b;
  }

  void place(std::size_t k, std::size_t u) {
    join(k == p.clusters.size() ? open_cluster(p, frame.colour_bins) : k, u);
  }

  // One Gibbs move of unit u: remove, rescore, reassign (docs/model.md section 3, step 4).
  void move(std::size_t u, Rng& rng) {
    const std::uint32_t i = frame.first_point(u);
    const std::uint32_t b = frame.unit_size(u);
    const auto k_old = static_cast<std::size_t>(p.assignment[i]);
    Cluster& cl = p.clusters[k_old];
    const ClusterStats::Moments saved = cl.stats.moments();
    const PredictiveCache saved_cache = cl.cache;
    const bool saved_valid = cl.log_f_valid;
    const double saved_log_f = cl.log_f;
    if (b == 1) {
      cl.stats.remove(Eigen::Vector3d(frame.position(i)), frame.colour(i), frame.angles[i]);
    } else {
      cl.stats.remove(frame.unit_stats[u]);
    }
    cl.log_f_valid = false;
    cl.n_frame -= static_cast<int>(b);
    mass -= b;
    if (cl.m + cl.n_frame == 0) {
      cl.alive = false;
    } else {
      cl.log_urn = std::log(static_cast<double>(cl.m + cl.n_frame));
      cl.cache.update(prior, cl.stats, *frame.tables);
    }
    const std::size_t k_new = choose(score(u, static_cast<int>(k_old)), rng).first;
    if (k_new == k_old) {
      if (b == 1) {
        cl.stats.restore(saved, frame.colour(i));
      } else {
        cl.stats.restore(saved, frame.unit_stats[u]);
      }
      cl.cache = saved_cache;
      cl.log_f_valid = saved_valid;
      cl.log_f = saved_log_f;
      cl.n_frame += static_cast<int>(b);
      cl.log_urn = std::log(static_cast<double>(cl.m + cl.n_frame));
      mass += b;
      return;
    }
    place(k_new, u);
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
    cl.log_f_valid = false;
    cl.log_urn = std::log(static_cast<double>(cl.m));
    sw.mass += cl.m;
  }
  p.assignment.assign(frame.n_points, -1);
  p.increment = 0.0;
  p.evaluations = 0;
  // Sequential pass over the units: log w_t = sum_u log sum_k P(B_u -> k) f(B_u | ...), the urn
  // probability normalised by the rising factorial of alpha + the urn mass (docs/model.md section
  // 4; docs/model.md section 1b).
  for (std::size_t u = 0; u < frame.n_units; ++u) {
    const std::uint32_t first = frame.first_point(u);
    const double top = sw.score(u, first > 0 ? p.assignment[first - 1] : -1);
    const auto [k, log_sum] = sw.choose(top, rng);
    p.increment += log_sum -
                   log_rising(config.alpha + static_cast<double>(sw.mass), frame.unit_size(u)) +
                   frame.unit_log_coef[u];
    sw.place(k, u);
  }
  // Rejuvenation: split-merge moves, then a Gibbs sweep; both leave the target invariant.
  for (int sweep = 1; sweep < config.S; ++sweep) {
    split_merge(p, frame, prior, config.alpha, config.split_merge_radius, config.split_merge, rng);
    for (std::size_t u = 0; u < frame.n_units; ++u) sw.move(u, rng);
  }
  for (Cluster& cl : p.clusters) cl.m += cl.n_frame;
  compact(p);
}

}  // namespace signature_slam::detail
