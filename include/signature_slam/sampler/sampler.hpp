// The dependent Dirichlet-process mixture over frames and its Sequential Monte Carlo sampler
// (docs/model.md sections 3-4).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "signature_slam/common/config.hpp"
#include "signature_slam/common/types.hpp"
#include "signature_slam/sampler/cluster_model.hpp"

namespace signature_slam {

/// Sampler parameters; the prior G0 is its own struct (cluster_model.hpp), its keys in this
/// section.
struct SamplerConfig {
  static constexpr const char* kSection = "sampler";

  double alpha = 1.0;  // points, alpha: DP concentration, the weight of a new cluster in the urn
  double rho = 0.5;    // probability, rho: each remembered point is forgotten per frame (deletion)
  int M = 20;          // points, M: auxiliary points per cluster in the transition (memory)
  int L = 4;           // particles, L: particles of the sequential Monte Carlo
  int S = 2;           // sweeps per frame, S: the sequential pass plus S - 1 rejuvenation sweeps
  // moves, split-merge proposals per rejuvenation sweep, on the clusters born in the frame.
  int split_merge = 40;
  // m, a move acts on the points this close to a random point: a few object sizes, so that one
  // move can separate two touching objects.
  double split_merge_radius = 0.25;
  ClusterPrior prior;         // G0, the base measure of new clusters (cluster_model.hpp)
  double ess_fraction = 0.5;  // fraction of L, resample when ESS < ess_fraction * L
  int threads = 2;  // threads over particles (1 = sequential); output does not depend on it

  template <class V>
  void visit(V&& v) {
    v("concentration", alpha, positive(), renamed_from("alpha"));
    v("deletion_probability", rho, at_least(0.0) && less_than(1.0), renamed_from("rho"));
    v("aux_points", M, non_negative(), renamed_from("M"));
    v("particles", L, at_least(1), renamed_from("L"));
    v("sweeps", S, at_least(1), renamed_from("S"));
    v("split_merge_moves", split_merge, non_negative(), renamed_from("split_merge"));
    v("split_merge_radius", split_merge_radius, positive());
    prior.visit(v);
    v("ess_fraction", ess_fraction, between(0.0, 1.0));
    v("threads", threads, at_least(1));
  }
};

/// What happened in one frame.
struct SamplerDiagnostics {
  double ess = 0.0;                 // particles, effective sample size before resampling, [1, L]
  bool resampled = false;           // whether the particles were resampled after this frame
  std::size_t clusters_alive = 0;   // clusters of the best particle alive after the frame
  std::size_t best_particle = 0;    // index of the particle whose clusters are output
  std::vector<double> log_weights;  // normalised log weights before resampling (log-sum-exp = 0)
  double log_evidence = 0.0;      // log of the weighted mean incremental weight, log p(x_t | past)
  std::uint64_t evaluations = 0;  // point x cluster predictive evaluations, all particles, sweeps
};

struct FrameResult {
  std::vector<ClusterSummary> clusters;  // best particle's clusters holding points of this frame
  SamplerDiagnostics diag;
};

/// log p(z, x) of a partition z of one frame's points, the frame taken as the sampler's first
/// (no earlier clusters): the urn prior times the clusters' closed-form marginals,
///   -sum_{i < N} log(alpha + i) + sum_k [ log alpha + lgamma(n_k) + log_marginal(x_k) ]
/// (docs/model.md section 3 with no earlier clusters; section 2), the target of the first frame's
/// sweeps and split-merge moves, without the multinomial coefficients no partition changes.
/// Higher is more probable under the model: it tells whether a partition the sampler did not
/// output (e.g. the ground truth) is one it should have found. `cluster_of_row[i]` labels row i;
/// equal labels are one cluster. Throws std::invalid_argument when the sizes differ or the
/// observations are malformed (as `SmcSampler::step`).
double log_partition_posterior(const Observations& obs,
                               const std::vector<std::int64_t>& cluster_of_row,
                               const SamplerConfig& config);

/// Keeps L particles between frames; `step` runs one frame (docs/model.md sections 3-4).
/// Cluster ids: a cluster born in frame t (counting from 1, empty frames included) gets
/// (t << 32) + the lowest index of its points in that frame. Ids are never reused by a later
/// frame and coincide across particles that grouped an object alike.
class SmcSampler {
 public:
  /// A plain config is checked here (ConfigError naming the key).
  explicit SmcSampler(Validated<SamplerConfig> config);
  ~SmcSampler();
  SmcSampler(SmcSampler&&) noexcept;
  SmcSampler& operator=(SmcSampler&&) noexcept;

  /// One frame. Throws std::invalid_argument naming the problem for malformed observations
  /// (NaN or infinite values, positions beyond 10 km, angles < 0 or > 1e6, negative counts,
  /// inconsistent sizes, rows not summing to colour_k, colour_k > 1000), before any state
  /// changes. An empty frame only ages the clusters (deletion, transition) and returns none.
  FrameResult step(const Observations& obs, Rng& rng);

  const SamplerConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace signature_slam
