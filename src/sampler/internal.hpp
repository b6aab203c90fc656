// Private to the sampler: one frame's prepared observations and one particle's state.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "sampler/predictive_cache.hpp"
#include "signature_slam/sampler/sampler.hpp"

namespace signature_slam::detail {

/// A frame's observations as the particles read them (shared, read-only while sampling).
struct Frame {
  std::size_t n_points = 0;
  const double* positions = nullptr;  // m, N x 3 row-major
  const double* angles = nullptr;     // N
  int colour_bins = 0;                // V, 0 without colour
  std::vector<std::int32_t> bins;     // CSR of the non-zero colour bins
  std::vector<std::int32_t> counts;
  std::vector<std::size_t> offsets;  // N + 1
  std::vector<double> log_new;       // log alpha + log p(x_n | G0), without the coefficient
  std::vector<double> log_coef;      // log k_c! / prod c_j! per point (0 without colour)
  const PredictiveTables* tables = nullptr;
  // Units of assignment (docs/model.md section 1b): one per segment, or one per point when the
  // frame has no segments. The points of unit u are unit_points[unit_begin[u] ..
  // unit_begin[u + 1]), increasing; units are ordered by their first point.
  std::size_t n_units = 0;
  std::vector<std::uint32_t> unit_begin;  // n_units + 1
  std::vector<std::uint32_t> unit_points;
  std::vector<ClusterStats> unit_stats;  // the unit's points alone
  std::vector<double> unit_log_new;      // log alpha + lgamma(b) + log f(B): a new cluster
  std::vector<double> unit_log_coef;     // sum of its points' log_coef

  std::uint32_t unit_size(std::size_t u) const { return unit_begin[u + 1] - unit_begin[u]; }
  std::uint32_t first_point(std::size_t u) const { return unit_points[unit_begin[u]]; }
  /// m, the centre of unit u: its mean position.
  const Eigen::Vector3d& unit_centre(std::size_t u) const { return unit_stats[u].mean(); }

  SparseColour colour(std::size_t n) const {
    if (colour_bins == 0) return SparseColour{};
    return SparseColour{bins.data() + offsets[n], counts.data() + offsets[n],
                        static_cast<int>(offsets[n + 1] - offsets[n])};
  }
  const double* position(std::size_t n) const { return positions + 3 * n; }
};

/// Throws std::invalid_argument naming `caller` and the problem when `obs` is malformed.
void check_observations(const Observations& obs, const char* caller = "SmcSampler::step");
/// Fills `frame` from `obs` (already checked); grows the colour tables as needed.
void prepare_frame(const Observations& obs, const SamplerConfig& config, PredictiveTables& tables,
                   Frame& frame);

/// log of the urn factor alpha Gamma(n) of a cluster born in this frame with n points.
inline double log_urn_factor(int n, double log_alpha) {
  return log_alpha + std::lgamma(static_cast<double>(n));
}

/// log of the rising factorial x (x + 1) ... (x + b - 1): the urn probability, up to the common
/// factor, that b points in a row join a cluster of urn mass x (docs/model.md section 1b).
inline double log_rising(double x, std::uint32_t b) {
  return b == 1 ? std::log(x) : std::lgamma(x + b) - std::lgamma(x);
}

struct Cluster {
  std::uint64_t id = 0;  // 0 until the sampler numbers it after the frame of its birth
  std::int64_t m = 0;    // points, size remembered from earlier frames (after deletion)
  int n_frame = 0;       // points of the current frame
  double log_urn = 0.0;  // log(m + n_frame)
  bool alive = true;
  ClusterStats stats;  // auxiliary points z plus the frame's points (docs/model.md section 3)
  PredictiveCache cache;
  double log_f = 0.0;        // log f(stats), valid when log_f_valid
  bool log_f_valid = false;  // cleared whenever stats change

  /// log f(stats) (log_marginal from the tables), computed once per change of the statistics.
  double marginal(const ClusterPrior& prior, const PredictiveTables& tables) {
    if (!log_f_valid) {
      log_f = log_marginal(prior, stats, tables);
      log_f_valid = true;
    }
    return log_f;
  }
};

struct Particle {
  std::vector<Cluster> clusters;
  std::vector<int> assignment;  // cluster slot of each point of the frame
  double log_weight = 0.0;      // normalised across particles after each frame
  double increment = 0.0;       // log w_t of the current frame (docs/model.md section 4)
  std::uint64_t evaluations = 0;
};

/// A slot for a cluster born in this frame: the lowest dead slot, or a new one at the end.
std::size_t open_cluster(Particle& p, int colour_bins);

/// Deletion and transition at the start of a frame (docs/model.md section 3, steps 1-2).
void age_particle(Particle& p, const SamplerConfig& config, const ClusterPrior& prior,
                  int colour_bins, int colour_k, Rng& rng);
/// Sequential pass, S - 1 rejuvenation sweeps, size update (docs/model.md section 3, steps 3-5;
/// section 4, incremental weight).
void sample_frame(Particle& p, const Frame& frame, const SamplerConfig& config,
                  const ClusterPrior& prior, Rng& rng);
/// `moves` split-merge Metropolis-Hastings moves on the frame's partition (a local form of Dahl
/// 2003's sequentially-allocated merge-split, within `radius` m of a random point); they leave
/// the frame's assignment posterior invariant (docs/model.md section 3, step 4).
void split_merge(Particle& p, const Frame& frame, const ClusterPrior& prior, double alpha,
                 double radius, int moves, Rng& rng);

/// The next state of one cluster's statistics (docs/model.md section 3, step 2; T2 o T1): theta
/// drawn from the cluster's posterior, then `m` auxiliary points z ~ F(. | theta) (colour_k colour
/// draws each) in place of its position and angle statistics. In a frame without colour
/// (colour_bins 0) the colour counts are carried over; a change in the number of bins resets them.
ClusterStats transition(const ClusterStats& stats, const ClusterPrior& prior, int m,
                        int colour_bins, int colour_k, Rng& rng);

/// Systematic resampling (docs/model.md section 4): the particle each of the L pointers
/// u + l / L (l = 0 .. L - 1, u in [0, 1 / L)) falls on in the cumulative normalised weights
/// exp(log_weights). Particle i is picked floor(L w_i) or ceil(L w_i) times, L w_i on average.
std::vector<std::size_t> systematic_picks(const std::vector<double>& log_weights, double u);

}  // namespace signature_slam::detail
