// One cluster of the environment-signature mixture (MODEL.md section 2): the conjugate prior
// G0 = NIW x Dir x Gamma, incremental sufficient statistics, the posterior, the three log
// posterior predictives (Student-t, Dirichlet-multinomial, Lomax), posterior draws of theta and
// of auxiliary points, and a per-cluster cache of the predictive's constants.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "signature_slam/types.hpp"

namespace signature_slam {

/// Hyper-parameters of G0 (MODEL.md section 2). d = 3.
struct ClusterPrior {
  Eigen::Vector3d mu0 = Eigen::Vector3d::Zero();       // m, prior mean of mu
  double kappa0 = 1.0;                                 // points, strength of mu0
  double nu0 = 5.0;                                    // points, > d + 1
  Eigen::Matrix3d psi0 = Eigen::Matrix3d::Identity();  // m^2, NIW scale (positive definite)
  double q0 = 1.0;                                     // counts, symmetric Dirichlet per bin
  double a0 = 1.0;                                     // Gamma shape of lambda
  double b0 = 1.0;                                     // angle units, Gamma rate of lambda
};

/// Throws ConfigError naming "<section>/<field>" when a hyper-parameter is out of range:
/// kappa0, q0, a0, b0 <= 0, nu0 <= d + 1, psi0 not symmetric positive definite, non-finite mu0.
void validate_prior(const ClusterPrior& prior, const std::string& section);

/// One point's colour signature as its non-zero bins (bin, count).
struct SparseColour {
  const std::int32_t* bins = nullptr;
  const std::int32_t* counts = nullptr;
  int nonzero = 0;
};

/// Incremental sufficient statistics of a cluster (MODEL.md section 2): running mean and scatter
/// (Welford), integer colour-bin counts, angle sum. add/remove are O(d^2 + nonzero bins).
class ClusterStats {
 public:
  /// `colour_bins` = V, or 0 when colour is not modelled.
  explicit ClusterStats(int colour_bins = 0);

  void add(const Eigen::Vector3d& s, const SparseColour& c, double a);
  /// Removes a point previously added; throws std::logic_error on an empty cluster.
  void remove(const Eigen::Vector3d& s, const SparseColour& c, double a);
  /// Position and angle moments, saved before `remove` so that re-adding the same point can
  /// restore them exactly instead of recomputing.
  struct Moments {
    int n = 0;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    double angle_sum = 0.0;
  };
  Moments moments() const { return Moments{n_, mean_, scatter_, angle_sum_}; }
  /// Undoes `remove` of the point with colour `c`: restores `before` and adds the colour back.
  void restore(const Moments& before, const SparseColour& c);
  /// Adds the colour counts only (auxiliary points' colour draws).
  void add_colour(int bin, int count);
  /// Resizes the colour counts to V bins, zeroing them (colour dimension changed).
  void reset_colour(int colour_bins);

  int n() const { return n_; }
  const Eigen::Vector3d& mean() const { return mean_; }
  const Eigen::Matrix3d& scatter() const { return scatter_; }
  const std::vector<std::int32_t>& colour() const { return colour_; }
  std::int64_t colour_total() const { return colour_total_; }
  double angle_sum() const { return angle_sum_; }
  /// Position and angle statistics emptied, colour counts kept.
  void clear_position_and_angle();
  /// As the library's SufficientStats (colour_sum empty when V = 0).
  SufficientStats to_sufficient() const;

 private:
  int n_ = 0;
  Eigen::Vector3d mean_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d scatter_ = Eigen::Matrix3d::Zero();
  std::vector<std::int32_t> colour_;
  std::int64_t colour_total_ = 0;
  double angle_sum_ = 0.0;
};

/// The NIW x Dir x Gamma posterior given statistics (MODEL.md section 2).
struct ClusterPosterior {
  double kappa = 0.0;                             // kappa_n
  double nu = 0.0;                                // nu_n
  Eigen::Vector3d mu = Eigen::Vector3d::Zero();   // m, mu_n
  Eigen::Matrix3d psi = Eigen::Matrix3d::Zero();  // m^2, Psi_n
  Eigen::VectorXd q;                              // q_n (empty without colour)
  double a = 0.0;                                 // a_n
  double b = 0.0;                                 // b_n

  Eigen::Matrix3d expected_sigma() const;  // E[Sigma] = Psi_n / (nu_n - d - 1)
  Eigen::VectorXd expected_delta() const;  // E[delta] = q_n / sum q_n
  double expected_lambda() const { return a / b; }
};

ClusterPosterior posterior(const ClusterPrior& prior, const ClusterStats& stats);

/// log t_dof(x | loc, scale) in d = 3.
double log_student_t(const Eigen::Vector3d& x, double dof, const Eigen::Vector3d& loc,
                     const Eigen::Matrix3d& scale);
/// log DirMult(c | q) including the multinomial coefficient k_c! / prod c_j!.
double log_dirichlet_multinomial(const Eigen::VectorXi& c, const Eigen::VectorXd& q);
/// log Lomax(a | shape, rate) = log(shape rate^shape / (rate + a)^(shape + 1)), a >= 0.
double log_lomax(double a, double shape, double rate);
/// The full posterior predictive of one point (MODEL.md section 2); `c` empty = no colour term.
/// Reference implementation (lgamma per call); the sampler uses PredictiveCache.
double log_predictive(const ClusterPosterior& post, const Eigen::Vector3d& s,
                      const Eigen::VectorXi& c, double a);

/// log of the marginal likelihood of a cluster's points, integral prod_i F(x_i | theta) G0(dtheta)
/// in closed form (NIW, Dirichlet-multinomial and Gamma-exponential evidences), without the
/// multinomial coefficients k_c! / prod c_j! (the same for every partition; MODEL.md section 2).
/// It equals the chain rule of the posterior predictives over the points in any order; 0 for
/// empty statistics. `colour` false leaves the colour term out (a frame without colour).
double log_marginal(const ClusterPrior& prior, const ClusterStats& stats, bool colour);

/// One draw of a cluster's parameters.
struct Theta {
  Eigen::Vector3d mu = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sigma = Eigen::Matrix3d::Identity();
  Eigen::VectorXd delta;  // empty without colour
  double lambda = 1.0;
};

/// theta ~ NIW(mu_n, kappa_n, nu_n, Psi_n) x Dir(q_n) x Gamma(a_n, b_n).
Theta draw_theta(const ClusterPosterior& post, Rng& rng);
/// Adds `m` points z ~ F(. | theta) to `out` (MODEL.md section 3, T1); each colour signature has
/// `colour_k` counts (0 = no colour drawn).
void add_auxiliary_points(const Theta& theta, int m, int colour_k, Rng& rng, ClusterStats& out);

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
};

/// Constants of one cluster's log predictive, recomputed only when its statistics change
/// (MODEL.md section 2, "Cost"): t location, inverse Cholesky factor and normaliser, the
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

// Inline: it is evaluated O(L S N K) times per frame (MODEL.md section 2, "Cost").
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
