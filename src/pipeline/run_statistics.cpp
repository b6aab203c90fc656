#include "signature_slam/pipeline/run_statistics.hpp"

#include <algorithm>
#include <cmath>

namespace signature_slam {
namespace {

template <class Field>
double mean_of(const std::vector<FrameStats>& frames, Field field) {
  if (frames.empty()) return 0.0;
  double sum = 0.0;
  for (const FrameStats& f : frames) sum += static_cast<double>(field(f));
  return sum / static_cast<double>(frames.size());
}

}  // namespace

FrameStats frame_stats(const FrameReport& report, std::size_t landmarks, std::size_t raw_bytes) {
  FrameStats s;
  s.stamp_ns = report.stamp_ns;
  s.input_points = report.features.counts.input_points;
  s.output_points = report.features.counts.output_points;
  s.clusters = report.clusters.size();
  s.mapped = report.mapped.size();
  for (const ClusterDecision& d : report.decisions) {
    if (d.is_new) {
      ++(d.landmark_id != 0 ? s.new_landmarks : s.unmatched);
    } else {
      ++(d.absorbed ? s.absorbed : s.matched);
    }
  }
  for (const MeasurementOutcome& o : report.outcomes)
    if (o.status == MeasurementStatus::kGated) ++s.gated;
  s.landmarks = landmarks;
  s.raw_bytes = raw_bytes;
  s.localized = report.localized;
  s.relocalized = report.searched && report.relocalization.found;
  s.lost = report.lost;
  if (report.searched) s.search = report.relocalization.message;
  s.ms = {{"features", report.ms.features},
          {"sampling", report.ms.sampling},
          {"decision", report.ms.decision},
          {"ekf", report.ms.ekf},
          {"total", report.ms.total}};
  return s;
}

double RunStatistics::mean_input_points() const {
  return mean_of(frames_, [](const FrameStats& f) { return f.input_points; });
}

double RunStatistics::mean_output_points() const {
  return mean_of(frames_, [](const FrameStats& f) { return f.output_points; });
}

double RunStatistics::mean_clusters() const {
  return mean_of(frames_, [](const FrameStats& f) { return f.clusters; });
}

std::size_t RunStatistics::raw_bytes() const {
  std::size_t sum = 0;
  for (const FrameStats& f : frames_) sum += f.raw_bytes;
  return sum;
}

std::map<std::string, Percentiles> RunStatistics::stage_ms() const {
  std::map<std::string, std::vector<double>> samples;
  for (const FrameStats& f : frames_)
    for (const auto& [stage, ms] : f.ms) samples[stage].push_back(ms);
  std::map<std::string, Percentiles> out;
  for (auto& [stage, values] : samples)
    out[stage] = {quantile(values, 0.5), quantile(values, 0.95)};
  return out;
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double position = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  const double t = position - static_cast<double>(below);
  return values[below] * (1.0 - t) + values[above] * t;
}

}  // namespace signature_slam
