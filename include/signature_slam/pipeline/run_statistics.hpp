// Per-frame figures of a run, summarised as process_bag reports them (means, and the median and
// 95th percentile of each stage's milliseconds).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "signature_slam/pipeline/pipeline.hpp"

namespace signature_slam {

struct Percentiles {
  double median = 0.0;  // ms
  double p95 = 0.0;     // ms
};

/// One frame's row of the per-frame statistics.
struct FrameStats {
  StampNs stamp_ns = 0;              // ns
  std::size_t input_points = 0;      // points of the raw cloud
  std::size_t output_points = 0;     // observations after the feature stage
  std::size_t clusters = 0;          // clusters of the frame
  std::size_t mapped = 0;            // clusters sent to the decision layer
  std::size_t new_landmarks = 0;     // decisions that made a landmark
  std::size_t unmatched = 0;         // decisions without a match in localisation mode
  std::size_t matched = 0;           // decisions that matched a stored landmark
  std::size_t absorbed = 0;          // decisions absorbed by a landmark another cluster matched
  std::size_t gated = 0;             // matches the EKF's gate rejected
  std::size_t landmarks = 0;         // landmarks in the map after the frame
  std::size_t raw_bytes = 0;         // bytes of the cloud message
  bool localized = true;             // the frame's pose in the map is known
  bool relocalized = false;          // a relocalisation search found the robot in this frame
  bool lost = false;                 // tracking was lost in this frame
  std::string search;                // the relocalisation search's account; "" when none ran
  std::map<std::string, double> ms;  // ms per stage and "total"
};

FrameStats frame_stats(const FrameReport& report, std::size_t landmarks, std::size_t raw_bytes);

class RunStatistics {
 public:
  void add(FrameStats stats) { frames_.push_back(std::move(stats)); }
  const std::vector<FrameStats>& frames() const { return frames_; }

  double mean_input_points() const;
  double mean_output_points() const;
  double mean_clusters() const;
  std::size_t raw_bytes() const;
  /// Median and p95 per stage name (the keys of FrameStats::ms).
  std::map<std::string, Percentiles> stage_ms() const;

 private:
  std::vector<FrameStats> frames_;
};

/// The q-quantile (0..1) of `values` by linear interpolation between order statistics; 0 for
/// an empty vector.
double quantile(std::vector<double> values, double q);

}  // namespace signature_slam
