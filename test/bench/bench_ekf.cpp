// EKF-SLAM cost: one prediction, one measurement update and one frame (prediction + 10 updates)
// against the number of landmarks in the state. Target: <= 2 ms per measurement at 500
// landmarks. BM_EkfUpdate also copies a matrix of the joint covariance's size after each update
// (outside the timed part): update_per_copy, the update's time over that copy's, is the update's
// distance from the memory limit of one pass over the covariance (target <= 1.1). The invariant
// error makes the prediction O(n^2) too: its rotation noise reaches every landmark.
#include <benchmark/benchmark.h>

#include <random>

#include "signature_slam/common/stopwatch.hpp"
#include "signature_slam/ekf/ekf.hpp"
#include "signature_slam/ekf/ekf_models.hpp"

namespace signature_slam {
namespace {

LandmarkMeasurement measurement_of(const EkfSlam& ekf, std::uint64_t id) {
  LandmarkMeasurement m;
  m.landmark_id = id;
  m.position = ekf::observe(ekf.T_map_base(), ekf.landmark_position(id));
  m.covariance = Eigen::Matrix3d::Identity() * 0.03 * 0.03;
  m.n_points = 40;
  m.frame = MeasurementFrame::kBase;
  return m;
}

// A filter with `n` landmarks and a dense joint covariance: the robot moves between additions.
EkfSlam filled_filter(int n) {
  EkfConfig cfg;
  cfg.max_active_landmarks = n;
  EkfSlam ekf(cfg);
  Rng rng(42);
  std::uniform_real_distribution<double> coord(-3.0, 3.0);
  for (int i = 0; i < n; ++i) {
    ekf.predict(ekf::planar_pose(0.01, 0.0, 0.002), i);
    LandmarkMeasurement m;
    m.landmark_id = static_cast<std::uint64_t>(i);
    m.position = Eigen::Vector3d(coord(rng), coord(rng), 0.5 + 0.1 * coord(rng));
    m.covariance = Eigen::Matrix3d::Identity() * 0.03 * 0.03;
    m.n_points = 40;
    m.frame = MeasurementFrame::kBase;
    ekf.add_landmarks(i, {m});
  }
  return ekf;
}

void BM_EkfUpdate(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  EkfSlam ekf = filled_filter(n);
  const Eigen::Index dim = static_cast<Eigen::Index>(ekf.state_dimension());
  const Eigen::MatrixXd source = Eigen::MatrixXd::Random(dim, dim);
  Eigen::MatrixXd copy(dim, dim);
  double update_ms = 0.0, copy_ms = 0.0;
  std::uint64_t id = 0;
  for (auto _ : state) {
    const Stopwatch update;
    const EkfFrameResult r = ekf.update(n, {measurement_of(ekf, id)});
    benchmark::DoNotOptimize(r.outcomes.data());
    update_ms += update.ms();
    id = (id + 7) % static_cast<std::uint64_t>(n);
    state.PauseTiming();
    const Stopwatch copying;
    copy = source;
    benchmark::DoNotOptimize(copy.data());
    copy_ms += copying.ms();
    state.ResumeTiming();
  }
  state.counters["state_dim"] = static_cast<double>(dim);
  state.counters["copy_ms"] = copy_ms / static_cast<double>(state.iterations());
  state.counters["update_per_copy"] = update_ms / copy_ms;
}
BENCHMARK(BM_EkfUpdate)->Arg(100)->Arg(500)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_EkfPredict(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  EkfSlam ekf = filled_filter(n);
  StampNs stamp = n;
  for (auto _ : state) ekf.predict(ekf::planar_pose(0.01, 0.0, 0.002), ++stamp);
  state.counters["state_dim"] = static_cast<double>(ekf.state_dimension());
}
BENCHMARK(BM_EkfPredict)->Arg(100)->Arg(500)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_EkfFrame(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  EkfSlam ekf = filled_filter(n);
  StampNs stamp = n;
  std::uint64_t id = 0;
  for (auto _ : state) {
    ekf.predict(ekf::planar_pose(0.01, 0.0, 0.0), ++stamp);
    std::vector<LandmarkMeasurement> frame;
    for (int k = 0; k < 10; ++k) {
      frame.push_back(measurement_of(ekf, id));
      id = (id + 7) % static_cast<std::uint64_t>(n);
    }
    const EkfFrameResult r = ekf.update(stamp, frame);
    benchmark::DoNotOptimize(r.outcomes.data());
  }
  state.counters["measurements"] = 10;
}
BENCHMARK(BM_EkfFrame)->Arg(500)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace signature_slam

BENCHMARK_MAIN();
