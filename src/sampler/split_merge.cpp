// Split-merge moves on one frame's partition (docs/model.md section 3, step 4): a local form of the
// sequentially allocated merge-split sampler of Dahl (2003, "An improved merge-split sampler for
// conjugate Dirichlet process mixture models") on the Generalized Polya Urn of the frame.
//
// Target: the frame's assignment given the particle's past (sizes m_k, auxiliary points z_k),
//   pi(c) ∝ prod_{k from earlier frames} Gamma(m_k + n_k) / Gamma(m_k) f(x_k | z_k)
//         * prod_{k born in this frame} alpha Gamma(n_k) f(x_k),
// the urn rule of step 3 multiplied over the points (exchangeable) times the collapsed marginals
// (log_marginal). The Gibbs sweeps target it too.
//
// The moves split and merge only clusters born in this frame; those from earlier frames keep
// their points except for the Gibbs sweeps. (Letting the moves split them too raised the
// cluster count of a static scene seen frame after frame without bound: the parts, old in the
// next frame, can no longer be merged. 200 frames of the milk scene: 36 clusters against 16.)
//
// One move. Draw a point i uniformly; N(i) = the other points within `radius` of i (positions
// only, so N(i) does not depend on the state). Nothing happens if i's cluster C is from an earlier
// frame. With probability 1/2 attempt a split: j uniform in N(i) among the points of C; the
// points W of C in N(i) (j included) are allocated between A (i's side: C without W, plus i) and
// B (started by j), j first and the others in a uniformly random order, each with the restricted
// Gibbs probabilities n_A p(x | A) : n_B p(x | B). Otherwise attempt a merge: j uniform in N(i)
// outside C; if j's cluster B was born in this frame and lies within N(i), propose merging it
// into C. A split of C into A and B is undone exactly by the merge attempt with the same (i, j),
// and vice versa, so the Metropolis-Hastings ratio of a split is
//   pi(A, B) / pi(C) * P(j | i, after) / P(j | i, before) / q(A, B),
// q being the product of the allocation probabilities; a merge uses the inverse, q evaluated by
// replaying the allocation that recreates the current A and B in a random order. P(j | i) =
// 1 / |C ∩ N(i)| before a split and 1 / |N(i) \ A| after it. The predictive caches of A and B
// are refreshed when their sizes have grown by 1/8 (a deterministic rule, so q stays exact).
//
// With segments (docs/model.md section 1b) every "point" above is a unit, a segment's points
// taken together: N(i) holds the units whose mean lies within `radius` of unit i's, the counts
// of P(j | i) are units, and a unit of b points joins a side of n points with the rising
// factorial n (n + 1) ... (n + b - 1) times f(unit | side) = f(side ∪ unit) / f(side). pi and
// the urn factors stay those of the points. Without segments every unit is one point.
#include <algorithm>
#include <cmath>
#include <random>

#include "sampler/internal.hpp"

namespace signature_slam::detail {

namespace {

// One side of a proposed split while it is being allocated.
struct Side {
  ClusterStats stats;
  PredictiveCache cache;
  int n = 0;        // frame points
  int units = 0;    // frame units added since the split began
  int refresh = 0;  // n at which the cache is next refreshed
  double log_f = 0.0;
  bool log_f_valid = false;
};

class SplitMerge {
 public:
  SplitMerge(Particle& p, const Frame& frame, const ClusterPrior& prior, double alpha,
             double radius)
      : p_(p),
        frame_(frame),
        prior_(prior),
        log_alpha_(std::log(alpha)),
        radius_sq_(radius * radius) {}

  void move(Rng& rng) {
    const std::size_t i = std::uniform_int_distribution<std::size_t>(0, frame_.n_units - 1)(rng);
    const int ki = cluster_of(i);
    if (p_.clusters[static_cast<std::size_t>(ki)].m > 0) return;
    gather(i, ki);
    const bool try_split = std::uniform_int_distribution<int>(0, 1)(rng) == 0;
    const std::vector<std::size_t>& pool = try_split ? same_ : other_;
    if (pool.empty()) return;
    const std::size_t j = pool[std::uniform_int_distribution<std::size_t>(0, pool.size() - 1)(rng)];
    if (try_split) {
      split(i, j, static_cast<std::size_t>(ki), rng);
    } else {
      merge(i, j, static_cast<std::size_t>(ki), static_cast<std::size_t>(cluster_of(j)), rng);
    }
  }

 private:
  Particle& p_;
  const Frame& frame_;
  const ClusterPrior& prior_;
  double log_alpha_;
  double radius_sq_;
  std::vector<std::size_t> same_;   // N(i) in i's cluster (units)
  std::vector<std::size_t> other_;  // N(i) in other clusters (units)
  std::vector<std::size_t> order_;  // the units allocated after i and j
  std::vector<char> to_b_;          // per entry of order_: allocated to B

  bool colour() const { return frame_.tables->colour_k > 0; }
  int cluster_of(std::size_t u) const { return p_.assignment[frame_.first_point(u)]; }

  void gather(std::size_t i, int ki) {
    same_.clear();
    other_.clear();
    const Eigen::Vector3d& s = frame_.unit_centre(i);
    for (std::size_t u = 0; u < frame_.n_units; ++u) {
      if (u == i || (frame_.unit_centre(u) - s).squaredNorm() > radius_sq_) continue;
      (cluster_of(u) == ki ? same_ : other_).push_back(u);
    }
  }

  void add(Side& side, std::size_t u) const {
    const std::uint32_t b = frame_.unit_size(u);
    if (b == 1) {
      const std::uint32_t x = frame_.first_point(u);
      side.stats.add(Eigen::Vector3d(frame_.position(x)), frame_.colour(x), frame_.angles[x]);
    } else {
      side.stats.add(frame_.unit_stats[u]);
    }
    side.n += static_cast<int>(b);
    ++side.units;
    side.log_f_valid = false;
    if (side.n >= side.refresh) {
      side.cache.update(prior_, side.stats, *frame_.tables);
      side.refresh = side.n + std::max(1, side.n / 8);
    }
  }

  void remove(Side& side, std::size_t u) const {
    const std::uint32_t b = frame_.unit_size(u);
    if (b == 1) {
      const std::uint32_t x = frame_.first_point(u);
      side.stats.remove(Eigen::Vector3d(frame_.position(x)), frame_.colour(x), frame_.angles[x]);
    } else {
      side.stats.remove(frame_.unit_stats[u]);
    }
    side.n -= static_cast<int>(b);
  }

  // A = cluster k without the units `out` (i among them), plus i; B = j alone.
  std::pair<Side, Side> launch(std::size_t i, std::size_t j, std::size_t k,
                               const std::vector<std::size_t>& out) const {
    const Cluster& c = p_.clusters[k];
    std::pair<Side, Side> sides{Side{c.stats, {}, c.n_frame, 0, 0},
                                Side{ClusterStats(frame_.colour_bins), {}, 0, 0, 0}};
    Side& a = sides.first;
    for (std::size_t u : out) remove(a, u);
    add(a, i);
    add(sides.second, j);
    return sides;
  }

  // log [rising(n, b) f(unit | side)]: the side's term in the restricted Gibbs probabilities.
  double log_term(Side& side, std::size_t u) const {
    const std::uint32_t b = frame_.unit_size(u);
    if (b == 1) {
      const std::uint32_t x = frame_.first_point(u);
      return std::log(static_cast<double>(side.n)) +
             side.cache.log_predictive(frame_.position(x), frame_.colour(x), frame_.angles[x],
                                       side.stats.colour(), *frame_.tables);
    }
    if (!side.log_f_valid) {
      side.log_f = log_marginal(prior_, side.stats, *frame_.tables);
      side.log_f_valid = true;
    }
    return log_rising(static_cast<double>(side.n), b) +
           log_marginal_union(prior_, side.stats, frame_.unit_stats[u], *frame_.tables) -
           side.log_f;
  }

  // Allocates order_ to a or b; draws each side, or, with `forced`, takes to_b_ as given.
  // Returns log q, the log probability of the allocation.
  double allocate(Side& a, Side& b, bool forced, Rng& rng) {
    double log_q = 0.0;
    if (!forced) to_b_.assign(order_.size(), 0);
    for (std::size_t r = 0; r < order_.size(); ++r) {
      const std::size_t u = order_[r];
      const double la = log_term(a, u);
      const double lb = log_term(b, u);
      p_.evaluations += 2;
      // log P(B) = -log(1 + e^(la - lb)), log P(A) = -log(1 + e^(lb - la)), overflow-free.
      const double log_b = -(std::max(la - lb, 0.0) + std::log1p(std::exp(-std::abs(la - lb))));
      const double log_a = log_b + la - lb;
      if (!forced) {
        to_b_[r] = std::uniform_real_distribution<double>(0.0, 1.0)(rng) < std::exp(log_b) ? 1 : 0;
      }
      log_q += to_b_[r] != 0 ? log_b : log_a;
      add(to_b_[r] != 0 ? b : a, u);
    }
    return log_q;
  }

  // log pi(split into a, b) - log pi(merged), the merged cluster's statistics being `merged`.
  double log_split_over_merged(const Side& a, const Side& b, const ClusterStats& merged) const {
    return log_urn_factor(a.n, log_alpha_) + log_urn_factor(b.n, log_alpha_) -
           log_urn_factor(a.n + b.n, log_alpha_) + log_marginal(prior_, a.stats, colour()) +
           log_marginal(prior_, b.stats, colour()) - log_marginal(prior_, merged, colour());
  }

  static bool accept(double log_ratio, Rng& rng) {
    return std::uniform_real_distribution<double>(0.0, 1.0)(rng) <
           std::exp(std::min(0.0, log_ratio));
  }

  void assign(std::size_t u, std::size_t k) {
    for (std::uint32_t r = frame_.unit_begin[u]; r < frame_.unit_begin[u + 1]; ++r)
      p_.assignment[frame_.unit_points[r]] = static_cast<int>(k);
  }

  void split(std::size_t i, std::size_t j, std::size_t k, Rng& rng) {
    order_.clear();
    for (std::size_t u : same_)
      if (u != j) order_.push_back(u);
    std::shuffle(order_.begin(), order_.end(), rng);
    std::vector<std::size_t> out = same_;
    out.push_back(i);
    auto [a, b] = launch(i, j, k, out);
    const double log_q = allocate(a, b, false, rng);
    const double log_select = std::log(static_cast<double>(same_.size())) -
                              std::log(static_cast<double>(other_.size() + b.units));
    if (!accept(log_split_over_merged(a, b, p_.clusters[k].stats) + log_select - log_q, rng))
      return;
    const std::size_t kb = open_cluster(p_, frame_.colour_bins);
    Cluster& cb = p_.clusters[kb];
    cb.stats = std::move(b.stats);
    cb.cache.update(prior_, cb.stats, *frame_.tables);
    cb.log_f_valid = false;
    cb.n_frame = b.n;
    cb.log_urn = std::log(static_cast<double>(b.n));
    assign(j, kb);
    for (std::size_t r = 0; r < order_.size(); ++r)
      if (to_b_[r] != 0) assign(order_[r], kb);
    Cluster& ca = p_.clusters[k];
    ca.stats = std::move(a.stats);
    ca.cache.update(prior_, ca.stats, *frame_.tables);
    ca.log_f_valid = false;
    ca.n_frame = a.n;
    ca.log_urn = std::log(static_cast<double>(a.n));
  }

  void merge(std::size_t i, std::size_t j, std::size_t ka, std::size_t kb, Rng& rng) {
    const Cluster& cb = p_.clusters[kb];
    if (cb.m > 0) return;
    order_.clear();
    std::uint32_t b_points = frame_.unit_size(j);
    for (std::size_t u : other_) {
      if (u == j || cluster_of(u) != static_cast<int>(kb)) continue;
      order_.push_back(u);
      b_points += frame_.unit_size(u);
    }
    // B must lie within N(i), or no split could have made it.
    if (static_cast<int>(b_points) != cb.n_frame) return;
    const std::size_t in_b = order_.size();
    order_.insert(order_.end(), same_.begin(), same_.end());
    std::shuffle(order_.begin(), order_.end(), rng);
    to_b_.resize(order_.size());
    for (std::size_t r = 0; r < order_.size(); ++r)
      to_b_[r] = cluster_of(order_[r]) == static_cast<int>(kb) ? 1 : 0;
    std::vector<std::size_t> out = same_;
    out.push_back(i);
    auto [a, b] = launch(i, j, ka, out);
    const double log_q = allocate(a, b, true, rng);
    ClusterStats merged = a.stats;
    merged.add(b.stats);
    const double log_select = std::log(static_cast<double>(other_.size())) -
                              std::log(static_cast<double>(same_.size() + in_b + 1));
    if (!accept(log_q - log_split_over_merged(a, b, merged) + log_select, rng)) return;
    Cluster& ca = p_.clusters[ka];
    ca.stats = std::move(merged);
    ca.cache.update(prior_, ca.stats, *frame_.tables);
    ca.log_f_valid = false;
    ca.n_frame += p_.clusters[kb].n_frame;
    ca.log_urn = std::log(static_cast<double>(ca.n_frame));
    for (int& c : p_.assignment)
      if (c == static_cast<int>(kb)) c = static_cast<int>(ka);
    p_.clusters[kb].alive = false;
    p_.clusters[kb].n_frame = 0;
  }
};

}  // namespace

void split_merge(Particle& p, const Frame& frame, const ClusterPrior& prior, double alpha,
                 double radius, int moves, Rng& rng) {
  if (frame.n_units < 2) return;
  SplitMerge sm(p, frame, prior, alpha, radius);
  for (int r = 0; r < moves; ++r) sm.move(rng);
}

}  // namespace signature_slam::detail
