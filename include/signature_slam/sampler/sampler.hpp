// The dependent Dirichlet-process mixture over frames and its Sequential Monte Carlo sampler
// (MODEL.md sections 3-4; thesis section 4.3, Algorithm 3).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "signature_slam/common/config.hpp"
#include "signature_slam/common/types.hpp"
#include "signature_slam/sampler/cluster_model.hpp"

namespace signature_slam {

/// Sampler parameters. The prior defaults are for Kinect clouds in metres at a 3 cm voxel:
/// objects are about 5-30 cm across, scenes about 1-3 m deep, colour signatures of ~10 counts
/// over ~10 bins, angle signatures about 0..2.
struct SamplerConfig {
  static constexpr const char* kSection = "sampler";

  double alpha = 1.0;  // points, DP concentration: weight of a new cluster in the urn
  double rho = 0.5;    // probability, each remembered point forgotten per frame (deletion)
  int M = 20;          // points, auxiliary points per cluster in the transition (memory)
  // particles. L = 4 and S = 2 (with 2 threads) keep a 2,400-point frame under 15 ms; on data
  // drawn from the model more particles or sweeps did not raise the ARI (BENCHMARKS.md).
  int L = 4;
  int S = 2;  // sweeps per frame: the sequential pass plus S - 1 rejuvenation sweeps
  // moves, split-merge proposals per rejuvenation sweep (before its Gibbs sweep; on clusters born
  // in the frame). On the ten mOSD scenes (5 seeds) 0 / 20 / 40 / 60 moves gave mean homogeneity
  // 0.79 / 0.86 / 0.88 / 0.89 and ARI 0.67 / 0.62 / 0.57 / 0.54: the chain moves towards the
  // posterior, which splits objects into parts; 40 costs about 1.4x the first frame's time.
  int split_merge = 40;
  // m, a move acts on the points this close to a random point: a few object sizes (objects are
  // 5-30 cm), so that one move can separate two touching objects; 0.15 / 0.35 did worse than 0.25.
  double split_merge_radius = 0.25;
  // m, prior mean of cluster centres. Map-frame origin: with kappa0 tiny it only matters as the
  // centre of the (very broad) new-cluster predictive.
  Eigen::Vector3d mu0 = Eigen::Vector3d::Zero();
  // points, strength of mu0: 0.002 makes the new-cluster position predictive about 0.45 m wide
  // (std ~ sqrt(Psi0 / ((nu0 - 2) kappa0))), i.e. spread over a table-top scene.
  double kappa0 = 0.002;
  // points, > d + 1. 50 pseudo-points hold a cluster near the prior shape until it has about as
  // many points. With the closed-form marginals, merging two touching mOSD objects lowers the
  // posterior for every nu0 in 6-200 and (2-7 cm)^2 tried; splitting most objects raises it.
  // With split-merge moves nu0 = 10 did no better (homogeneity 0.81-0.87 against 0.83-0.87).
  double nu0 = 50.0;
  // m^2, NIW scale: prior mean of Sigma Psi0 / (nu0 - 4) = (2 cm)^2 I, an object part at a
  // 3 cm voxel; (3 cm)^2 lowered the homogeneity on the mOSD scenes (0.76-0.83).
  Eigen::Matrix3d Psi0 = Eigen::Matrix3d::Identity() * 0.0184;
  // counts, symmetric Dirichlet per colour bin. Printed packaging mixes colours within one object;
  // a small q0 makes each cluster's colours sharp, so objects are cut along their prints. Mean
  // mOSD ARI / homogeneity (seeds 1-4, BENCHMARKS.md) for q0 = 0.5, 2, 3, 4, 6, 8: 0.31 / 0.905,
  // 0.45 / 0.903, 0.51 / 0.900, 0.55 / 0.897, 0.58 / 0.867, 0.58 / 0.859: from 6 on, touching
  // objects merge. In the simulated rooms 4 also matched better than 0.5 (scripts/benchmark).
  double q0 = 4.0;
  double a0 = 2.0;  // shape of the Gamma prior of lambda
  double b0 = 1.0;  // angle units, rate of that prior: prior mean lambda = 2 (mean angle 0.5)
  double ess_fraction = 0.5;  // fraction of L, resample when ESS < ess_fraction * L
  int threads = 2;  // threads over particles (1 = sequential); output does not depend on it

  ClusterPrior prior() const { return ClusterPrior{mu0, kappa0, nu0, Psi0, q0, a0, b0}; }

  void validate() const {
    require(alpha > 0.0 && std::isfinite(alpha), "sampler/alpha", "must be > 0");
    require(rho >= 0.0 && rho < 1.0, "sampler/rho", "must be in [0, 1)");
    require(M >= 0, "sampler/M", "must be >= 0");
    require(L >= 1, "sampler/L", "must be >= 1");
    require(S >= 1, "sampler/S", "must be >= 1");
    require(split_merge >= 0, "sampler/split_merge", "must be >= 0");
    require(split_merge_radius > 0.0 && std::isfinite(split_merge_radius),
            "sampler/split_merge_radius", "must be > 0");
    validate_prior(prior(), kSection);
    require(ess_fraction >= 0.0 && ess_fraction <= 1.0, "sampler/ess_fraction",
            "must be in [0, 1]");
    require(threads >= 1, "sampler/threads", "must be >= 1");
  }

  template <class V>
  void visit(V&& v) {
    v("alpha", alpha);
    v("rho", rho);
    v("M", M);
    v("L", L);
    v("S", S);
    v("split_merge", split_merge);
    v("split_merge_radius", split_merge_radius);
    v("mu0", mu0);
    v("kappa0", kappa0);
    v("nu0", nu0);
    v("Psi0", Psi0);
    v("q0", q0);
    v("a0", a0);
    v("b0", b0);
    v("ess_fraction", ess_fraction);
    v("threads", threads);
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
/// (MODEL.md section 3 with no earlier clusters; section 2), the target of the first frame's
/// sweeps and split-merge moves, without the multinomial coefficients no partition changes.
/// Higher is more probable under the model: it tells whether a partition the sampler did not
/// output (e.g. the ground truth) is one it should have found. `cluster_of_row[i]` labels row i;
/// equal labels are one cluster. Throws std::invalid_argument when the sizes differ or the
/// observations are malformed (as `SmcSampler::step`).
double log_partition_posterior(const Observations& obs,
                               const std::vector<std::int64_t>& cluster_of_row,
                               const SamplerConfig& config);

/// Keeps L particles between frames; `step` runs one frame (MODEL.md sections 3-4).
/// Cluster ids: a cluster born in frame t (counting from 1, empty frames included) gets
/// (t << 32) + the lowest index of its points in that frame. Ids are never reused by a later
/// frame and coincide across particles that grouped an object alike.
class SmcSampler {
 public:
  /// Validates `config` (ConfigError naming the field).
  explicit SmcSampler(const SamplerConfig& config);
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
