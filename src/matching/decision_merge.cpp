// Landmarks made from clusters and the decayed merge of a matched landmark (decision.hpp step 4).
#include <algorithm>
#include <stdexcept>

#include "signature_slam/matching/decision.hpp"

namespace signature_slam {

Landmark landmark_from_cluster(const ClusterSummary& cluster, StampNs stamp) {
  Landmark lm;
  lm.mean = cluster.mu.cast<float>();
  lm.covariance = (0.5 * (cluster.sigma + cluster.sigma.transpose())).cast<float>();
  lm.colour_probs = cluster.colour_probs.cast<float>();
  lm.lambda = static_cast<float>(cluster.lambda);
  lm.weight = static_cast<float>(cluster.n_points);
  lm.first_seen = stamp;
  lm.last_seen = stamp;
  lm.observations = 1;
  return lm;
}

Landmark merge_observation(const Landmark& landmark, const ClusterSummary& cluster, StampNs stamp,
                           double merge_decay) {
  const double w_l = merge_decay * landmark.weight;
  const double w_o = static_cast<double>(cluster.n_points);
  const double total = w_l + w_o;
  const double a = w_l / total;
  const double b = w_o / total;

  const Eigen::Vector3d m_l = landmark.mean.cast<double>();
  const Eigen::Vector3d mean = a * m_l + b * cluster.mu;
  const Eigen::Vector3d e_l = m_l - mean;
  const Eigen::Vector3d e_o = cluster.mu - mean;
  const Eigen::Matrix3d s_o = 0.5 * (cluster.sigma + cluster.sigma.transpose());
  const Eigen::Matrix3d cov = a * (landmark.covariance.cast<double>() + e_l * e_l.transpose()) +
                              b * (s_o + e_o * e_o.transpose());

  Landmark out = landmark;
  out.mean = mean.cast<float>();
  out.covariance = (0.5 * (cov + cov.transpose())).cast<float>();
  if (cluster.colour_probs.size() > 0) {
    const Eigen::VectorXd p = a * landmark.colour_probs.cast<double>() + b * cluster.colour_probs;
    out.colour_probs = (p / p.sum()).cast<float>();
  }
  const double mean_angle = a / static_cast<double>(landmark.lambda) + b / cluster.lambda;
  out.lambda = static_cast<float>(1.0 / mean_angle);
  out.weight = static_cast<float>(total);
  out.observations = landmark.observations + 1;
  out.last_seen = std::max(landmark.last_seen, stamp);
  return out;
}

}  // namespace signature_slam
