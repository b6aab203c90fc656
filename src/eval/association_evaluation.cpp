#include "signature_slam/eval/association_evaluation.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "signature_slam/eval/scene_evaluation.hpp"

namespace signature_slam {
namespace {

// The majority object of each mapped cluster, over the raw points of its observation rows.
std::vector<std::uint32_t> cluster_objects(const RawCloud& cloud, const FrameReport& report) {
  const std::vector<std::int32_t>& point_of_raw = report.features.point_of_raw;
  if (cloud.labels.size() != cloud.size() || point_of_raw.size() != cloud.size()) {
    throw std::invalid_argument(
        "association scoring needs a labelled cloud and the report of that cloud");
  }
  std::vector<int> cluster_of_row(report.features.obs.size(), -1);
  for (std::size_t k = 0; k < report.mapped.size(); ++k) {
    for (const std::uint32_t row : report.clusters[report.mapped[k]].point_indices) {
      cluster_of_row[row] = static_cast<int>(k);
    }
  }
  std::vector<std::map<std::uint32_t, std::size_t>> votes(report.mapped.size());
  for (std::size_t p = 0; p < cloud.size(); ++p) {
    if (point_of_raw[p] < 0) continue;
    const int k = cluster_of_row[static_cast<std::size_t>(point_of_raw[p])];
    if (k >= 0) ++votes[static_cast<std::size_t>(k)][cloud.labels[p]];
  }
  std::vector<std::uint32_t> objects(votes.size(), 0);
  for (std::size_t k = 0; k < votes.size(); ++k) {
    std::size_t best = 0;
    for (const auto& [label, count] : votes[k]) {
      if (count > best) {
        best = count;
        objects[k] = label;
      }
    }
  }
  return objects;
}

}  // namespace

double AssociationScores::precision() const {
  return revisit_matches == 0
             ? 1.0
             : static_cast<double>(correct_matches) / static_cast<double>(revisit_matches);
}

double AssociationScores::duplicate_share() const {
  return revisits == 0 ? 0.0
                       : static_cast<double>(duplicate_revisits) / static_cast<double>(revisits);
}

AssociationScorer::AssociationScorer(double visit_gap_s, std::size_t seen_rows)
    : visit_gap_s_(visit_gap_s), seen_rows_(seen_rows) {
  if (!std::isfinite(visit_gap_s) || visit_gap_s <= 0.0) {
    throw std::invalid_argument("association scoring: visit_gap_s must be finite and > 0");
  }
  if (seen_rows == 0) throw std::invalid_argument("association scoring: seen_rows must be >= 1");
}

void AssociationScorer::add(const RawCloud& cloud, const FrameReport& report) {
  const std::vector<std::uint32_t> objects = cluster_objects(cloud, report);
  std::map<std::int64_t, std::size_t> rows_of_object;
  for (const std::int64_t object :
       object_of_rows(cloud, report.features, [](std::uint32_t label) { return label; })) {
    ++rows_of_object[object];
  }
  for (const auto& [object, rows] : rows_of_object) {
    if (object != 0 && rows >= seen_rows_) seen_.insert(static_cast<std::uint32_t>(object));
  }
  scores_.objects_seen = seen_.size();
  const double stamp_s = static_cast<double>(report.stamp_ns) * 1e-9;
  for (std::size_t k = 0; k < objects.size(); ++k) {
    if (objects[k] != 0) score(objects[k], report.decisions[k], stamp_s);
  }
  ++frame_;
}

void AssociationScorer::score(std::uint32_t object, const ClusterDecision& decision,
                              double stamp_s) {
  auto [it, first] = visits_.try_emplace(object);
  Visit& visit = it->second;
  if (first || stamp_s - visit.last_seen_s >= visit_gap_s_) {
    visit = {frame_, stamp_s, mapped_.count(object) > 0, false};
    if (visit.revisit) ++scores_.revisits;
  }
  visit.last_seen_s = stamp_s;
  if (decision.is_new && decision.landmark_id == 0) return;  // unmatched in localisation mode
  if (decision.is_new) {
    origins_[decision.landmark_id] = {object, frame_};
    if (mapped_[object]++ == 0) ++scores_.objects;
    ++scores_.object_landmarks;
    if (visit.revisit && !visit.duplicated) {
      visit.duplicated = true;
      ++scores_.duplicate_revisits;
    }
    return;
  }
  const auto origin = origins_.find(decision.landmark_id);
  if (!visit.revisit || origin == origins_.end() ||
      origin->second.created_frame >= visit.start_frame) {
    return;
  }
  ++scores_.revisit_matches;
  if (origin->second.object == object) ++scores_.correct_matches;
}

}  // namespace signature_slam
