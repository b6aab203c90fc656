// The whole per-frame pipeline (Pipeline::process: EKF prediction, features, sampling, decision,
// EKF correction) beside pcl::VoxelGrid (leaf 3 cm, colours averaged) on the same frames in the
// same run: the simulated 640x480 room sequences of scripts/benchmark.py (room_loop, two_rooms)
// and 30 frames of the milk scene. Targets, as ratios to VoxelGrid's median over the frames:
//   frame_ratio      whole-frame median                        <= 1.0
//   frame_p95_ratio  whole-frame 95th percentile               <= 2.0
//   voxel_ratio      median of the voxel stage (crop + grid)   <= 0.25
//   sampling_spread  sampler's p95 / its own median            <= 3.0
// One iteration runs a whole sequence in order (the pipeline keeps state across frames); the
// figures are the counters, milliseconds of wall time. The frames are simulated between the
// timed calls; the peer and the pipeline alternate which of them runs first on a frame.
// SIGNATURE_SLAM_BENCH_FRAMES=N limits each sequence to its first N frames (a quick look).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <numeric>
#include <string>
#include <vector>

#include "common/test_data.hpp"
#include "eval/pcl_reference.hpp"
#include "signature_slam/common/stopwatch.hpp"
#include "signature_slam/io/pcd_io.hpp"
#include "signature_slam/pipeline/pipeline.hpp"
#include "signature_slam/pipeline/run_statistics.hpp"
#include "signature_slam/sim/simulator.hpp"

namespace signature_slam {
namespace {

constexpr double kLeaf = 0.03;  // m, the peer's leaf (the features' default)

// Wall-clock milliseconds per frame of each figure.
struct Timings {
  std::vector<double> peer, frame, voxel, planes, features, sampling;

  void add(double peer_ms, const FrameReport& r) {
    peer.push_back(peer_ms);
    frame.push_back(r.ms.total);
    voxel.push_back(r.features.ms.voxel);
    planes.push_back(r.features.ms.planes);
    features.push_back(r.ms.features);
    sampling.push_back(r.ms.sampling);
  }

  void report(benchmark::State& state) const {
    const double peer_median = quantile(peer, 0.5);
    const double sampling_median = quantile(sampling, 0.5);
    auto& c = state.counters;
    c["frames"] = static_cast<double>(frame.size());
    c["voxelgrid_ms"] = peer_median;
    c["frame_ms"] = quantile(frame, 0.5);
    c["frame_p95_ms"] = quantile(frame, 0.95);
    c["frame_ratio"] = quantile(frame, 0.5) / peer_median;
    c["frame_p95_ratio"] = quantile(frame, 0.95) / peer_median;
    c["voxel_ms"] = quantile(voxel, 0.5);
    c["voxel_ratio"] = quantile(voxel, 0.5) / peer_median;
    c["planes_ms"] = quantile(planes, 0.5);
    c["planes_p95_ms"] = quantile(planes, 0.95);
    c["features_ms"] = quantile(features, 0.5);
    c["sampling_ms"] = sampling_median;
    c["sampling_spread"] = sampling_median > 0.0 ? quantile(sampling, 0.95) / sampling_median : 0.0;
  }
};

// One frame: the peer and the pipeline on the same cloud, in an order that alternates.
void time_frame(Pipeline& pipeline, const RawCloud& cloud, const Eigen::Isometry3d& T_odom_base,
                bool peer_first, Timings& timings) {
  const pcl_reference::VoxelGridPeer peer(cloud);  // the conversion is not timed
  const auto run_peer = [&] {
    const Stopwatch watch;
    benchmark::DoNotOptimize(peer.filter(kLeaf));
    return watch.ms();
  };
  double peer_ms = peer_first ? run_peer() : 0.0;
  const FrameReport report = pipeline.process(cloud, T_odom_base);
  if (!peer_first) peer_ms = run_peer();
  timings.add(peer_ms, report);
}

std::size_t frame_limit() {
  const char* env = std::getenv("SIGNATURE_SLAM_BENCH_FRAMES");
  return env != nullptr && *env != '\0' ? std::stoul(env) : 0;
}

// scripts/benchmark.py's sequences: config/simulator.yaml's rooms (the struct's defaults) with
// its layout, laps, frames per lap and seed.
struct Sequence {
  const char* layout;
  int laps;
  int frames_per_lap;
  std::uint64_t seed;
};
constexpr Sequence kRoomLoop{"one_room", 3, 100, 11};
constexpr Sequence kTwoRooms{"two_rooms", 2, 200, 12};

void BM_PipelineRooms(benchmark::State& state, const Sequence& spec) {
  SimulatorConfig sim;
  sim.layout = spec.layout;
  sim.laps = spec.laps;
  sim.frames_per_lap = spec.frames_per_lap;
  const std::size_t limit = frame_limit();
  for (auto _ : state) {
    Rng rng(spec.seed);
    Simulator simulator(sim, rng);
    Pipeline pipeline(PipelineConfig{}, simulator.T_base_camera());
    Timings timings;
    SimulatedFrame frame;
    while ((limit == 0 || timings.frame.size() < limit) && simulator.next(frame)) {
      time_frame(pipeline, frame.cloud, frame.T_odom_base, frame.index % 2 == 1, timings);
    }
    state.SetIterationTime(std::accumulate(timings.frame.begin(), timings.frame.end(), 0.0) /
                           1000.0);
    timings.report(state);
  }
}
BENCHMARK_CAPTURE(BM_PipelineRooms, room_loop, kRoomLoop)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PipelineRooms, two_rooms, kTwoRooms)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

// The milk scene as 30 frames of a still camera (identity odometry, 0.1 s apart).
void BM_PipelineMilk(benchmark::State& state) {
  const RawCloud scene = load_pcd(test::data_file("pcl/milk_cartoon_all_small_clorox.pcd"));
  constexpr int kFrames = 30;
  for (auto _ : state) {
    Pipeline pipeline(PipelineConfig{}, Eigen::Isometry3d::Identity());
    Timings timings;
    RawCloud cloud = scene;
    for (int f = 0; f < kFrames; ++f) {
      cloud.stamp_ns = static_cast<StampNs>(f) * 100'000'000;
      time_frame(pipeline, cloud, Eigen::Isometry3d::Identity(), f % 2 == 1, timings);
    }
    state.SetIterationTime(std::accumulate(timings.frame.begin(), timings.frame.end(), 0.0) /
                           1000.0);
    timings.report(state);
  }
}
BENCHMARK(BM_PipelineMilk)->Iterations(1)->UseManualTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace signature_slam

BENCHMARK_MAIN();
