// The five closed-form divergences of docs/model.md section 5: zero at identical arguments,
// symmetry of W2 and H^2, hand-worked 1-D and diagonal values, Monte Carlo and quadrature checks,
// the covariance floor, and refusal of bad input.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "signature_slam/common/types.hpp"
#include "signature_slam/matching/divergence.hpp"

namespace signature_slam {
namespace {

Eigen::Matrix3d random_spd(Rng& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Matrix3d a;
  for (int i = 0; i < 9; ++i) a(i / 3, i % 3) = g(rng);
  return 0.01 * (a * a.transpose() + 0.5 * Eigen::Matrix3d::Identity());
}

Eigen::Vector3d random_vec(Rng& rng) {
  std::normal_distribution<double> g(0.0, 0.3);
  return {g(rng), g(rng), g(rng)};
}

TEST(Divergence, ZeroForIdenticalArguments) {
  Rng rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d s = random_spd(rng);
    const Eigen::Vector3d m = random_vec(rng);
    EXPECT_NEAR(gaussian_kl(m, s, m, s), 0.0, 1e-12);
    EXPECT_NEAR(gaussian_w2_squared(m, s, m, s), 0.0, 1e-12);
    EXPECT_NEAR(exponential_kl(3.7, 3.7), 0.0, 1e-15);
    EXPECT_NEAR(exponential_hellinger2(3.7, 3.7), 0.0, 1e-15);
    Eigen::VectorXd p(4);
    p << 0.1, 0.2, 0.3, 0.4;
    EXPECT_NEAR(categorical_kl(p, p), 0.0, 1e-15);
  }
}

TEST(Divergence, WassersteinAndHellingerAreSymmetric) {
  Rng rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d so = random_spd(rng), sl = random_spd(rng);
    const Eigen::Vector3d mo = random_vec(rng), ml = random_vec(rng);
    const double w = gaussian_w2_squared(mo, so, ml, sl);
    EXPECT_NEAR(gaussian_w2_squared(ml, sl, mo, so), w, 1e-12 * (1.0 + w));
  }
  EXPECT_NEAR(exponential_hellinger2(0.3, 5.0), exponential_hellinger2(5.0, 0.3), 1e-15);
  // The KLs are not symmetric: KL(Exp(2)||Exp(1)) = ln 2 - 1/2, KL(Exp(1)||Exp(2)) = 1 - ln 2.
  EXPECT_GT(std::abs(exponential_kl(2.0, 1.0) - exponential_kl(1.0, 2.0)), 0.1);
}

TEST(Divergence, HandWorkedGaussianValues) {
  // 1-D in x (y, z identical unit variances): so = 1, sl = 4, delta = 2:
  // KL = 1/2 [1/4 + 4/4 - 1 + ln 4] = 1/2 [0.25 + 1.3862943611] = 0.8181471806
  // W2^2 = delta^2 + (sqrt(1) - sqrt(4))^2 = 4 + 1 = 5
  const Eigen::Vector3d mo(0, 0, 0), ml(2, 0, 0);
  const Eigen::Matrix3d so = Eigen::Vector3d(1, 1, 1).asDiagonal();
  const Eigen::Matrix3d sl = Eigen::Vector3d(4, 1, 1).asDiagonal();
  EXPECT_NEAR(gaussian_kl(mo, so, ml, sl), 0.8181471806, 1e-9);
  EXPECT_NEAR(gaussian_w2_squared(mo, so, ml, sl), 5.0, 1e-12);

  // Diagonal: So = diag(1, 2, 3), Sl = diag(2, 2, 6), delta = (1, 0, 0):
  // tr(Sl^-1 So) = 0.5 + 1 + 0.5 = 2, Mahalanobis = 1/2, ln det Sl / det So = ln(24 / 6) = ln 4
  // KL = 1/2 [2 + 0.5 - 3 + 1.3862943611] = 0.4431471806
  const Eigen::Matrix3d so2 = Eigen::Vector3d(1, 2, 3).asDiagonal();
  const Eigen::Matrix3d sl2 = Eigen::Vector3d(2, 2, 6).asDiagonal();
  EXPECT_NEAR(gaussian_kl(mo, so2, Eigen::Vector3d(1, 0, 0), sl2), 0.4431471806, 1e-9);

  // Diagonal W2: So = diag(1, 4, 9), Sl = diag(4, 4, 1), delta = (1, 2, 2):
  // W2^2 = 9 + (1 - 2)^2 + (2 - 2)^2 + (3 - 1)^2 = 14
  const Eigen::Matrix3d so3 = Eigen::Vector3d(1, 4, 9).asDiagonal();
  const Eigen::Matrix3d sl3 = Eigen::Vector3d(4, 4, 1).asDiagonal();
  const Eigen::Vector3d ml3(1, 2, 2);
  EXPECT_NEAR(gaussian_w2_squared(mo, so3, ml3, sl3), 14.0, 1e-12);

  // Both divergences are invariant under a common rotation, which makes the matrices
  // non-diagonal (and non-commuting with the axes): the same values must come out.
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_NEAR(
      gaussian_w2_squared(r * mo, r * so3 * r.transpose(), r * ml3, r * sl3 * r.transpose()), 14.0,
      1e-10);
  EXPECT_NEAR(gaussian_kl(r * mo, r * so2 * r.transpose(), r * Eigen::Vector3d(1, 0, 0),
                          r * sl2 * r.transpose()),
              0.4431471806, 1e-9);
}

TEST(Divergence, HandWorkedExponentialAndCategoricalValues) {
  // KL(Exp(2) || Exp(1)) = ln 2 + 1/2 - 1 = 0.1931471806
  EXPECT_NEAR(exponential_kl(2.0, 1.0), 0.1931471806, 1e-10);
  // H^2(Exp(2), Exp(1)) = 1 - 2 sqrt(2) / 3 = 0.0571909584
  EXPECT_NEAR(exponential_hellinger2(2.0, 1.0), 0.0571909584, 1e-10);
  // KL((1/2, 1/2) || (1/4, 3/4)) = 1/2 ln 2 + 1/2 ln(2/3) = 0.1438410362
  Eigen::VectorXd po(2), pl(2);
  po << 0.5, 0.5;
  pl << 0.25, 0.75;
  EXPECT_NEAR(categorical_kl(po, pl), 0.1438410362, 1e-10);
}

TEST(Divergence, GaussianKlAgreesWithMonteCarlo) {
  // KL(o || l) = E_o[ln N_o(x) - ln N_l(x)], estimated from 200,000 draws of N_o; the tolerance
  // is 4 standard errors of that mean.
  Rng rng(2024);
  const Eigen::Matrix3d so = random_spd(rng), sl = random_spd(rng);
  const Eigen::Vector3d mo = random_vec(rng) * 0.2, ml = random_vec(rng) * 0.2;
  const Eigen::LLT<Eigen::Matrix3d> lo(so), ll(sl);
  const Eigen::Matrix3d lo_l = lo.matrixL();
  const double half_logdet_o = std::log(lo_l.diagonal().prod());
  const double half_logdet_l = std::log(Eigen::Matrix3d(ll.matrixL()).diagonal().prod());
  std::normal_distribution<double> g(0.0, 1.0);
  const int n = 200000;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d z(g(rng), g(rng), g(rng));
    const Eigen::Vector3d x = mo + lo_l * z;
    const Eigen::Vector3d dl = ll.matrixL().solve(x - ml);
    const double ratio =
        (-0.5 * z.squaredNorm() - half_logdet_o) - (-0.5 * dl.squaredNorm() - half_logdet_l);
    sum += ratio;
    sum2 += ratio * ratio;
  }
  const double mean = sum / n;
  const double se = std::sqrt((sum2 / n - mean * mean) / n);
  EXPECT_NEAR(gaussian_kl(mo, so, ml, sl), mean, 4.0 * se);
}

TEST(Divergence, ExponentialFormsAgreeWithQuadrature) {
  // KL = int p ln(p/q) da and H^2 = 1 - int sqrt(p q) da over [0, 60] (tails < e^-60) by the
  // composite Simpson rule with 600,000 intervals.
  const double lo = 1.3, ll = 0.4;
  const int n = 600000;
  const double h = 60.0 / n;
  double kl = 0.0, bc = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double a = i * h;
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    const double p = lo * std::exp(-lo * a), q = ll * std::exp(-ll * a);
    kl += w * p * (std::log(lo / ll) - (lo - ll) * a);
    bc += w * std::sqrt(p * q);
  }
  EXPECT_NEAR(exponential_kl(lo, ll), kl * h / 3.0, 1e-9);
  EXPECT_NEAR(exponential_hellinger2(lo, ll), 1.0 - bc * h / 3.0, 1e-9);
}

TEST(Divergence, NearSingularCovariancesAreFiniteThroughTheFloor) {
  const Eigen::Vector3d m(0.1, 0.2, 0.3);
  const Eigen::Matrix3d zero = Eigen::Matrix3d::Zero();
  const Eigen::Matrix3d flat = Eigen::Vector3d(0.01, 0.01, 1e-30).asDiagonal();
  const Eigen::Matrix3d round = Eigen::Matrix3d::Identity() * 0.01;
  for (const Eigen::Matrix3d& s : {zero, flat}) {
    EXPECT_TRUE(std::isfinite(gaussian_kl(m, s, m, round)));
    EXPECT_TRUE(std::isfinite(gaussian_kl(m, round, m, s)));
    EXPECT_TRUE(std::isfinite(gaussian_w2_squared(m, s, m, round)));
  }
  // The floor replaces eigenvalues below it: a zero covariance acts exactly as floor * I.
  const Eigen::Matrix3d floor_i = Eigen::Matrix3d::Identity() * kCovarianceFloor;
  EXPECT_DOUBLE_EQ(gaussian_kl(m, zero, m, round), gaussian_kl(m, floor_i, m, round));
  EXPECT_DOUBLE_EQ(gaussian_kl(m, round, m, zero, 1e-4),
                   gaussian_kl(m, round, m, Eigen::Matrix3d::Identity() * 1e-4));
  // Covariances above the floor are untouched: same value as the hand formula (KL of 1-D
  // variances 0.01 vs 0.02 in x: 1/2 [1/2 - 1 + ln 2] = 0.0965735903).
  const Eigen::Matrix3d wider = Eigen::Vector3d(0.02, 0.01, 0.01).asDiagonal();
  EXPECT_NEAR(gaussian_kl(m, round, m, wider), 0.0965735903, 1e-9);
}

TEST(Divergence, BadInputIsRefusedWithAMessage) {
  const Eigen::Vector3d m = Eigen::Vector3d::Zero();
  const Eigen::Matrix3d s = Eigen::Matrix3d::Identity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(gaussian_kl(Eigen::Vector3d(nan, 0, 0), s, m, s), std::invalid_argument);
  EXPECT_THROW(gaussian_w2_squared(m, s * nan, m, s), std::invalid_argument);
  const Eigen::Matrix3d indefinite = Eigen::Vector3d(1, -1, 1).asDiagonal();
  EXPECT_THROW(gaussian_kl(m, s, m, indefinite), std::invalid_argument);
  EXPECT_THROW(gaussian_kl(m, s, m, s, 0.0), std::invalid_argument);
  EXPECT_THROW(exponential_kl(0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(exponential_hellinger2(1.0, -2.0), std::invalid_argument);
  EXPECT_THROW(exponential_kl(1.0, std::numeric_limits<double>::infinity()), std::invalid_argument);
  Eigen::VectorXd p2(2), p3(3), bad(2), zero_bin(2);
  p2 << 0.5, 0.5;
  p3 << 0.2, 0.3, 0.5;
  bad << 0.5, 0.6;
  zero_bin << 1.0, 0.0;
  EXPECT_THROW(categorical_kl(p2, p3), std::invalid_argument);
  EXPECT_THROW(categorical_kl(bad, p2), std::invalid_argument);
  try {
    categorical_kl(p2, zero_bin);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("probability 0"), std::string::npos);
  }
  // An observation's zero bin contributes 0: KL((1, 0) || (1/2, 1/2)) = ln 2.
  EXPECT_NEAR(categorical_kl(zero_bin, p2), std::log(2.0), 1e-15);
  SignatureView o{m, s, p2, 1.0}, l{m, s, Eigen::VectorXd(), 1.0};
  EXPECT_THROW(divergences(o, l), std::invalid_argument);
}

TEST(Divergence, VectorWithoutColourHasZeroCategoricalTerm) {
  // W2 of the vector is the square root of W2^2: 1-D means 3 apart, equal covariances: W2 = 3.
  const Eigen::Matrix3d s = Eigen::Matrix3d::Identity() * 0.01;
  SignatureView o{Eigen::Vector3d(0, 0, 0), s, Eigen::VectorXd(), 2.0};
  SignatureView l{Eigen::Vector3d(3, 0, 0), s, Eigen::VectorXd(), 1.0};
  const DivergenceVector d = divergences(o, l);
  EXPECT_NEAR(d.gaussian_w2, 3.0, 1e-12);
  EXPECT_NEAR(d.gaussian_kl, 0.5 * 9.0 / 0.01, 1e-9);  // Mahalanobis term only: 1/2 * 9 / 0.01
  EXPECT_NEAR(d.exponential_kl, 0.1931471806, 1e-10);
  EXPECT_EQ(d.categorical_kl, 0.0);
}

}  // namespace
}  // namespace signature_slam
