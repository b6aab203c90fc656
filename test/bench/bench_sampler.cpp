// One SmcSampler::step at the default configuration on a frame the size and structure of the milk
// scene's observations at the default 3 cm leaf. Until the features module is merged, the frame is
// synthetic: 2,400 points in 15 object-sized clusters (2-6 cm spread), V = 10 colour bins with
// colour_k = 10, exponential angles. Reports time per frame and point x cluster x particle x sweep
// predictive evaluations per second.
#include <benchmark/benchmark.h>

#include <random>

#include "signature_slam/sampler.hpp"

namespace signature_slam {
namespace {

Observations make_observations(int n_points, int n_clusters, int bins, Rng& rng) {
  Observations obs;
  obs.positions.resize(n_points, 3);
  obs.angles.resize(n_points);
  obs.colour_counts = ColourCounts::Zero(n_points, bins);
  obs.colour_k = 10;
  std::uniform_real_distribution<double> place(-0.6, 0.6);
  std::uniform_real_distribution<double> spread(0.02, 0.06);
  std::uniform_int_distribution<int> main_bin(0, bins - 1);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Eigen::Vector3d> centre(static_cast<std::size_t>(n_clusters));
  std::vector<double> sd(centre.size());
  std::vector<std::discrete_distribution<int>> colour(centre.size());
  std::vector<double> rate(centre.size());
  for (std::size_t k = 0; k < centre.size(); ++k) {
    centre[k] = Eigen::Vector3d(place(rng), 0.5 * place(rng), 1.2 + place(rng));
    sd[k] = spread(rng);
    std::vector<double> p(static_cast<std::size_t>(bins), 0.02);
    p[static_cast<std::size_t>(main_bin(rng))] = 0.7;
    p[static_cast<std::size_t>(main_bin(rng))] += 0.2;
    colour[k] = std::discrete_distribution<int>(p.begin(), p.end());
    rate[k] = 1.0 + 3.0 * spread(rng) / 0.06;
  }
  std::uniform_int_distribution<std::size_t> which(0, centre.size() - 1);
  for (int i = 0; i < n_points; ++i) {
    const std::size_t k = which(rng);
    for (int d = 0; d < 3; ++d) obs.positions(i, d) = centre[k][d] + sd[k] * normal(rng);
    obs.angles[i] = std::exponential_distribution<double>(rate[k])(rng);
    for (int j = 0; j < obs.colour_k; ++j) ++obs.colour_counts(i, colour[k](rng));
  }
  return obs;
}

// A sequence of frames of one static scene: the sampler keeps its particles between frames, as in
// the node. threads = argument.
void BM_SamplerStep(benchmark::State& state) {
  Rng data_rng(1);
  const Observations obs = make_observations(2400, 15, 10, data_rng);
  SamplerConfig cfg;
  cfg.threads = static_cast<int>(state.range(0));
  SmcSampler sampler(cfg);
  Rng rng(2);
  double evaluations = 0.0;
  double clusters = 0.0;
  for (auto _ : state) {
    const FrameResult r = sampler.step(obs, rng);
    evaluations += static_cast<double>(r.diag.evaluations);
    clusters += static_cast<double>(r.clusters.size());
    benchmark::DoNotOptimize(r.clusters.data());
  }
  const auto frames = static_cast<double>(state.iterations());
  state.counters["evals_per_s"] = benchmark::Counter(evaluations, benchmark::Counter::kIsRate);
  state.counters["evals_per_frame"] = evaluations / frames;
  state.counters["clusters"] = clusters / frames;
  state.counters["points"] = static_cast<double>(obs.size());
}
BENCHMARK(BM_SamplerStep)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The first frame of a fresh sampler (no clusters yet; the colour lgamma tables are built).
void BM_SamplerFirstFrame(benchmark::State& state) {
  Rng data_rng(1);
  const Observations obs = make_observations(2400, 15, 10, data_rng);
  Rng rng(3);
  for (auto _ : state) {
    SmcSampler sampler{SamplerConfig{}};
    benchmark::DoNotOptimize(sampler.step(obs, rng).clusters.data());
  }
}
BENCHMARK(BM_SamplerFirstFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace signature_slam

BENCHMARK_MAIN();
