#include "signature_slam/eval/scene_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>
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

// The voxel of a point exactly as the feature stage (and pcl::VoxelGrid) computes it, in float:
// floor(p * (1 / leaf)). A double division puts about 0.5 % of a Kinect frame's points (whole
// quantised depth levels on a cell boundary) in another voxel than the one the pipeline used.
std::int64_t voxel_key(const float* p, double leaf) {
  const float inv_leaf = 1.0f / static_cast<float>(leaf);
  const auto cell = [inv_leaf](float v) {
    return static_cast<std::int64_t>(std::floor(v * inv_leaf)) + (1 << 20);
  };
  return (cell(p[0]) << 42) | (cell(p[1]) << 21) | cell(p[2]);
}

}  // namespace

std::vector<std::int64_t> cluster_of_rows(const FeatureResult& features,
                                          const std::vector<ClusterSummary>& clusters) {
  std::vector<std::int64_t> out(features.obs.size(), kDropped);
  for (const ClusterSummary& cluster : clusters)
    for (const std::uint32_t row : cluster.point_indices)
      out.at(row) = static_cast<std::int64_t>(cluster.id);
  return out;
}

std::int64_t mosd_object_label(std::uint32_t label) {
  if (label == 0) return -1;
  if (label < 10) return 0;
  return static_cast<std::int64_t>(label / 10);
}

SceneScores evaluate_scene(const RawCloud& cloud, const FeatureResult& features,
                           const std::vector<ClusterSummary>& clusters, double leaf,
                           const std::function<std::int64_t(std::uint32_t)>& object_of,
                           const std::function<bool(std::int64_t)>& keep) {
  if (features.point_of_raw.size() != cloud.size()) {
    throw std::invalid_argument("evaluate_scene: features do not belong to this cloud");
  }
  const std::vector<std::int64_t> cluster_of_row = cluster_of_rows(features, clusters);
  std::vector<std::int64_t> label_of_point(cloud.size(), kDropped);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::int32_t row = features.point_of_raw[i];
    if (row >= 0) label_of_point[i] = cluster_of_row[static_cast<std::size_t>(row)];
  }
  return evaluate_point_labels(cloud, label_of_point, leaf, object_of, keep);
}

SceneScores evaluate_point_labels(const RawCloud& cloud,
                                  const std::vector<std::int64_t>& label_of_point, double leaf,
                                  const std::function<std::int64_t(std::uint32_t)>& object_of,
                                  const std::function<bool(std::int64_t)>& keep) {
  if (cloud.labels.size() != cloud.size()) {
    throw std::invalid_argument("evaluate_scene: the cloud has no label per point");
  }
  if (label_of_point.size() != cloud.size()) {
    throw std::invalid_argument("evaluate_scene: one predicted label per point is needed");
  }
  if (!(leaf > 0.0)) throw std::invalid_argument("evaluate_scene: leaf must be > 0");
  std::unordered_map<std::int64_t, VoxelVotes> voxels;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const float* p = &cloud.xyz[3 * i];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) continue;
    VoxelVotes& votes = voxels[voxel_key(p, leaf)];
    votes.truth[object_of(cloud.labels[i])]++;
    votes.predicted[label_of_point[i]]++;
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

std::vector<std::int64_t> object_of_rows(
    const RawCloud& cloud, const FeatureResult& features,
    const std::function<std::int64_t(std::uint32_t)>& object_of) {
  if (cloud.labels.size() != cloud.size() || features.point_of_raw.size() != cloud.size()) {
    throw std::invalid_argument("object_of_rows: the cloud needs labels and its own features");
  }
  std::vector<std::map<std::int64_t, int>> votes(features.obs.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::int32_t row = features.point_of_raw[i];
    if (row >= 0) votes[static_cast<std::size_t>(row)][object_of(cloud.labels[i])]++;
  }
  std::vector<std::int64_t> out(votes.size());
  for (std::size_t row = 0; row < votes.size(); ++row) out[row] = majority(votes[row]);
  return out;
}

std::vector<std::int64_t> without_straddling(const std::vector<std::int64_t>& cluster_of_row,
                                             const std::vector<std::int64_t>& object_of_row,
                                             const std::function<bool(std::int64_t)>& keep) {
  if (cluster_of_row.size() != object_of_row.size()) {
    throw std::invalid_argument("without_straddling: one object per row is needed");
  }
  std::map<std::int64_t, std::map<std::int64_t, int>> objects_of_cluster;
  for (std::size_t row = 0; row < cluster_of_row.size(); ++row) {
    if (keep(object_of_row[row])) objects_of_cluster[cluster_of_row[row]][object_of_row[row]]++;
  }
  std::map<std::int64_t, std::int64_t> majority_of;           // cluster -> its majority object
  std::map<std::int64_t, std::pair<int, std::int64_t>> home;  // object -> (size, largest cluster)
  for (const auto& [cluster, objects] : objects_of_cluster) {
    const std::int64_t object = majority(objects);
    majority_of[cluster] = object;
    int size = 0;
    for (const auto& entry : objects) size += entry.second;
    auto [it, fresh] = home.try_emplace(object, size, cluster);
    if (!fresh && size > it->second.first) it->second = {size, cluster};
  }
  std::int64_t next = 0;
  for (const std::int64_t cluster : cluster_of_row) next = std::max(next, cluster + 1);
  std::vector<std::int64_t> out = cluster_of_row;
  for (std::size_t row = 0; row < out.size(); ++row) {
    const std::int64_t object = object_of_row[row];
    if (!keep(object) || majority_of.at(out[row]) == object) continue;
    auto [it, fresh] = home.try_emplace(object, 0, next);
    if (fresh) ++next;
    out[row] = it->second.second;
  }
  return out;
}

ColourCounts colour_signatures_within_groups(const Observations& obs,
                                             const std::vector<std::uint8_t>& rgb,
                                             const std::vector<std::int64_t>& group_of_row) {
  const std::size_t n = obs.size();
  if (!obs.has_colour() || obs.colour_k < 1) {
    throw std::invalid_argument("colour_signatures_within_groups: the frame has no colour");
  }
  if (rgb.size() != 3 * n || group_of_row.size() != n) {
    throw std::invalid_argument("colour_signatures_within_groups: 3 bytes and a group per row");
  }
  const auto k = std::min(static_cast<std::size_t>(obs.colour_k), n);
  ColourCounts out = ColourCounts::Zero(static_cast<Eigen::Index>(n), kColourBins);
  std::vector<std::tuple<bool, double, std::size_t>> order(n);  // (other group, distance^2, row)
  for (std::size_t p = 0; p < n; ++p) {
    const auto s = obs.positions.row(static_cast<Eigen::Index>(p));
    for (std::size_t q = 0; q < n; ++q) {
      order[q] = {group_of_row[q] != group_of_row[p],
                  (obs.positions.row(static_cast<Eigen::Index>(q)) - s).squaredNorm(), q};
    }
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(k), order.end());
    for (std::size_t j = 0; j < k; ++j) {
      const std::size_t q = std::get<2>(order[j]);
      ++out(static_cast<Eigen::Index>(p), colour_bin(rgb[3 * q], rgb[3 * q + 1], rgb[3 * q + 2]));
    }
  }
  return out;
}

}  // namespace signature_slam
