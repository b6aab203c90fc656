// Realistic random landmarks for the map store's tests and benchmark: Kinect-scale clusters
// (a few centimetres to decimetres across) spread over a room-sized area, colour V bins.
#pragma once

#include <Eigen/Geometry>
#include <random>

#include "signature_slam/common/types.hpp"
#include "signature_slam/matching/landmark.hpp"

namespace signature_slam::test {

inline Landmark random_landmark(Rng& rng, int colour_bins, double extent_m = 20.0) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  Landmark lm;
  lm.mean = Eigen::Vector3d(extent_m * (u(rng) - 0.5), extent_m * (u(rng) - 0.5), 2.0 * u(rng))
                .cast<float>();
  // Covariance R diag(s^2) R^T with standard deviations 2-15 cm along random axes.
  const Eigen::Vector3d sd(0.02 + 0.13 * u(rng), 0.02 + 0.13 * u(rng), 0.02 + 0.13 * u(rng));
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(3.14159 * u(rng), Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized())
          .toRotationMatrix();
  const Eigen::Matrix3d cov = r * sd.cwiseAbs2().asDiagonal() * r.transpose();
  lm.covariance = (0.5 * (cov + cov.transpose())).cast<float>();
  Eigen::VectorXd p(colour_bins);
  for (int j = 0; j < colour_bins; ++j) p[j] = 0.01 + std::exp(2.0 * g(rng));
  lm.colour_probs = (p / p.sum()).cast<float>();
  lm.lambda = static_cast<float>(0.5 + 5.0 * u(rng));
  lm.weight = static_cast<float>(20.0 + 500.0 * u(rng));
  lm.first_seen = static_cast<StampNs>(1.7e18 + 1e12 * u(rng));
  lm.last_seen = lm.first_seen + static_cast<StampNs>(1e11 * u(rng));
  lm.observations = 1 + static_cast<std::uint32_t>(1000.0 * u(rng));
  return lm;
}

}  // namespace signature_slam::test
