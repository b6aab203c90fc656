// Sufficient statistics, posterior and reference log predictives of one cluster
// (docs/model.md section 2).
#include "signature_slam/sampler/cluster_model.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

namespace signature_slam {

namespace {
constexpr double kDim = 3.0;
constexpr double kLogPi = 1.1447298858494002;  // ln(pi)
}  // namespace

ClusterStats::ClusterStats(int colour_bins) : colour_(static_cast<std::size_t>(colour_bins), 0) {}

void ClusterStats::add(const Eigen::Vector3d& s, const SparseColour& c, double a) {
  ++n_;
  const Eigen::Vector3d before = s - mean_;
  mean_ += before / static_cast<double>(n_);
  scatter_.noalias() += before * (s - mean_).transpose();
  for (int i = 0; i < c.nonzero; ++i) add_colour(c.bins[i], c.counts[i]);
  angle_sum_ += a;
}

void ClusterStats::remove(const Eigen::Vector3d& s, const SparseColour& c, double a) {
  if (n_ <= 0) throw std::logic_error("ClusterStats::remove: cluster is empty");
  if (n_ == 1) {
    mean_.setZero();
    scatter_.setZero();
  } else {
    // Inverse of the Welford step: m' = (n m - s) / (n - 1), S' = S - (s - m')(s - m)^T.
    const Eigen::Vector3d previous = (static_cast<double>(n_) * mean_ - s) / (n_ - 1.0);
    scatter_.noalias() -= (s - previous) * (s - mean_).transpose();
    mean_ = previous;
  }
  --n_;
  for (int i = 0; i < c.nonzero; ++i) add_colour(c.bins[i], -c.counts[i]);
  angle_sum_ = n_ == 0 ? 0.0 : angle_sum_ - a;
}

void ClusterStats::add(const ClusterStats& block) {
  if (block.n_ == 0) return;
  const double na = n_;
  const double nb = block.n_;
  const Eigen::Vector3d offset = block.mean_ - mean_;
  n_ += block.n_;
  mean_ += (nb / n_) * offset;
  scatter_.noalias() += block.scatter_ + (na * nb / n_) * offset * offset.transpose();
  for (std::size_t j = 0; j < block.colour_.size(); ++j) colour_[j] += block.colour_[j];
  colour_total_ += block.colour_total_;
  angle_sum_ += block.angle_sum_;
}

void ClusterStats::remove(const ClusterStats& block) {
  if (block.n_ == 0) return;
  if (n_ < block.n_) throw std::logic_error("ClusterStats::remove: block larger than cluster");
  if (n_ == block.n_) {
    mean_.setZero();
    scatter_.setZero();
    angle_sum_ = 0.0;
  } else {
    // The inverse of add: the remaining mean, then their scatter without the pooling term.
    const double rest = n_ - block.n_;
    const Eigen::Vector3d remaining = (n_ * mean_ - block.n_ * block.mean_) / rest;
    const Eigen::Vector3d offset = block.mean_ - remaining;
    scatter_.noalias() -= block.scatter_ + (rest * block.n_ / n_) * offset * offset.transpose();
    mean_ = remaining;
    angle_sum_ -= block.angle_sum_;
  }
  n_ -= block.n_;
  for (std::size_t j = 0; j < block.colour_.size(); ++j) colour_[j] -= block.colour_[j];
  colour_total_ -= block.colour_total_;
}

void ClusterStats::restore(const Moments& before, const SparseColour& c) {
  n_ = before.n;
  mean_ = before.mean;
  scatter_ = before.scatter;
  angle_sum_ = before.angle_sum;
  for (int i = 0; i < c.nonzero; ++i) add_colour(c.bins[i], c.counts[i]);
}

void ClusterStats::restore(const Moments& before, const ClusterStats& block) {
  n_ = before.n;
  mean_ = before.mean;
  scatter_ = before.scatter;
  angle_sum_ = before.angle_sum;
  for (std::size_t j = 0; j < block.colour_.size(); ++j) colour_[j] += block.colour_[j];
  colour_total_ += block.colour_total_;
}

void ClusterStats::add_colour(int bin, int count) {
  colour_[static_cast<std::size_t>(bin)] += count;
  colour_total_ += count;
}

void ClusterStats::reset_colour(int colour_bins) {
  colour_.assign(static_cast<std::size_t>(colour_bins), 0);
  colour_total_ = 0;
}

void ClusterStats::clear_position_and_angle() {
  n_ = 0;
  mean_.setZero();
  scatter_.setZero();
  angle_sum_ = 0.0;
}

SufficientStats ClusterStats::to_sufficient() const {
  SufficientStats out;
  out.n = static_cast<double>(n_);
  out.mean = mean_;
  out.scatter = 0.5 * (scatter_ + scatter_.transpose());
  out.colour_sum.resize(static_cast<Eigen::Index>(colour_.size()));
  for (std::size_t j = 0; j < colour_.size(); ++j)
    out.colour_sum[static_cast<Eigen::Index>(j)] = colour_[j];
  out.angle_sum = angle_sum_;
  return out;
}

Eigen::Matrix3d ClusterPosterior::expected_sigma() const {
  return psi / (nu - kDim - 1.0);
}

Eigen::VectorXd ClusterPosterior::expected_delta() const {
  return q.size() == 0 ? q : Eigen::VectorXd(q / q.sum());
}

ClusterPosterior posterior(const ClusterPrior& prior, const ClusterStats& stats) {
  const double n = stats.n();
  ClusterPosterior post;
  post.kappa = prior.kappa0 + n;
  post.nu = prior.nu0 + n;
  post.mu = (prior.kappa0 * prior.mu0 + n * stats.mean()) / post.kappa;
  const Eigen::Vector3d offset = stats.mean() - prior.mu0;
  const Eigen::Matrix3d scatter = 0.5 * (stats.scatter() + stats.scatter().transpose());
  post.psi = prior.psi0 + scatter + (prior.kappa0 * n / post.kappa) * offset * offset.transpose();
  post.q.resize(static_cast<Eigen::Index>(stats.colour().size()));
  for (std::size_t j = 0; j < stats.colour().size(); ++j)
    post.q[static_cast<Eigen::Index>(j)] = prior.q0 + stats.colour()[j];
  post.a = prior.a0 + n;
  post.b = prior.b0 + stats.angle_sum();
  return post;
}

double log_student_t(const Eigen::Vector3d& x, double dof, const Eigen::Vector3d& loc,
                     const Eigen::Matrix3d& scale) {
  const Eigen::LLT<Eigen::Matrix3d> llt(scale);
  if (llt.info() != Eigen::Success) throw std::invalid_argument("log_student_t: scale not PD");
  const Eigen::Vector3d y = llt.matrixL().solve(x - loc);
  const double log_det = 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
  return std::lgamma(0.5 * (dof + kDim)) - std::lgamma(0.5 * dof) -
         0.5 * kDim * (std::log(dof) + kLogPi) - 0.5 * log_det -
         0.5 * (dof + kDim) * std::log1p(y.squaredNorm() / dof);
}

double log_dirichlet_multinomial(const Eigen::VectorXi& c, const Eigen::VectorXd& q) {
  if (c.size() != q.size()) throw std::invalid_argument("log_dirichlet_multinomial: size");
  const double k = c.sum();
  double out = std::lgamma(k + 1.0) + std::lgamma(q.sum()) - std::lgamma(q.sum() + k);
  for (Eigen::Index j = 0; j < c.size(); ++j)
    out += std::lgamma(q[j] + c[j]) - std::lgamma(q[j]) - std::lgamma(c[j] + 1.0);
  return out;
}

double log_lomax(double a, double shape, double rate) {
  return std::log(shape) + shape * std::log(rate) - (shape + 1.0) * std::log(rate + a);
}

double log_predictive(const ClusterPosterior& post, const Eigen::Vector3d& s,
                      const Eigen::VectorXi& c, double a) {
  const double dof = post.nu - kDim + 1.0;
  const Eigen::Matrix3d scale = post.psi * (post.kappa + 1.0) / (post.kappa * dof);
  double out = log_student_t(s, dof, post.mu, scale) + log_lomax(a, post.a, post.b);
  if (c.size() > 0) out += log_dirichlet_multinomial(c, post.q);
  return out;
}

namespace {
// log Gamma_3(x), the multivariate gamma function in d = 3: d (d - 1) / 4 ln pi + sum_j lgamma.
double log_gamma3(double x) {
  return 1.5 * kLogPi + std::lgamma(x) + std::lgamma(x - 0.5) + std::lgamma(x - 1.0);
}

double log_det(const Eigen::Matrix3d& spd) {
  const Eigen::LLT<Eigen::Matrix3d> llt(spd);
  return 2.0 * llt.matrixLLT().diagonal().array().log().sum();
}
}  // namespace

// The standard conjugate evidences (e.g. Murphy 2007, "Conjugate Bayesian analysis of the Gaussian
// distribution", eq. 266 for the NIW; the Polya urn for the Dirichlet-multinomial).
double log_marginal(const ClusterPrior& prior, const ClusterStats& stats, bool colour) {
  const ClusterPosterior post = posterior(prior, stats);
  const double n = stats.n();
  double out = -0.5 * kDim * n * kLogPi + 0.5 * kDim * std::log(prior.kappa0 / post.kappa) +
               0.5 * prior.nu0 * log_det(prior.psi0) - 0.5 * post.nu * log_det(post.psi) +
               log_gamma3(0.5 * post.nu) - log_gamma3(0.5 * prior.nu0);
  if (colour && post.q.size() > 0) {
    const double v_q0 = prior.q0 * static_cast<double>(post.q.size());
    out += std::lgamma(v_q0) - std::lgamma(post.q.sum());
    for (Eigen::Index j = 0; j < post.q.size(); ++j)
      out += std::lgamma(post.q[j]) - std::lgamma(prior.q0);
  }
  out += prior.a0 * std::log(prior.b0) - std::lgamma(prior.a0) + std::lgamma(post.a) -
         post.a * std::log(post.b);
  return out;
}

}  // namespace signature_slam
