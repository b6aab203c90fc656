// What the node counts and measures for its warnings and /diagnostics: messages per input topic,
// frames received, dropped, processed and skipped, transform failures, errors caught, the input
// and processing rates and each stage's median time over the latest frames. Thread-safe; no
// ROS here, so that it is unit-tested.
#pragma once

#include <chrono>
#include <deque>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "signature_slam/pipeline/run_statistics.hpp"

namespace signature_slam::ros_glue {

class NodeStatus {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr double kRateWindowS = 10.0;  // s, the rates count the events of this window

  struct Snapshot {
    std::size_t received = 0;   // frames handed to the worker
    std::size_t dropped = 0;    // frames replaced by a newer one before the worker took them
    std::size_t processed = 0;  // frames the pipeline ran on
    std::size_t skipped = 0;    // frames refused (bad message, missing transform, error)
    std::size_t tf_failures = 0;
    std::size_t errors = 0;  // exceptions caught in callbacks and the worker
    double input_hz = 0.0;
    double processing_hz = 0.0;
    std::size_t landmarks = 0;
    std::map<std::string, double> stage_median_ms;  // over the latest `window` frames
  };

  /// `topics`: the inputs whose silence is watched; `window`: frames of the stage medians.
  NodeStatus(std::vector<std::string> topics, std::size_t window,
             Clock::time_point start = Clock::now());

  void message(const std::string& topic, Clock::time_point now = Clock::now());
  /// A frame for the worker; `replaced` when it replaced one the worker had not taken yet.
  void received(bool replaced, Clock::time_point now = Clock::now());
  void processed(const FrameStats& stats, Clock::time_point now = Clock::now());
  void skipped();
  void tf_failure();
  void error();
  void reset_frames();

  /// The watched topics with no message for at least `timeout_s`, with the seconds since their
  /// last message (or since the start).
  std::vector<std::pair<std::string, double>> silent(double timeout_s,
                                                     Clock::time_point now = Clock::now()) const;
  Snapshot snapshot(Clock::time_point now = Clock::now()) const;

 private:
  double rate(const std::deque<Clock::time_point>& events, Clock::time_point now) const;

  mutable std::mutex mutex_;
  std::size_t window_;
  Clock::time_point start_;
  std::map<std::string, Clock::time_point> last_message_;
  std::deque<Clock::time_point> inputs_, outputs_;
  std::deque<FrameStats> latest_;
  Snapshot counts_;
};

}  // namespace signature_slam::ros_glue
