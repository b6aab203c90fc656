// Cached constants of a cluster's log posterior predictive (MODEL.md section 2, "Cost"): the
// per-point evaluation is a 3x3 triangular solve, two logarithms and table look-ups.
#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

#include "signature_slam/cluster_model.hpp"

namespace signature_slam {

namespace {
constexpr double kDim = 3.0;
constexpr double kLogPi = 1.1447298858494002;  // ln(pi)
}  // namespace

void LgammaTable::reserve(std::size_t size) {
  values_.reserve(size);
  for (std::size_t m = values_.size(); m < size; ++m)
    values_.push_back(std::lgamma(offset_ + static_cast<double>(m)));
}

void PredictiveCache::update(const ClusterPrior& prior, const ClusterStats& stats,
                             const ColourTables& tables) {
  const ClusterPosterior post = posterior(prior, stats);
  // Student-t of MODEL.md section 2: dof nu_n - d + 1, scale Psi_n (kappa_n + 1) / (kappa_n dof).
  t_dof_ = post.nu - kDim + 1.0;
  t_power_ = 0.5 * (t_dof_ + kDim);
  const double factor = (post.kappa + 1.0) / (post.kappa * t_dof_);
  const Eigen::LLT<Eigen::Matrix3d> llt(post.psi * factor);
  if (llt.info() != Eigen::Success) throw std::logic_error("PredictiveCache: scale not PD");
  const Eigen::Matrix3d inv = llt.matrixL().solve(Eigen::Matrix3d::Identity());
  inv_chol_[0] = inv(0, 0);
  inv_chol_[1] = inv(1, 0);
  inv_chol_[2] = inv(1, 1);
  inv_chol_[3] = inv(2, 0);
  inv_chol_[4] = inv(2, 1);
  inv_chol_[5] = inv(2, 2);
  const double half_log_det = -std::log(inv(0, 0) * inv(1, 1) * inv(2, 2));
  t_const_ = std::lgamma(t_power_) - std::lgamma(0.5 * t_dof_) -
             0.5 * kDim * (std::log(t_dof_) + kLogPi) - half_log_det;
  for (int i = 0; i < 3; ++i) loc_[i] = post.mu[i];
  // Dirichlet-multinomial: Gamma(sum q) / Gamma(sum q + k_c), sum q = V q0 + total count.
  colour_const_ = 0.0;
  if (tables.colour_k > 0) {
    const auto total = static_cast<std::size_t>(stats.colour_total());
    colour_const_ =
        tables.total[total] - tables.total[total + static_cast<std::size_t>(tables.colour_k)];
  }
  // Lomax(a_n, b_n): log a_n + a_n log b_n - (a_n + 1) log(b_n + a).
  lomax_rate_ = post.b;
  lomax_power_ = post.a + 1.0;
  lomax_const_ = std::log(post.a) + post.a * std::log(post.b);
}

double PredictiveCache::log_predictive(const double* s, const SparseColour& c, double a,
                                       const std::vector<std::int32_t>& colour,
                                       const ColourTables& tables) const {
  const double d0 = s[0] - loc_[0];
  const double d1 = s[1] - loc_[1];
  const double d2 = s[2] - loc_[2];
  const double y0 = inv_chol_[0] * d0;
  const double y1 = inv_chol_[1] * d0 + inv_chol_[2] * d1;
  const double y2 = inv_chol_[3] * d0 + inv_chol_[4] * d1 + inv_chol_[5] * d2;
  const double maha = y0 * y0 + y1 * y1 + y2 * y2;
  double out = t_const_ - t_power_ * std::log1p(maha / t_dof_) + lomax_const_ -
               lomax_power_ * std::log(lomax_rate_ + a) + colour_const_;
  for (int i = 0; i < c.nonzero; ++i) {
    const auto have = static_cast<std::size_t>(colour[static_cast<std::size_t>(c.bins[i])]);
    out += tables.per_bin[have + static_cast<std::size_t>(c.counts[i])] - tables.per_bin[have];
  }
  return out;
}

}  // namespace signature_slam
