// One cluster (docs/model.md section 2): statistics, posterior, the three log predictives against
// independent computations, posterior draws against analytic moments, the cached predictive
// against the reference one.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <functional>
#include <random>

#include "sampler/predictive_cache.hpp"

namespace signature_slam {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Matrix3d spd() {
  Eigen::Matrix3d psi;
  psi << 0.04, 0.01, 0.0, 0.01, 0.03, -0.005, 0.0, -0.005, 0.02;
  return psi;
}

ClusterPrior test_prior() {
  ClusterPrior prior;
  prior.mu0 = Eigen::Vector3d(0.1, -0.2, 1.0);
  prior.kappa0 = 0.5;
  prior.nu0 = 7.0;
  prior.psi0 = spd();
  prior.q0 = 0.7;
  prior.a0 = 2.0;
  prior.b0 = 1.5;
  return prior;
}

// Composite Simpson rule of f over [lo, hi] with 2n intervals.
double simpson(const std::function<double(double)>& f, double lo, double hi, int n) {
  const double h = (hi - lo) / (2 * n);
  double sum = f(lo) + f(hi);
  for (int i = 1; i < 2 * n; ++i) sum += (i % 2 == 1 ? 4.0 : 2.0) * f(lo + i * h);
  return sum * h / 3.0;
}

struct Point {
  Eigen::Vector3d s;
  std::vector<std::int32_t> bins, counts;
  double a;
  SparseColour colour() const {
    return SparseColour{bins.data(), counts.data(), static_cast<int>(bins.size())};
  }
};

// A random point with a colour signature of 4 counts over 3 bins.
Point random_point(Rng& rng) {
  std::normal_distribution<double> normal(0.0, 0.1);
  Point p{Eigen::Vector3d(normal(rng), normal(rng), 1.0 + normal(rng)), {}, {}, 0.0};
  std::uniform_int_distribution<int> bin(0, 2);
  int c[3] = {0, 0, 0};
  for (int k = 0; k < 4; ++k) ++c[bin(rng)];
  for (int j = 0; j < 3; ++j) {
    if (c[j] == 0) continue;
    p.bins.push_back(j);
    p.counts.push_back(c[j]);
  }
  p.a = std::exponential_distribution<double>(2.0)(rng);
  return p;
}

Eigen::VectorXi dense(const Point& p) {
  Eigen::VectorXi c = Eigen::VectorXi::Zero(3);
  for (std::size_t i = 0; i < p.bins.size(); ++i) c[p.bins[i]] = p.counts[i];
  return c;
}

ClusterStats stats_of(const std::vector<Point>& points) {
  ClusterStats stats(3);
  for (const Point& p : points) stats.add(p.s, p.colour(), p.a);
  return stats;
}

TEST(ClusterModel, IncrementalStatisticsEqualBatchAfterAddRemove) {
  Rng rng(7);
  std::vector<Point> pool;
  for (int i = 0; i < 40; ++i) pool.push_back(random_point(rng));
  ClusterStats stats(3);
  std::vector<bool> in(pool.size(), false);
  std::uniform_int_distribution<std::size_t> pick(0, pool.size() - 1);
  for (int step = 0; step < 500; ++step) {
    const std::size_t i = pick(rng);
    if (in[i]) {
      stats.remove(pool[i].s, pool[i].colour(), pool[i].a);
    } else {
      stats.add(pool[i].s, pool[i].colour(), pool[i].a);
    }
    in[i] = !in[i];
  }
  // Batch: n, sbar = sum s / n, S = sum (s - sbar)(s - sbar)^T, colour and angle sums.
  int n = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::VectorXi colour = Eigen::VectorXi::Zero(3);
  double angles = 0.0;
  for (std::size_t i = 0; i < pool.size(); ++i) {
    if (!in[i]) continue;
    ++n;
    sum += pool[i].s;
    colour += dense(pool[i]);
    angles += pool[i].a;
  }
  ASSERT_GT(n, 2);
  const Eigen::Vector3d mean = sum / n;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < pool.size(); ++i)
    if (in[i]) scatter += (pool[i].s - mean) * (pool[i].s - mean).transpose();
  EXPECT_EQ(stats.n(), n);
  EXPECT_LT((stats.mean() - mean).norm(), 1e-12);
  EXPECT_LT((stats.scatter() - scatter).norm(), 1e-12);
  for (int j = 0; j < 3; ++j) EXPECT_EQ(stats.colour()[static_cast<std::size_t>(j)], colour[j]);
  EXPECT_EQ(stats.colour_total(), colour.sum());
  EXPECT_NEAR(stats.angle_sum(), angles, 1e-12);
}

TEST(ClusterModel, RemovingFromEmptyClusterThrows) {
  ClusterStats stats(0);
  EXPECT_THROW(stats.remove(Eigen::Vector3d::Zero(), SparseColour{}, 0.0), std::logic_error);
}

TEST(ClusterModel, PosteriorMatchesRawMomentForm) {
  Rng rng(3);
  std::vector<Point> points;
  for (int i = 0; i < 15; ++i) points.push_back(random_point(rng));
  const ClusterPrior prior = test_prior();
  const ClusterPosterior post = posterior(prior, stats_of(points));
  // Independent form of the NIW update: Psi_n = Psi0 + sum s s^T + kappa0 mu0 mu0^T
  // - kappa_n mu_n mu_n^T, mu_n = (kappa0 mu0 + sum s) / kappa_n.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  double angles = 0.0;
  Eigen::VectorXi colour = Eigen::VectorXi::Zero(3);
  for (const Point& p : points) {
    sum += p.s;
    outer += p.s * p.s.transpose();
    angles += p.a;
    colour += dense(p);
  }
  const double kappa = prior.kappa0 + 15.0;
  const Eigen::Vector3d mu = (prior.kappa0 * prior.mu0 + sum) / kappa;
  const Eigen::Matrix3d psi = prior.psi0 + outer +
                              prior.kappa0 * prior.mu0 * prior.mu0.transpose() -
                              kappa * mu * mu.transpose();
  EXPECT_DOUBLE_EQ(post.kappa, kappa);
  EXPECT_DOUBLE_EQ(post.nu, prior.nu0 + 15.0);
  EXPECT_LT((post.mu - mu).norm(), 1e-12);
  EXPECT_LT((post.psi - psi).norm(), 1e-10);
  for (int j = 0; j < 3; ++j) EXPECT_DOUBLE_EQ(post.q[j], prior.q0 + colour[j]);
  EXPECT_DOUBLE_EQ(post.a, prior.a0 + 15.0);
  EXPECT_NEAR(post.b, prior.b0 + angles, 1e-12);
  EXPECT_LT((post.expected_sigma() - psi / (prior.nu0 + 15.0 - 4.0)).norm(), 1e-10);
  EXPECT_NEAR(post.expected_delta().sum(), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(post.expected_lambda(), post.a / post.b);
}

// The Student-t predictive is E_{(mu, Sigma) ~ NIW posterior}[N(x | mu, Sigma)]: Monte Carlo over
// posterior draws, within 4 standard errors of the mean.
TEST(ClusterModel, StudentTPredictiveEqualsMonteCarloOfNormalTimesNiw) {
  Rng rng(11);
  std::vector<Point> points;
  for (int i = 0; i < 8; ++i) points.push_back(random_point(rng));
  const ClusterPosterior post = posterior(test_prior(), stats_of(points));
  const double dof = post.nu - 2.0;
  const Eigen::Matrix3d scale = post.psi * (post.kappa + 1.0) / (post.kappa * dof);
  for (const Eigen::Vector3d& x :
       {Eigen::Vector3d(post.mu), Eigen::Vector3d(post.mu + Eigen::Vector3d(0.08, -0.05, 0.1))}) {
    const int draws = 100000;
    double sum = 0.0;
    double sum_sq = 0.0;
    for (int i = 0; i < draws; ++i) {
      const Theta theta = draw_theta(post, rng);
      const Eigen::LLT<Eigen::Matrix3d> llt(theta.sigma);
      const double maha = llt.matrixL().solve(x - theta.mu).squaredNorm();
      const double det = llt.matrixL().toDenseMatrix().diagonal().prod();
      const double density = std::exp(-0.5 * maha) / (std::pow(2.0 * kPi, 1.5) * det);
      sum += density;
      sum_sq += density * density;
    }
    const double mean = sum / draws;
    const double se = std::sqrt((sum_sq / draws - mean * mean) / draws);
    EXPECT_NEAR(std::exp(log_student_t(x, dof, post.mu, scale)), mean, 4.0 * se);
  }
}

TEST(ClusterModel, StudentTMatchesUnivariateClosedFormForDiagonalScale) {
  // With a diagonal scale the density is not a product of t's, but at x = loc it is
  // Gamma((nu+3)/2) / (Gamma(nu/2) (nu pi)^1.5 sqrt(det)): closed form.
  const double dof = 5.0;
  const Eigen::Matrix3d scale = Eigen::Vector3d(0.5, 2.0, 1.5).asDiagonal();
  const double expected =
      std::tgamma(4.0) / (std::tgamma(2.5) * std::pow(dof * kPi, 1.5) * std::sqrt(0.5 * 2.0 * 1.5));
  EXPECT_NEAR(std::exp(log_student_t(Eigen::Vector3d::Ones(), dof, Eigen::Vector3d::Ones(), scale)),
              expected, 1e-12);
}

TEST(ClusterModel, DirichletMultinomialSumsToOneOverItsSupport) {
  const Eigen::Vector3d q(0.5, 1.2, 3.0);
  const int k = 6;
  double total = 0.0;
  for (int c0 = 0; c0 <= k; ++c0)
    for (int c1 = 0; c0 + c1 <= k; ++c1)
      total += std::exp(log_dirichlet_multinomial(Eigen::Vector3i(c0, c1, k - c0 - c1), q));
  EXPECT_NEAR(total, 1.0, 1e-12);
}

TEST(ClusterModel, DirichletMultinomialEqualsBetaBinomialIntegral) {
  // V = 2: DirMult((c, k - c) | q) = int Binom(c | k, p) Beta(p | q1, q2) dp, by Simpson.
  const Eigen::Vector2d q(1.5, 2.5);
  const int k = 5;
  const double beta = std::tgamma(q[0]) * std::tgamma(q[1]) / std::tgamma(q.sum());
  for (int c = 0; c <= k; ++c) {
    const double binom = std::tgamma(k + 1.0) / (std::tgamma(c + 1.0) * std::tgamma(k - c + 1.0));
    const double integral = simpson(
        [&](double p) {
          return binom * std::pow(p, c + q[0] - 1.0) * std::pow(1.0 - p, k - c + q[1] - 1.0) / beta;
        },
        0.0, 1.0, 20000);
    EXPECT_NEAR(std::exp(log_dirichlet_multinomial(Eigen::Vector2i(c, k - c), q)), integral, 1e-7);
  }
}

TEST(ClusterModel, LomaxNormalisesAndIsTheGammaExponentialMixture) {
  const double shape = 3.5;
  const double rate = 1.7;
  // int_0^inf Lomax da with a = t / (1 - t), da = dt / (1 - t)^2.
  const double total = simpson(
      [&](double t) {
        if (t >= 1.0) return 0.0;
        const double a = t / (1.0 - t);
        return std::exp(log_lomax(a, shape, rate)) / ((1.0 - t) * (1.0 - t));
      },
      0.0, 1.0, 20000);
  EXPECT_NEAR(total, 1.0, 1e-8);
  // Lomax(a) = int lambda e^{-lambda a} Gamma(lambda | shape, rate) d lambda.
  for (double a : {0.0, 0.3, 2.0}) {
    const double mixture = simpson(
        [&](double lambda) {
          return lambda * std::exp(-lambda * a) * std::pow(rate, shape) *
                 std::pow(lambda, shape - 1.0) * std::exp(-rate * lambda) / std::tgamma(shape);
        },
        0.0, 60.0, 20000);
    EXPECT_NEAR(std::exp(log_lomax(a, shape, rate)), mixture, 1e-9);
  }
}

TEST(ClusterModel, CachedPredictiveEqualsReference) {
  Rng rng(5);
  std::vector<Point> points;
  for (int i = 0; i < 12; ++i) points.push_back(random_point(rng));
  const ClusterPrior prior = test_prior();
  PredictiveTables tables;
  tables.per_bin = LgammaTable(prior.q0);
  tables.total = LgammaTable(3 * prior.q0);
  tables.colour_k = 4;
  tables.per_bin.reserve(200);
  tables.total.reserve(200);
  tables.reserve_t_norms(prior.nu0, 5);  // n = 0, 1 from the table, n = 12 computed directly
  for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{12}}) {
    const ClusterStats stats =
        stats_of(std::vector<Point>(points.begin(), points.begin() + static_cast<long>(n)));
    PredictiveCache cache;
    cache.update(prior, stats, tables);
    const Point x = random_point(rng);
    // The cache leaves out log k_c! / prod c_j!, the same for every cluster.
    const Eigen::VectorXi c = dense(x);
    double coef = std::lgamma(5.0);
    for (int j = 0; j < 3; ++j) coef -= std::lgamma(c[j] + 1.0);
    const double reference = log_predictive(posterior(prior, stats), x.s, c, x.a);
    EXPECT_NEAR(cache.log_predictive(x.s.data(), x.colour(), x.a, stats.colour(), tables) + coef,
                reference, 1e-9);
  }
}

// The closed-form evidence equals the chain rule of the reference predictives (each point's
// multinomial coefficient taken out), in two different orders; with and without colour.
TEST(ClusterModel, LogMarginalIsTheChainRuleOfPredictives) {
  Rng rng(23);
  std::vector<Point> points;
  for (int i = 0; i < 15; ++i) points.push_back(random_point(rng));
  const ClusterPrior prior = test_prior();
  EXPECT_NEAR(log_marginal(prior, ClusterStats(3), true), 0.0, 1e-12);
  const auto chain = [&](const std::vector<Point>& order, bool colour) {
    ClusterStats stats(3);
    double out = 0.0;
    for (const Point& x : order) {
      const Eigen::VectorXi c = colour ? dense(x) : Eigen::VectorXi();
      out += log_predictive(posterior(prior, stats), x.s, c, x.a);
      if (colour) {
        out -= std::lgamma(5.0);
        for (int j = 0; j < 3; ++j) out += std::lgamma(c[j] + 1.0);
      }
      stats.add(x.s, x.colour(), x.a);
    }
    return out;
  };
  std::vector<Point> reversed(points.rbegin(), points.rend());
  for (const bool colour : {true, false}) {
    const double closed = log_marginal(prior, stats_of(points), colour);
    EXPECT_NEAR(closed, chain(points, colour), 1e-8 * std::abs(closed));
    EXPECT_NEAR(closed, chain(reversed, colour), 1e-8 * std::abs(closed));
  }
}

TEST(ClusterModel, CachedPredictiveWithoutColourDropsTheColourTerm) {
  const ClusterPrior prior = test_prior();
  const PredictiveTables tables;  // colour_k = 0: no colour term
  Rng rng(9);
  const Point x = random_point(rng);
  ClusterStats stats(0);
  stats.add(x.s + Eigen::Vector3d(0.01, 0.0, 0.0), SparseColour{}, 0.2);
  PredictiveCache cache;
  cache.update(prior, stats, tables);
  const double reference = log_predictive(posterior(prior, stats), x.s, Eigen::VectorXi(), x.a);
  EXPECT_NEAR(cache.log_predictive(x.s.data(), SparseColour{}, x.a, stats.colour(), tables),
              reference, 1e-10);
}

// The pruning bound never drops a term above the floor: with a floor, the cached predictive is
// either the exact value or -infinity, and -infinity only when the exact value is below the floor.
TEST(ClusterModel, BoundedPredictiveIsExactOrProvablyBelowFloor) {
  Rng rng(19);
  std::vector<Point> points;
  for (int i = 0; i < 30; ++i) points.push_back(random_point(rng));
  const ClusterPrior prior = test_prior();
  PredictiveTables tables;
  tables.per_bin = LgammaTable(prior.q0);
  tables.total = LgammaTable(3 * prior.q0);
  tables.colour_k = 4;
  tables.per_bin.reserve(200);
  tables.total.reserve(200);
  const ClusterStats stats = stats_of(points);
  PredictiveCache cache;
  cache.update(prior, stats, tables);
  std::normal_distribution<double> far(0.0, 0.6);
  int pruned = 0;
  for (int trial = 0; trial < 400; ++trial) {
    Point x = random_point(rng);
    x.s += Eigen::Vector3d(far(rng), far(rng), far(rng));
    const Eigen::VectorXi c = dense(x);
    double coef = std::lgamma(5.0);
    for (int j = 0; j < 3; ++j) coef -= std::lgamma(c[j] + 1.0);
    const double exact = cache.log_predictive(x.s.data(), x.colour(), x.a, stats.colour(), tables);
    const double floor = exact + (trial % 2 == 0 ? -1.0 : 1.0) * 0.5 * (trial % 7);
    const double bounded =
        cache.log_predictive(x.s.data(), x.colour(), x.a, stats.colour(), tables, floor, -coef);
    if (std::isinf(bounded)) {
      EXPECT_LT(exact, floor);
      ++pruned;
    } else {
      EXPECT_EQ(bounded, exact);
    }
  }
  EXPECT_GT(pruned, 0);
}

TEST(ClusterModel, PosteriorDrawsMatchAnalyticMoments) {
  ClusterPosterior post;
  post.kappa = 5.0;
  post.nu = 12.0;
  post.mu = Eigen::Vector3d(0.2, -0.1, 1.3);
  post.psi = spd();
  post.q = Eigen::Vector3d(2.0, 3.0, 5.0);
  post.a = 4.0;
  post.b = 2.5;
  Rng rng(21);
  const int draws = 40000;
  Eigen::Vector3d mu_sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d mu_outer = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d sigma_sum = Eigen::Matrix3d::Zero();
  Eigen::Vector3d delta_sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d delta_outer = Eigen::Matrix3d::Zero();
  double lambda_sum = 0.0;
  double lambda_sq = 0.0;
  for (int i = 0; i < draws; ++i) {
    const Theta t = draw_theta(post, rng);
    mu_sum += t.mu;
    mu_outer += t.mu * t.mu.transpose();
    sigma_sum += t.sigma;
    delta_sum += t.delta;
    delta_outer += t.delta * t.delta.transpose();
    lambda_sum += t.lambda;
    lambda_sq += t.lambda * t.lambda;
  }
  const Eigen::Vector3d mu_mean = mu_sum / draws;
  const Eigen::Matrix3d mu_cov = mu_outer / draws - mu_mean * mu_mean.transpose();
  // NIW: E[mu] = mu_n, E[Sigma] = Psi / (nu - 4), Cov(mu) = E[Sigma] / kappa.
  const Eigen::Matrix3d e_sigma = post.psi / (post.nu - 4.0);
  const double scale = e_sigma.norm();
  EXPECT_LT((mu_mean - post.mu).norm(), 5.0 * std::sqrt(e_sigma.trace() / post.kappa / draws));
  EXPECT_LT((sigma_sum / draws - e_sigma).norm(), 0.03 * scale);
  EXPECT_LT((mu_cov - e_sigma / post.kappa).norm(), 0.03 * scale / post.kappa);
  // Dirichlet: mean q / Q, Cov = (diag(q) Q - q q^T) / (Q^2 (Q + 1)), the covariance as
  // corrected in docs/model.md section 9.1 (a positive variance).
  const double total = post.q.sum();
  const Eigen::Vector3d d_mean = delta_sum / draws;
  const Eigen::Matrix3d d_cov = delta_outer / draws - d_mean * d_mean.transpose();
  const Eigen::Matrix3d d_expected =
      (Eigen::Matrix3d(post.q.asDiagonal()) * total - post.q * post.q.transpose()) /
      (total * total * (total + 1.0));
  EXPECT_LT((d_mean - post.q / total).norm(), 0.003);
  EXPECT_LT((d_cov - d_expected).norm(), 0.03 * d_expected.norm());
  // Gamma(shape a, rate b): mean a / b, variance a / b^2.
  const double l_mean = lambda_sum / draws;
  EXPECT_NEAR(l_mean, post.a / post.b, 0.02 * post.a / post.b);
  EXPECT_NEAR(lambda_sq / draws - l_mean * l_mean, post.a / (post.b * post.b),
              0.04 * post.a / (post.b * post.b));
}

TEST(ClusterModel, AuxiliaryPointsFollowTheta) {
  Theta theta;
  theta.mu = Eigen::Vector3d(1.0, 2.0, 3.0);
  theta.sigma = spd();
  theta.delta = Eigen::Vector3d(0.2, 0.5, 0.3);
  theta.lambda = 2.0;
  Rng rng(2);
  ClusterStats stats(3);
  const int m = 30000;
  add_auxiliary_points(theta, m, 4, rng, stats);
  EXPECT_EQ(stats.n(), m);
  EXPECT_EQ(stats.colour_total(), 4 * m);
  EXPECT_LT((stats.mean() - theta.mu).norm(), 0.01);
  EXPECT_LT((stats.scatter() / (m - 1) - theta.sigma).norm(), 0.05 * theta.sigma.norm());
  for (int j = 0; j < 3; ++j)
    EXPECT_NEAR(stats.colour()[static_cast<std::size_t>(j)] / (4.0 * m), theta.delta[j], 0.01);
  EXPECT_NEAR(stats.angle_sum() / m, 1.0 / theta.lambda, 0.02);
}

TEST(ClusterModel, PriorValidationNamesTheField) {
  const auto message = [](ClusterPrior p) {
    try {
      check_config(p, "sampler");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  ClusterPrior p = test_prior();
  EXPECT_EQ(message(p), "");
  EXPECT_EQ(message(ClusterPrior{}), "");
  p.nu0 = 4.0;
  EXPECT_EQ(message(p), "sampler/prior_cov_dof: expected > 4, got 4");
  p = test_prior();
  p.psi0(2, 2) = -1.0;
  EXPECT_NE(
      message(p).find("sampler/prior_cov_scale: expected a symmetric positive-definite matrix"),
      std::string::npos);
  p = test_prior();
  p.psi0(0, 1) = 0.5;
  EXPECT_NE(
      message(p).find("sampler/prior_cov_scale: expected a symmetric positive-definite matrix"),
      std::string::npos);
  p = test_prior();
  p.kappa0 = 0.0;
  EXPECT_NE(message(p).find("sampler/prior_mean_strength"), std::string::npos);
  p = test_prior();
  p.q0 = std::nan("");
  EXPECT_NE(message(p).find("sampler/prior_colour_counts"), std::string::npos);
  p = test_prior();
  p.a0 = -1.0;
  EXPECT_NE(message(p).find("sampler/prior_angle_shape"), std::string::npos);
  p = test_prior();
  p.b0 = 0.0;
  EXPECT_NE(message(p).find("sampler/prior_angle_rate"), std::string::npos);
  p = test_prior();
  p.mu0[1] = std::nan("");
  EXPECT_NE(message(p).find("sampler/prior_mean"), std::string::npos);
}

}  // namespace
}  // namespace signature_slam
