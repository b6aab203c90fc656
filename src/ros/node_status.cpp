#include "ros/node_status.hpp"

#include <algorithm>

namespace signature_slam::ros_glue {
namespace {

using Clock = NodeStatus::Clock;

double seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

void keep_window(std::deque<Clock::time_point>& events, Clock::time_point now) {
  while (!events.empty() && seconds(now - events.front()) > NodeStatus::kRateWindowS)
    events.pop_front();
}

}  // namespace

NodeStatus::NodeStatus(std::vector<std::string> topics, std::size_t window, Clock::time_point start)
    : window_(window), start_(start) {
  for (const std::string& topic : topics) last_message_[topic] = start;
}

void NodeStatus::message(const std::string& topic, Clock::time_point now) {
  const std::lock_guard<std::mutex> lock(mutex_);
  last_message_[topic] = now;
}

void NodeStatus::received(bool replaced, Clock::time_point now) {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++counts_.received;
  if (replaced) ++counts_.dropped;
  inputs_.push_back(now);
  keep_window(inputs_, now);
}

void NodeStatus::processed(const FrameStats& stats, Clock::time_point now) {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++counts_.processed;
  counts_.landmarks = stats.landmarks;
  outputs_.push_back(now);
  keep_window(outputs_, now);
  latest_.push_back(stats);
  if (latest_.size() > window_) latest_.pop_front();
}

void NodeStatus::skipped() {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++counts_.skipped;
}

void NodeStatus::tf_failure() {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++counts_.tf_failures;
}

void NodeStatus::error() {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++counts_.errors;
}

void NodeStatus::reset_frames() {
  const std::lock_guard<std::mutex> lock(mutex_);
  latest_.clear();
  counts_.landmarks = 0;
}

std::vector<std::pair<std::string, double>> NodeStatus::silent(double timeout_s,
                                                               Clock::time_point now) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::pair<std::string, double>> out;
  for (const auto& [topic, last] : last_message_) {
    const double quiet = seconds(now - last);
    if (quiet >= timeout_s) out.emplace_back(topic, quiet);
  }
  return out;
}

double NodeStatus::rate(const std::deque<Clock::time_point>& events, Clock::time_point now) const {
  std::size_t n = 0;
  for (const Clock::time_point t : events) n += seconds(now - t) <= kRateWindowS ? 1 : 0;
  const double span = std::min(kRateWindowS, seconds(now - start_));
  return span > 0.0 ? static_cast<double>(n) / span : 0.0;
}

NodeStatus::Snapshot NodeStatus::snapshot(Clock::time_point now) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  Snapshot out = counts_;
  out.input_hz = rate(inputs_, now);
  out.processing_hz = rate(outputs_, now);
  std::map<std::string, std::vector<double>> times;
  for (const FrameStats& frame : latest_)
    for (const auto& [stage, ms] : frame.ms) times[stage].push_back(ms);
  for (auto& [stage, values] : times) out.stage_median_ms[stage] = quantile(values, 0.5);
  return out;
}

}  // namespace signature_slam::ros_glue
