// Wall-clock milliseconds (steady clock), for per-stage timings.
#pragma once

#include <chrono>

namespace signature_slam {

class Stopwatch {
 public:
  /// Milliseconds since construction or the last lap().
  double ms() const { return elapsed(Clock::now()); }
  /// ms(), then restarts: successive laps time successive stages.
  double lap() {
    const Clock::time_point now = Clock::now();
    const double out = elapsed(now);
    start_ = now;
    return out;
  }

 private:
  using Clock = std::chrono::steady_clock;
  double elapsed(Clock::time_point now) const {
    return std::chrono::duration<double, std::milli>(now - start_).count();
  }
  Clock::time_point start_ = Clock::now();
};

}  // namespace signature_slam
