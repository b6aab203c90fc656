// Posterior draws of theta and auxiliary points z ~ F(. | theta) (docs/model.md section 3, T = T2 o
// T1).
#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <random>

#include "signature_slam/sampler/cluster_model.hpp"

namespace signature_slam {

namespace {

// Sigma ~ IW(nu, Psi) by the Bartlett decomposition: W = L A A^T L^T ~ Wishart(nu, Psi^-1) with
// Psi^-1 = L L^T, A lower triangular, A_ii = sqrt(chi2(nu - i)), A_ij ~ N(0, 1); Sigma = W^-1.
Eigen::Matrix3d draw_inverse_wishart(double nu, const Eigen::Matrix3d& psi, Rng& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 3; ++i) {
    std::chi_squared_distribution<double> chi2(nu - i);
    a(i, i) = std::sqrt(chi2(rng));
    for (int j = 0; j < i; ++j) a(i, j) = normal(rng);
  }
  const Eigen::Matrix3d l = Eigen::LLT<Eigen::Matrix3d>(psi.inverse()).matrixL();
  const Eigen::Matrix3d la = l * a;
  const Eigen::Matrix3d w = la * la.transpose();
  const Eigen::Matrix3d sigma = w.inverse();
  return 0.5 * (sigma + sigma.transpose());
}

Eigen::Vector3d draw_normal(const Eigen::Vector3d& mean, const Eigen::Matrix3d& chol_l, Rng& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Vector3d e;
  for (int i = 0; i < 3; ++i) e[i] = normal(rng);
  return mean + chol_l * e;
}

int draw_categorical(const Eigen::VectorXd& cumulative, Rng& rng) {
  const double u =
      std::uniform_real_distribution<double>(0.0, cumulative[cumulative.size() - 1])(rng);
  int j = 0;
  while (j + 1 < cumulative.size() && cumulative[j] <= u) ++j;
  return j;
}

}  // namespace

Theta draw_theta(const ClusterPosterior& post, Rng& rng) {
  Theta theta;
  theta.sigma = draw_inverse_wishart(post.nu, post.psi, rng);
  const Eigen::Matrix3d l = Eigen::LLT<Eigen::Matrix3d>(theta.sigma / post.kappa).matrixL();
  theta.mu = draw_normal(post.mu, l, rng);
  theta.delta.resize(post.q.size());
  for (Eigen::Index j = 0; j < post.q.size(); ++j) {
    theta.delta[j] = std::gamma_distribution<double>(post.q[j], 1.0)(rng);
  }
  if (theta.delta.size() > 0) {
    const double total = theta.delta.sum();
    // A draw where every Gamma(q_j) underflowed to 0 (tiny q): fall back to the mean.
    theta.delta = total > 0.0 ? Eigen::VectorXd(theta.delta / total) : post.expected_delta();
  }
  theta.lambda = std::gamma_distribution<double>(post.a, 1.0 / post.b)(rng);
  if (!(theta.lambda > 0.0 && std::isfinite(theta.lambda))) theta.lambda = post.expected_lambda();
  return theta;
}

void add_auxiliary_points(const Theta& theta, int m, int colour_k, Rng& rng, ClusterStats& out) {
  const Eigen::Matrix3d l = Eigen::LLT<Eigen::Matrix3d>(theta.sigma).matrixL();
  std::exponential_distribution<double> angle(theta.lambda);
  Eigen::VectorXd cumulative(theta.delta.size());
  double running = 0.0;
  for (Eigen::Index j = 0; j < theta.delta.size(); ++j) cumulative[j] = running += theta.delta[j];
  const bool colour = colour_k > 0 && theta.delta.size() > 0;
  const SparseColour none;
  for (int i = 0; i < m; ++i) {
    out.add(draw_normal(theta.mu, l, rng), none, angle(rng));
    for (int k = 0; colour && k < colour_k; ++k)
      out.add_colour(draw_categorical(cumulative, rng), 1);
  }
}

}  // namespace signature_slam
