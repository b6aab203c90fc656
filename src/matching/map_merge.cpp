// The merge of two maps (map_merge.hpp).
#include "signature_slam/matching/map_merge.hpp"

#include <algorithm>
#include <cmath>

namespace signature_slam {
namespace {

// A landmark as the decision layer sees a cluster: its signature and its weight as the count.
ClusterSummary as_cluster(const Landmark& lm) {
  ClusterSummary c;
  c.id = lm.id;
  c.n_points = static_cast<std::size_t>(std::max(1.0f, std::round(lm.weight)));
  c.mu = lm.mean.cast<double>();
  c.sigma = lm.covariance.cast<double>();
  c.colour_probs = lm.colour_probs.cast<double>();
  c.lambda = lm.lambda;
  return c;
}

Landmark pooled(const Landmark& a, const Landmark& b) {
  Landmark out = merge_observation(a, as_cluster(b), b.last_seen, 1.0);
  out.weight = a.weight + b.weight;
  out.first_seen = std::min(a.first_seen, b.first_seen);
  out.last_seen = std::max(a.last_seen, b.last_seen);
  out.observations = a.observations + b.observations;
  return out;
}

}  // namespace

std::vector<Landmark> transformed(const std::vector<Landmark>& landmarks,
                                  const Eigen::Isometry3d& T) {
  std::vector<Landmark> out = landmarks;
  const Eigen::Matrix3d R = T.linear();
  for (Landmark& lm : out) {
    lm.mean = (T * lm.mean.cast<double>()).cast<float>();
    const Eigen::Matrix3d C = R * lm.covariance.cast<double>() * R.transpose();
    lm.covariance = (0.5 * (C + C.transpose())).cast<float>();
  }
  return out;
}

MapMergeResult merge_maps(MapStore& target, const std::vector<Landmark>& other,
                          const DecisionConfig& decision) {
  std::vector<ClusterSummary> clusters;
  for (const Landmark& lm : other) clusters.push_back(as_cluster(lm));
  const std::vector<ClusterDecision> decisions = DecisionLayer(decision, target).match(clusters);
  MapMergeResult result;
  for (std::size_t i = 0; i < other.size(); ++i) {
    const ClusterDecision& d = decisions[i];
    if (d.is_new) {
      target.add(other[i]);
      ++result.added;
      continue;
    }
    const Landmark mine = target.get(d.landmark_id);
    if (mine.first_seen != other[i].first_seen) {
      target.update(pooled(mine, other[i]));
      ++result.merged;
    } else if (other[i].observations > mine.observations) {
      Landmark later = other[i];
      later.id = mine.id;
      target.update(later);
      ++result.replaced;
    } else {
      ++result.unchanged;
    }
  }
  return result;
}

}  // namespace signature_slam
