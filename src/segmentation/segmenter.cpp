// Segmenter (segmentation.hpp): cells, their segments, and each row the segment of most of its
// raw points.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "segmentation/cells.hpp"
#include "segmentation/regions.hpp"
#include "signature_slam/common/stopwatch.hpp"
#include "signature_slam/segmentation/segmentation.hpp"

namespace signature_slam {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

// The raw points that went into a row; throws when `features` does not belong to `cloud`.
segmentation::RowPoints row_points(const RawCloud& cloud, const FeatureResult& features) {
  if (features.point_of_raw.size() != cloud.size()) {
    throw std::invalid_argument("Segmenter::segment: the features have " +
                                std::to_string(features.point_of_raw.size()) +
                                " raw points, the cloud " + std::to_string(cloud.size()));
  }
  const auto rows = static_cast<std::int64_t>(features.obs.size());
  segmentation::RowPoints points;
  for (std::size_t i = 0; i < features.point_of_raw.size(); ++i) {
    const std::int32_t row = features.point_of_raw[i];
    if (row < 0) continue;
    if (row >= rows) {
      throw std::invalid_argument("Segmenter::segment: a raw point maps to row " +
                                  std::to_string(row) + " of " + std::to_string(rows));
    }
    points.raw.push_back(static_cast<std::uint32_t>(i));
    points.row.push_back(static_cast<std::uint32_t>(row));
  }
  return points;
}

// Per row, the label most of its points carry (ties: the one met first), numbered 0, 1, .. in
// the order of the rows; a row without points stands alone.
std::vector<std::int32_t> majority_by_row(const segmentation::RowPoints& points,
                                          const std::vector<std::uint32_t>& label, std::size_t rows,
                                          std::size_t cells, std::size_t& count) {
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> tally(rows);
  for (std::size_t k = 0; k < label.size(); ++k) {
    auto& t = tally[points.row[k]];
    const auto it = std::find_if(t.begin(), t.end(),
                                 [&](const auto& entry) { return entry.first == label[k]; });
    if (it == t.end()) {
      t.emplace_back(label[k], 1);
    } else {
      ++it->second;
    }
  }
  std::vector<std::int32_t> number(cells, -1);
  std::vector<std::int32_t> out(rows, 0);
  count = 0;
  for (std::size_t r = 0; r < rows; ++r) {
    if (tally[r].empty()) {
      out[r] = static_cast<std::int32_t>(count++);
      continue;
    }
    const auto best =
        std::max_element(tally[r].begin(), tally[r].end(),
                         [](const auto& a, const auto& b) { return a.second < b.second; });
    std::int32_t& n = number[best->first];
    if (n < 0) n = static_cast<std::int32_t>(count++);
    out[r] = n;
  }
  return out;
}

}  // namespace

Segmenter::Segmenter(Validated<SegmentationConfig> config, double leaf)
    : config_(std::move(config)), leaf_(leaf) {
  require(leaf > 0.0 && std::isfinite(leaf), "features/leaf", "must be > 0 and finite");
}

SegmentationStats Segmenter::segment(const RawCloud& cloud, FeatureResult& features) const {
  const Stopwatch watch;
  SegmentationStats stats;
  const segmentation::RowPoints points = row_points(cloud, features);
  Observations& obs = features.obs;
  obs.segment.clear();
  const std::size_t rows = obs.size();
  if (config_->enabled && rows > 0) {
    // A tilt error of tolerance / (3 sqrt 2) per normal keeps the angle between two normals
    // within the tolerance at three standard deviations.
    const double max_tilt = config_->concavity_tolerance * kDegToRad / (3.0 * std::sqrt(2.0));
    const segmentation::Cells cells = segmentation::build_cells(
        cloud, points, rows, leaf_, config_->subdivision, config_->depth_noise, max_tilt);
    segmentation::RegionStats regions;
    const std::vector<std::uint32_t> label =
        segmentation::segment_cells(cloud, points, cells, *config_, regions);
    obs.segment = majority_by_row(points, label, rows, cells.count(), stats.segments);
    stats.cells = cells.count();
    stats.fine_voxels = cells.fine_rows;
    stats.fragment_cells = regions.fragment_cells;
    stats.boundary_pairs = regions.boundary_pairs;
    stats.joined_pairs = regions.joined_pairs;
  }
  stats.ms = watch.ms();
  return stats;
}

}  // namespace signature_slam
