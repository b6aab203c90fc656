// One stored landmark: an environment signature (docs/model.md section 2 point estimates) with the
// bookkeeping the decision layer and the map store need. Stored in float: 7 significant digits
// are a micrometre at 10 m and far below the spread of any cluster, and halve the map's size.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "signature_slam/common/types.hpp"
#include "signature_slam/matching/divergence.hpp"

namespace signature_slam {

struct Landmark {
  std::uint64_t id = 0;                            // assigned by the map, from 1, never reused
  Eigen::Vector3f mean = Eigen::Vector3f::Zero();  // m, map frame, E[mu]
  Eigen::Matrix3f covariance = Eigen::Matrix3f::Identity();  // m^2, E[Sigma], symmetric PSD
  Eigen::VectorXf colour_probs;  // E[delta] (V, sums to 1), empty if none
  float lambda = 1.0f;           // 1/angle unit, E[lambda] > 0
  float weight = 0.0f;     // points, effective (decayed) number of points merged into the signature
  StampNs first_seen = 0;  // ns, stamp of the frame that created it
  StampNs last_seen = 0;   // ns, stamp of the latest frame that matched it
  std::uint32_t observations = 0;  // frames that created or matched it

  /// The signature in double precision, as the divergences take it.
  SignatureView view() const {
    return {mean.cast<double>(), covariance.cast<double>(), colour_probs.cast<double>(),
            static_cast<double>(lambda)};
  }
};

/// Why `lm` is not a valid landmark, or "" when it is: finite mean; covariance finite, symmetric
/// and positive semi-definite (to 1e-6 relative, float rounding); colour probabilities finite,
/// > 0 (Dirichlet means never are 0, and a 0 would make the categorical KL infinite) and summing
/// to 1 (to 1e-4); lambda and weight finite and > 0; last_seen >= first_seen; observations >= 1.
std::string landmark_problem(const Landmark& lm);

}  // namespace signature_slam
