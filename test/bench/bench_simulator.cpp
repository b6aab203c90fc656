// Speed of the simulated Kinect (target: a 640x480 frame well under 50 ms): one full
// Simulator::next (odometry, ray casting, noise) per iteration, for both layouts and two sizes.
#include <benchmark/benchmark.h>

#include "signature_slam/sim/simulator.hpp"

namespace {

void next_frame(benchmark::State& state, const char* layout) {
  signature_slam::SimulatorConfig cfg;
  cfg.layout = layout;
  cfg.width = static_cast<int>(state.range(0));
  cfg.height = cfg.width * 3 / 4;
  cfg.laps = 1000;
  signature_slam::Rng rng(1);
  signature_slam::Simulator sim(cfg, rng);
  signature_slam::SimulatedFrame frame;
  std::size_t valid = 0;
  for (auto _ : state) {
    sim.next(frame);
    benchmark::DoNotOptimize(frame.cloud.xyz.data());
    for (std::size_t i = 0; i < frame.cloud.size(); ++i) valid += frame.cloud.labels[i] != 0;
  }
  state.counters["object_points_per_frame"] =
      benchmark::Counter(static_cast<double>(valid), benchmark::Counter::kAvgIterations);
}

void BM_SimulatorOneRoom(benchmark::State& state) {
  next_frame(state, "one_room");
}
void BM_SimulatorTwoRooms(benchmark::State& state) {
  next_frame(state, "two_rooms");
}

BENCHMARK(BM_SimulatorOneRoom)->Arg(160)->Arg(640)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimulatorTwoRooms)->Arg(160)->Arg(640)->Unit(benchmark::kMillisecond);

void BM_SimulatorConstruct(benchmark::State& state) {
  signature_slam::SimulatorConfig cfg;
  cfg.layout = "two_rooms";
  signature_slam::Rng rng(1);
  for (auto _ : state) {
    signature_slam::Simulator sim(cfg, rng);
    benchmark::DoNotOptimize(sim.scene().objects().data());
  }
}
BENCHMARK(BM_SimulatorConstruct)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
