// Cached constants of a cluster's log posterior predictive (docs/model.md section 2, "Cost"): the
// per-point evaluation is a 3x3 triangular solve, two logarithms and table look-ups.
#include "sampler/predictive_cache.hpp"

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <stdexcept>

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

namespace {
double student_t_norm(double dof) {
  return std::lgamma(0.5 * (dof + kDim)) - std::lgamma(0.5 * dof) -
         0.5 * kDim * (std::log(dof) + kLogPi);
}
}  // namespace

double PredictiveTables::t_norm(std::size_t n, double dof) const {
  return n < t_norms.size() ? t_norms[n] : student_t_norm(dof);
}

void PredictiveTables::reserve_t_norms(double nu0, std::size_t count) {
  for (std::size_t n = t_norms.size(); n < count; ++n)
    t_norms.push_back(student_t_norm(nu0 - kDim + 1.0 + static_cast<double>(n)));
}

void PredictiveTables::reserve_marginal_norms(const ClusterPrior& prior, std::size_t count) {
  const auto log_gamma3 = [](double x) {
    return 1.5 * kLogPi + std::lgamma(x) + std::lgamma(x - 0.5) + std::lgamma(x - 1.0);
  };
  const double constant = 0.5 * prior.nu0 * std::log(prior.psi0.determinant()) -
                          log_gamma3(0.5 * prior.nu0) + prior.a0 * std::log(prior.b0) -
                          std::lgamma(prior.a0);
  for (std::size_t m = marginal_norms.size(); m < count; ++m) {
    const auto n = static_cast<double>(m);
    marginal_norms.push_back(constant - 0.5 * kDim * n * kLogPi +
                             0.5 * kDim * std::log(prior.kappa0 / (prior.kappa0 + n)) +
                             log_gamma3(0.5 * (prior.nu0 + n)) + std::lgamma(prior.a0 + n));
  }
}

namespace {

// The data terms of log f(X) given the pooled moments: -(nu_n / 2) log det Psi_n - a_n log b_n.
double data_terms(const ClusterPrior& prior, double n, const Eigen::Vector3d& mean,
                  const Eigen::Matrix3d& scatter, double angle_sum) {
  const double kappa = prior.kappa0 + n;
  const Eigen::Vector3d offset = mean - prior.mu0;
  const Eigen::Matrix3d psi = prior.psi0 + 0.5 * (scatter + scatter.transpose()) +
                              (prior.kappa0 * n / kappa) * offset * offset.transpose();
  return -0.5 * (prior.nu0 + n) * std::log(psi.determinant()) -
         (prior.a0 + n) * std::log(prior.b0 + angle_sum);
}

}  // namespace

double log_marginal(const ClusterPrior& prior, const ClusterStats& stats,
                    const PredictiveTables& tables) {
  double out = tables.marginal_norms[static_cast<std::size_t>(stats.n())] +
               data_terms(prior, stats.n(), stats.mean(), stats.scatter(), stats.angle_sum());
  if (tables.colour_k > 0) {
    const std::vector<std::int32_t>& c = stats.colour();
    out += tables.total[0] - tables.total[static_cast<std::size_t>(stats.colour_total())];
    for (const std::int32_t count : c)
      out += tables.per_bin[static_cast<std::size_t>(count)] - tables.per_bin[0];
  }
  return out;
}

double log_marginal_union(const ClusterPrior& prior, const ClusterStats& a, const ClusterStats& b,
                          const PredictiveTables& tables) {
  const int count = a.n() + b.n();
  const double n = count;
  const Eigen::Vector3d offset = b.mean() - a.mean();
  const Eigen::Vector3d mean = a.mean() + (b.n() / n) * offset;
  const Eigen::Matrix3d scatter =
      a.scatter() + b.scatter() + (a.n() * (b.n() / n)) * offset * offset.transpose();
  double out = tables.marginal_norms[static_cast<std::size_t>(count)] +
               data_terms(prior, n, mean, scatter, a.angle_sum() + b.angle_sum());
  if (tables.colour_k > 0) {
    const std::vector<std::int32_t>& ca = a.colour();
    const std::vector<std::int32_t>& cb = b.colour();
    out += tables.total[0] -
           tables.total[static_cast<std::size_t>(a.colour_total() + b.colour_total())];
    for (std::size_t j = 0; j < ca.size(); ++j)
      out += tables.per_bin[static_cast<std::size_t>(ca[j] + cb[j])] - tables.per_bin[0];
  }
  return out;
}

void PredictiveCache::update(const ClusterPrior& prior, const ClusterStats& stats,
                             const PredictiveTables& tables) {
  // Position part of the posterior (docs/model.md section 2), without building ClusterPosterior.
  const double n = stats.n();
  const double kappa = prior.kappa0 + n;
  const Eigen::Vector3d offset = stats.mean() - prior.mu0;
  const Eigen::Vector3d mu = prior.mu0 + (n / kappa) * offset;
  const Eigen::Matrix3d& sc = stats.scatter();
  const double shrink = prior.kappa0 * n / kappa;
  // Student-t of docs/model.md section 2: dof nu_n - d + 1, scale Psi_n (kappa_n + 1) / (kappa_n
  // dof).
  t_dof_ = prior.nu0 + n - kDim + 1.0;
  t_power_ = 0.5 * (t_dof_ + kDim);
  inv_dof_ = 1.0 / t_dof_;
  const double f = (kappa + 1.0) / (kappa * t_dof_);
  const auto entry = [&](int r, int c) {
    return f * (prior.psi0(r, c) + 0.5 * (sc(r, c) + sc(c, r)) + shrink * offset[r] * offset[c]);
  };
  // Closed-form 3x3 Cholesky L and its inverse (rows of L^-1, lower triangle).
  const double l00 = std::sqrt(entry(0, 0));
  const double l10 = entry(1, 0) / l00;
  const double l20 = entry(2, 0) / l00;
  const double l11 = std::sqrt(entry(1, 1) - l10 * l10);
  const double l21 = (entry(2, 1) - l20 * l10) / l11;
  const double l22 = std::sqrt(entry(2, 2) - l20 * l20 - l21 * l21);
  if (!(l00 > 0.0 && l11 > 0.0 && l22 > 0.0)) {
    throw std::logic_error("PredictiveCache: predictive scale not positive definite");
  }
  inv_chol_[0] = 1.0 / l00;
  inv_chol_[2] = 1.0 / l11;
  inv_chol_[5] = 1.0 / l22;
  inv_chol_[1] = -l10 * inv_chol_[0] * inv_chol_[2];
  inv_chol_[4] = -l21 * inv_chol_[2] * inv_chol_[5];
  inv_chol_[3] = -(l20 * inv_chol_[0] + l21 * inv_chol_[1]) * inv_chol_[5];
  const auto count = static_cast<std::size_t>(stats.n());
  t_const_ = tables.t_norm(count, t_dof_) - std::log(l00 * l11 * l22);
  for (int i = 0; i < 3; ++i) loc_[i] = mu[i];
  // Dirichlet-multinomial: Gamma(sum q) / Gamma(sum q + k_c), sum q = V q0 + total count.
  colour_const_ = 0.0;
  if (tables.colour_k > 0) {
    const auto total = static_cast<std::size_t>(stats.colour_total());
    colour_const_ =
        tables.total[total] - tables.total[total + static_cast<std::size_t>(tables.colour_k)];
  }
  // Lomax(a_n, b_n): log a_n + a_n log b_n - (a_n + 1) log(b_n + a).
  const double a_n = prior.a0 + n;
  lomax_rate_ = prior.b0 + stats.angle_sum();
  lomax_power_ = a_n + 1.0;
  const double log_rate = std::log(lomax_rate_);
  lomax_const_ = std::log(a_n) + a_n * log_rate;
  bound_const_ = t_const_ + lomax_const_ - lomax_power_ * log_rate;
}

}  // namespace signature_slam
