// Wall-clock milliseconds since construction (steady clock), for per-stage timings.
#pragma once

#include <chrono>

namespace signature_slam {

class Stopwatch {
 public:
  double ms() const {
    return std::chrono::duration<double, std::milli>(Clock::now() - start_).count();
  }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_ = Clock::now();
};

}  // namespace signature_slam
