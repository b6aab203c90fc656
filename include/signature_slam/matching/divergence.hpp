// The five closed-form divergences between an observed cluster o and a stored landmark l
// (docs/model.md section 5). Every function checks its arguments and throws
// std::invalid_argument naming the problem; none returns NaN.
#pragma once

#include <Eigen/Core>

namespace signature_slam {

/// Default floor on covariance eigenvalues, m^2: (0.1 mm)^2. A flat or single-point cluster has
/// a singular covariance; flooring its eigenvalues keeps the Gaussian divergences finite while
/// leaving any covariance of a real cluster (eigenvalues >> 1e-8 m^2) untouched.
inline constexpr double kCovarianceFloor = 1e-8;

/// The divergence vector of one (observation, landmark) pair, in the order of docs/model.md
/// section 5.
struct DivergenceVector {
  double gaussian_kl = 0.0;     // nats, KL(N_o || N_l)
  double gaussian_w2 = 0.0;     // m, 2-Wasserstein distance W2(N_o, N_l) (square root of W2^2)
  double exponential_kl = 0.0;  // nats, KL(Exp_o || Exp_l)
  double exponential_h2 = 0.0;  // dimensionless in [0, 1], squared Hellinger H^2(Exp_o, Exp_l)
  double categorical_kl = 0.0;  // nats, KL(Cat_o || Cat_l); 0 when neither has colour
};

/// A point-estimate signature (docs/model.md section 2): what the divergences compare.
struct SignatureView {
  Eigen::Vector3d mean;          // m
  Eigen::Matrix3d covariance;    // m^2, symmetric positive semi-definite
  Eigen::VectorXd colour_probs;  // probabilities (V), empty without colour
  double lambda = 1.0;           // 1/angle unit, > 0
};

/// KL(N(mo, So) || N(ml, Sl)) = 1/2 [tr(Sl^-1 So) + (ml-mo)^T Sl^-1 (ml-mo) - 3 + ln det Sl/det So]
/// after flooring the eigenvalues of both covariances at `floor` (m^2).
double gaussian_kl(const Eigen::Vector3d& mo, const Eigen::Matrix3d& so, const Eigen::Vector3d& ml,
                   const Eigen::Matrix3d& sl, double floor = kCovarianceFloor);

/// W2^2(N_o, N_l) = |mo-ml|^2 + tr(So + Sl - 2 (Sl^1/2 So Sl^1/2)^1/2), m^2, with the same floor.
double gaussian_w2_squared(const Eigen::Vector3d& mo, const Eigen::Matrix3d& so,
                           const Eigen::Vector3d& ml, const Eigen::Matrix3d& sl,
                           double floor = kCovarianceFloor);

/// KL(Exp(lo) || Exp(ll)) = ln(lo/ll) + ll/lo - 1; rates must be finite and > 0.
double exponential_kl(double lambda_o, double lambda_l);

/// H^2(Exp(lo), Exp(ll)) = 1 - 2 sqrt(lo ll) / (lo + ll), in [0, 1].
double exponential_hellinger2(double lambda_o, double lambda_l);

/// KL(Cat(po) || Cat(pl)) = sum_j po_j ln(po_j / pl_j). Both must have the same length, finite
/// non-negative entries summing to 1 (within 1e-4: float storage); a term with po_j = 0 is 0; a
/// landmark probability of 0 where po_j > 0 (infinite divergence) is refused.
double categorical_kl(const Eigen::VectorXd& po, const Eigen::VectorXd& pl);

/// All five at once for observation `o` against landmark `l`. Colour: both empty gives 0, one
/// empty or different lengths throws.
DivergenceVector divergences(const SignatureView& o, const SignatureView& l,
                             double floor = kCovarianceFloor);

/// The divergences of a pair seen in two frames related by an unknown rigid motion (global
/// relocalisation): colour and angle as in `divergences`; the Gaussian KL and W2 of the shapes
/// alone, centred and at their best relative rotation, i.e. the least any rigid motion can give.
/// With eigenvalues o_1 <= o_2 <= o_3 and l_1 <= l_2 <= l_3 (floored) that minimum pairs them in
/// order (von Neumann's trace inequality):
///   KL = 1/2 [ sum o_i / l_i - 3 + sum ln(l_i / o_i) ],   W2^2 = sum (sqrt(o_i) - sqrt(l_i))^2.
/// `same_height` (frames sharing the floor plane: planar poses) adds the squared difference of
/// the means' heights to W2^2.
DivergenceVector signature_divergences(const SignatureView& o, const SignatureView& l,
                                       bool same_height, double floor = kCovarianceFloor);

}  // namespace signature_slam
