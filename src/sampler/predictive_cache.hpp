// The sampler's per-cluster cache of the log predictive's constants and the lgamma look-up
// tables behind it (private to the sampler; the reference predictives are in cluster_model.hpp).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "signature_slam/sampler/cluster_model.hpp"

namespace signature_slam {

/// lgamma(offset + m) for integers m >= 0, grown on demand (colour counts are integers, so every
/// Dirichlet-multinomial lgamma term is a table look-up).
class LgammaTable {
 public:
  explicit LgammaTable(double offset = 1.0) : offset_(offset) {}
  void reserve(std::size_t size);
  double offset() const { return offset_; }
  double operator[](std::size_t m) const { return values_[m]; }
  std::size_t size() const { return values_.size(); }

 private:
  double offset_;
  std::vector<double> values_;
};

/// The lgamma terms of the predictives as look-ups: the Student-t normaliser per point count
/// and, for a frame with colour, lgamma(q0 + m) and lgamma(V q0 + m).
struct PredictiveTables {
  LgammaTable per_bin;
  LgammaTable total;
  int colour_k = 0;  // counts per signature in this frame (0 = no colour)
  // lgamma((dof + d) / 2) - lgamma(dof / 2) - d/2 log(dof pi) for dof = nu0 - d + 1 + n,
  // indexed by n; computed directly when n is past the table.
  std::vector<double> t_norms;
  double t_norm(std::size_t n, double dof) const;
  /// Fills t_norms for n = 0 .. count - 1.
  void reserve_t_norms(double nu0, std::size_t count);
  // The terms of log f(X) (docs/model.md section 2, "Marginal likelihood") that depend on n alone,
  // indexed by n: -(n d / 2) log pi + (d / 2) log(kappa0 / kappa_n) + (nu0 / 2) log det Psi0
  // + log Gamma_3(nu_n / 2) - log Gamma_3(nu0 / 2) + a0 log b0 - lgamma(a0) + lgamma(a_n).
  std::vector<double> marginal_norms;
  /// Fills marginal_norms for n = 0 .. count - 1 (the prior must not change between calls).
  void reserve_marginal_norms(const ClusterPrior& prior, std::size_t count);
};

/// log f(X) of the statistics `stats` (without the multinomial coefficients), from the tables:
/// equal to signature_slam::log_marginal with colour when tables.colour_k > 0. The statistics
/// must hold fewer points than marginal_norms and fewer counts than the colour tables.
double log_marginal(const ClusterPrior& prior, const ClusterStats& stats,
                    const PredictiveTables& tables);
/// log f(X_a ∪ X_b) of two disjoint sets of points, without forming their union.
double log_marginal_union(const ClusterPrior& prior, const ClusterStats& a, const ClusterStats& b,
                          const PredictiveTables& tables);

/// Constants of one cluster's log predictive, recomputed only when its statistics change
/// (docs/model.md section 2, "Cost"): t location, inverse Cholesky factor and normaliser, the
/// Dirichlet-multinomial total term, the Lomax parameters.
class PredictiveCache {
 public:
  void update(const ClusterPrior& prior, const ClusterStats& stats, const PredictiveTables& tables);
  /// log p(x | stats) without the multinomial coefficient (the same for every cluster). Returns
  /// -infinity instead when a bound proves the value below `floor`, given that the colour term
  /// is at most `colour_max` (minus the point's log multinomial coefficient, since the
  /// Dirichlet-multinomial is a probability).
  double log_predictive(const double* s, const SparseColour& c, double a,
                        const std::vector<std::int32_t>& colour, const PredictiveTables& tables,
                        double floor = -std::numeric_limits<double>::infinity(),
                        double colour_max = 0.0) const;

 private:
  double loc_[3] = {0.0, 0.0, 0.0};
  double inv_chol_[6] = {1.0, 0.0, 1.0, 0.0, 0.0, 1.0};  // rows of L^-1, lower triangle
  double t_const_ = 0.0;
  double t_dof_ = 1.0;
  double inv_dof_ = 1.0;
  double t_power_ = 1.0;  // (dof + d) / 2
  double colour_const_ = 0.0;
  double lomax_const_ = 0.0;
  double lomax_rate_ = 1.0;
  double lomax_power_ = 1.0;  // a_n + 1
  double bound_const_ = 0.0;  // t_const + Lomax at a = 0: the value's bound without the t decay
};

// Inline: it is evaluated O(L S N K) times per frame (docs/model.md section 2, "Cost").
inline double PredictiveCache::log_predictive(const double* s, const SparseColour& c, double a,
                                              const std::vector<std::int32_t>& colour,
                                              const PredictiveTables& tables, double floor,
                                              double colour_max) const {
  const double d0 = s[0] - loc_[0];
  const double d1 = s[1] - loc_[1];
  const double d2 = s[2] - loc_[2];
  const double y0 = inv_chol_[0] * d0;
  const double y1 = inv_chol_[1] * d0 + inv_chol_[2] * d1;
  const double y2 = inv_chol_[3] * d0 + inv_chol_[4] * d1 + inv_chol_[5] * d2;
  const double u = (y0 * y0 + y1 * y1 + y2 * y2) * inv_dof_;
  // Upper bound without logarithms: log(1 + u) >= 2u / (2 + u), log(b_n + a) >= log b_n; the
  // test bound < floor is multiplied through by 2 + u > 0. First with the colour term's bound,
  // then with the colour term itself (table look-ups only).
  const double decay = 2.0 * t_power_ * u;
  if ((bound_const_ + colour_max - floor) * (2.0 + u) < decay) {
    return -std::numeric_limits<double>::infinity();
  }
  double colour_term = colour_const_;
  for (int i = 0; i < c.nonzero; ++i) {
    const auto have = static_cast<std::size_t>(colour[static_cast<std::size_t>(c.bins[i])]);
    colour_term +=
        tables.per_bin[have + static_cast<std::size_t>(c.counts[i])] - tables.per_bin[have];
  }
  if ((bound_const_ + colour_term - floor) * (2.0 + u) < decay) {
    return -std::numeric_limits<double>::infinity();
  }
  const double out = t_const_ - t_power_ * std::log(1.0 + u) + lomax_const_ -
                     lomax_power_ * std::log(lomax_rate_ + a) + colour_term;
  return out;
}

}  // namespace signature_slam
