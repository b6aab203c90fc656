// One cluster of the environment-signature mixture (docs/model.md section 2): the conjugate prior
// G0 = NIW x Dir x Gamma, incremental sufficient statistics, the posterior, the three log
// posterior predictives (Student-t, Dirichlet-multinomial, Lomax), and posterior draws of theta
// and of auxiliary points. The sampler's cached predictive is private to it.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "signature_slam/common/config.hpp"
#include "signature_slam/common/types.hpp"

namespace signature_slam {

/// Hyper-parameters of G0 (docs/model.md section 2), d = 3. The defaults are for Kinect clouds in
/// metres at a 3 cm voxel: objects are about 5-30 cm across, scenes about 1-3 m deep, colour
/// signatures of ~10 counts over ~10 bins, angle signatures about 0..2. Their keys are in the
/// sampler's section.
struct ClusterPrior {
  // m, mu0: prior mean of cluster centres, the map-frame origin; with kappa0 this small it only
  // centres the (very broad) new-cluster predictive.
  Eigen::Vector3d mu0 = Eigen::Vector3d::Zero();
  // points, kappa0: strength of mu0; makes the new-cluster position predictive about 0.45 m wide
  // (std ~ sqrt(Psi0 / ((nu0 - 2) kappa0))), spread over a table-top scene.
  double kappa0 = 0.002;
  // points, nu0 > d + 1: pseudo-points that hold a cluster near the prior shape until it has
  // about as many points of its own.
  double nu0 = 50.0;
  // m^2, Psi0: NIW scale; prior mean of Sigma Psi0 / (nu0 - 4) = (2 cm)^2 I, an object part at a
  // 3 cm voxel.
  Eigen::Matrix3d psi0 = Eigen::Matrix3d::Identity() * 0.0184;
  // counts, q0: symmetric Dirichlet prior count per colour bin; how flat a cluster's colour
  // distribution is held (docs/model.md section 9.3).
  double q0 = 4.0;
  double a0 = 2.0;  // dimensionless, a0: shape of the Gamma prior of lambda
  double b0 = 1.0;  // angle units, b0: rate of that prior; prior mean lambda = 2 (mean angle 0.5)

  template <class V>
  void visit(V&& v) {
    v("prior_mean", mu0, renamed_from("mu0"));
    v("prior_mean_strength", kappa0, positive(), renamed_from("kappa0"));
    v("prior_cov_dof", nu0, greater_than(4.0), renamed_from("nu0"));  // > d + 1
    v("prior_cov_scale", psi0, positive_definite(), renamed_from("Psi0"));
    v("prior_colour_counts", q0, positive(), renamed_from("q0"));
    v("prior_angle_shape", a0, positive(), renamed_from("a0"));
    v("prior_angle_rate", b0, positive(), renamed_from("b0"));
  }
};

/// One point's colour signature as its non-zero bins (bin, count).
struct SparseColour {
  const std::int32_t* bins = nullptr;
  const std::int32_t* counts = nullptr;
  int nonzero = 0;
};

/// Incremental sufficient statistics of a cluster (docs/model.md section 2): running mean and
/// scatter (Welford), integer colour-bin counts, angle sum. add/remove are O(d^2 + nonzero bins).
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
  /// Undoes `remove` of `block`: restores `before` and adds the block's colour counts back.
  void restore(const Moments& before, const ClusterStats& block);
  /// Adds every point of `block` (statistics of as many colour bins): the pooled moments,
  /// n = n_a + n_b, mean by weight, S = S_a + S_b + (n_a n_b / n) (mean_a - mean_b)(..)^T.
  void add(const ClusterStats& block);
  /// Removes the points of `block`, added before (the inverse of add); throws std::logic_error
  /// when the cluster holds fewer points than the block.
  void remove(const ClusterStats& block);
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

/// The NIW x Dir x Gamma posterior given statistics (docs/model.md section 2).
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
/// The full posterior predictive of one point (docs/model.md section 2); `c` empty = no colour
/// term. Reference implementation (lgamma per call); the sampler uses PredictiveCache.
double log_predictive(const ClusterPosterior& post, const Eigen::Vector3d& s,
                      const Eigen::VectorXi& c, double a);

/// log of the marginal likelihood of a cluster's points, integral prod_i F(x_i | theta) G0(dtheta)
/// in closed form (NIW, Dirichlet-multinomial and Gamma-exponential evidences), without the
/// multinomial coefficients k_c! / prod c_j! (the same for every partition; docs/model.md section
/// 2). It equals the chain rule of the posterior predictives over the points in any order; 0 for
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
/// Adds `m` points z ~ F(. | theta) to `out` (docs/model.md section 3, T1); each colour signature
/// has `colour_k` counts (0 = no colour drawn).
void add_auxiliary_points(const Theta& theta, int m, int colour_k, Rng& rng, ClusterStats& out);

}  // namespace signature_slam
