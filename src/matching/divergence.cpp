// Closed-form divergences of docs/model.md section 5.
#include "signature_slam/matching/divergence.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace signature_slam {
namespace {

// A covariance as U diag(e) U^T with every eigenvalue floored at `floor`.
struct FlooredCovariance {
  Eigen::Matrix3d u;
  Eigen::Vector3d e;

  Eigen::Matrix3d inverse() const { return u * e.cwiseInverse().asDiagonal() * u.transpose(); }
  Eigen::Matrix3d sqrt() const { return u * e.cwiseSqrt().asDiagonal() * u.transpose(); }
  Eigen::Matrix3d matrix() const { return u * e.asDiagonal() * u.transpose(); }
  double log_det() const { return e.array().log().sum(); }
};

void check_mean(const Eigen::Vector3d& m, const char* what) {
  if (!m.allFinite()) throw std::invalid_argument(std::string(what) + " mean is not finite");
}

FlooredCovariance floored(const Eigen::Matrix3d& s, double floor, const char* what) {
  if (!s.allFinite()) throw std::invalid_argument(std::string(what) + " covariance is not finite");
  if (!(floor > 0.0) || !std::isfinite(floor)) {
    throw std::invalid_argument("covariance floor must be finite and > 0");
  }
  const Eigen::Matrix3d sym = 0.5 * (s + s.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(sym);
  const Eigen::Vector3d e = eig.eigenvalues();
  // Rounding (e.g. float storage) leaves eigenvalues of a PSD matrix slightly negative; a clearly
  // negative one is an indefinite matrix, refused.
  if (e.minCoeff() < -1e-6 * std::max(1e-12, e.cwiseAbs().maxCoeff())) {
    throw std::invalid_argument(std::string(what) + " covariance is not positive semi-definite");
  }
  return {eig.eigenvectors(), e.cwiseMax(floor)};
}

void check_rate(double lambda, const char* what) {
  if (!std::isfinite(lambda) || !(lambda > 0.0)) {
    throw std::invalid_argument(std::string(what) + " rate lambda must be finite and > 0");
  }
}

void check_probs(const Eigen::VectorXd& p, const char* what) {
  if (!p.allFinite() || p.minCoeff() < 0.0 || std::abs(p.sum() - 1.0) > 1e-4) {
    throw std::invalid_argument(std::string(what) +
                                " colour probabilities must be finite, >= 0 and sum to 1");
  }
}

}  // namespace

double gaussian_kl(const Eigen::Vector3d& mo, const Eigen::Matrix3d& so, const Eigen::Vector3d& ml,
                   const Eigen::Matrix3d& sl, double floor) {
  check_mean(mo, "observation");
  check_mean(ml, "landmark");
  const FlooredCovariance o = floored(so, floor, "observation");
  const FlooredCovariance l = floored(sl, floor, "landmark");
  const Eigen::Matrix3d sl_inv = l.inverse();
  const Eigen::Vector3d dm = ml - mo;
  const double kl =
      0.5 * ((sl_inv * o.matrix()).trace() + dm.dot(sl_inv * dm) - 3.0 + l.log_det() - o.log_det());
  return std::max(0.0, kl);  // >= 0 in exact arithmetic; clamps rounding at identical arguments
}

double gaussian_w2_squared(const Eigen::Vector3d& mo, const Eigen::Matrix3d& so,
                           const Eigen::Vector3d& ml, const Eigen::Matrix3d& sl, double floor) {
  check_mean(mo, "observation");
  check_mean(ml, "landmark");
  const FlooredCovariance o = floored(so, floor, "observation");
  const FlooredCovariance l = floored(sl, floor, "landmark");
  const Eigen::Matrix3d root_l = l.sqrt();
  const Eigen::Matrix3d cross = root_l * o.matrix() * root_l;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (cross + cross.transpose()),
                                                     Eigen::EigenvaluesOnly);
  const double cross_trace = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().sum();
  const double w2 = (mo - ml).squaredNorm() + o.e.sum() + l.e.sum() - 2.0 * cross_trace;
  return std::max(0.0, w2);
}

double exponential_kl(double lambda_o, double lambda_l) {
  check_rate(lambda_o, "observation");
  check_rate(lambda_l, "landmark");
  return std::max(0.0, std::log(lambda_o / lambda_l) + lambda_l / lambda_o - 1.0);
}

double exponential_hellinger2(double lambda_o, double lambda_l) {
  check_rate(lambda_o, "observation");
  check_rate(lambda_l, "landmark");
  // sqrt(lo ll) / (lo + ll) written with the ratio r = ll / lo so that extreme rates cannot
  // overflow the product.
  const double r = lambda_l / lambda_o;
  return std::clamp(1.0 - 2.0 * std::sqrt(r) / (1.0 + r), 0.0, 1.0);
}

double categorical_kl(const Eigen::VectorXd& po, const Eigen::VectorXd& pl) {
  if (po.size() != pl.size()) {
    throw std::invalid_argument("categorical KL: observation has " + std::to_string(po.size()) +
                                " colour bins, landmark " + std::to_string(pl.size()));
  }
  check_probs(po, "observation");
  check_probs(pl, "landmark");
  double kl = 0.0;
  for (Eigen::Index j = 0; j < po.size(); ++j) {
    if (po[j] == 0.0) continue;
    if (pl[j] == 0.0) {
      throw std::invalid_argument("categorical KL: landmark colour bin " + std::to_string(j) +
                                  " has probability 0 where the observation's is positive");
    }
    kl += po[j] * std::log(po[j] / pl[j]);
  }
  return std::max(0.0, kl);
}

namespace {

// The parts of the divergence vector that do not depend on the frame: angle and colour.
void add_angle_and_colour(const SignatureView& o, const SignatureView& l, DivergenceVector& d) {
  d.exponential_kl = exponential_kl(o.lambda, l.lambda);
  d.exponential_h2 = exponential_hellinger2(o.lambda, l.lambda);
  if (o.colour_probs.size() > 0 || l.colour_probs.size() > 0) {
    d.categorical_kl = categorical_kl(o.colour_probs, l.colour_probs);
  }
}

}  // namespace

DivergenceVector divergences(const SignatureView& o, const SignatureView& l, double floor) {
  DivergenceVector d;
  d.gaussian_kl = gaussian_kl(o.mean, o.covariance, l.mean, l.covariance, floor);
  d.gaussian_w2 = std::sqrt(gaussian_w2_squared(o.mean, o.covariance, l.mean, l.covariance, floor));
  add_angle_and_colour(o, l, d);
  return d;
}

DivergenceVector signature_divergences(const SignatureView& o, const SignatureView& l,
                                       bool same_height, double floor) {
  check_mean(o.mean, "observation");
  check_mean(l.mean, "landmark");
  // Eigen's self-adjoint solver returns the eigenvalues in increasing order.
  const Eigen::Vector3d eo = floored(o.covariance, floor, "observation").e;
  const Eigen::Vector3d el = floored(l.covariance, floor, "landmark").e;
  DivergenceVector d;
  const double kl =
      0.5 * ((eo.array() / el.array()).sum() - 3.0 + (el.array() / eo.array()).log().sum());
  d.gaussian_kl = std::max(0.0, kl);
  double w2 = (eo.cwiseSqrt() - el.cwiseSqrt()).squaredNorm();
  if (same_height) w2 += std::pow(o.mean.z() - l.mean.z(), 2);
  d.gaussian_w2 = std::sqrt(w2);
  add_angle_and_colour(o, l, d);
  return d;
}

}  // namespace signature_slam
