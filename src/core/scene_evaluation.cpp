#include "signature_slam/scene_evaluation.hpp"

#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <unordered_map>

namespace signature_slam {
namespace {

constexpr std::int64_t kDropped = -1;

struct VoxelVotes {
  std::map<std::int64_t, int> truth;
  std::map<std::int64_t, int> predicted;
};

std::int64_t majority(const std::map<std::int64_t, int>& votes) {
  std::int64_t best = 0;
  int count = -1;
  for (const auto& [label, n] : votes) {
    if (n > count) {
      best = label;
      count = n;
    }
  }
  return best;
}

std::int64_t voxel_key(const float* p, double leaf) {
  const auto cell = [leaf](float v) {
    return static_cast<std::int64_t>(std::floor(static_cast<double>(v) / leaf)) + (1 << 20);
  };
  return (cell(p[0]) << 42) | (cell(p[1]) << 21) | cell(p[2]);
}

// Cluster of each observation row (kDropped for rows in no cluster).
std::vector<std::int64_t> cluster_of_rows(const FeatureResult& features,
                                          const std::vector<ClusterSummary>& clusters) {
  std::vector<std::int64_t> out(features.obs.size(), kDropped);
  for (const ClusterSummary& cluster : clusters)
    for (const std::uint32_t row : cluster.point_indices)
      out.at(row) = static_cast<std::int64_t>(cluster.id);
  return out;
}

}  // namespace

std::int64_t mosd_object_label(std::uint32_t label) {
  if (label == 0) return -1;
  if (label < 10) return 0;
  return static_cast<std::int64_t>(label / 10);
}

SceneScores evaluate_scene(const RawCloud& cloud, const FeatureResult& features,
                           const std::vector<ClusterSummary>& clusters, double leaf,
                           const std::function<std::int64_t(std::uint32_t)>& object_of,
                           const std::function<bool(std::int64_t)>& keep) {
  if (cloud.labels.size() != cloud.size()) {
    throw std::invalid_argument("evaluate_scene: the cloud has no label per point");
  }
  if (features.point_of_raw.size() != cloud.size()) {
    throw std::invalid_argument("evaluate_scene: features do not belong to this cloud");
  }
  if (!(leaf > 0.0)) throw std::invalid_argument("evaluate_scene: leaf must be > 0");
  const std::vector<std::int64_t> cluster_of_row = cluster_of_rows(features, clusters);
  std::unordered_map<std::int64_t, VoxelVotes> voxels;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const float* p = &cloud.xyz[3 * i];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) continue;
    VoxelVotes& votes = voxels[voxel_key(p, leaf)];
    votes.truth[object_of(cloud.labels[i])]++;
    const std::int32_t row = features.point_of_raw[i];
    votes.predicted[row < 0 ? kDropped : cluster_of_row[static_cast<std::size_t>(row)]]++;
  }
  std::vector<std::int64_t> truth;
  std::vector<std::int64_t> predicted;
  for (const auto& [key, votes] : voxels) {
    const std::int64_t object = majority(votes.truth);
    if (!keep(object)) continue;
    truth.push_back(object);
    predicted.push_back(majority(votes.predicted));
  }
  SceneScores out;
  out.voxels = truth.size();
  if (truth.empty()) return out;
  out.scores = clustering_scores(truth, predicted);
  out.objects = std::set<std::int64_t>(truth.begin(), truth.end()).size();
  out.clusters = std::set<std::int64_t>(predicted.begin(), predicted.end()).size();
  return out;
}

}  // namespace signature_slam
