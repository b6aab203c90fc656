// One SmcSampler::step at the default configuration on the observations of the thesis's own
// scene (../shared/data/pcl/milk_cartoon_all_small_clorox.pcd) from the feature stage at its
// defaults, and with the table kept (plane removal off: 3,747 points, the size of the thesis's
// 1,800-2,400-point frames). Reports time per frame and point x cluster x particle x sweep
// predictive evaluations per second.
#include <benchmark/benchmark.h>

#include "common/test_data.hpp"
#include "signature_slam/features/features.hpp"
#include "signature_slam/io/pcd_io.hpp"
#include "signature_slam/sampler/sampler.hpp"

namespace signature_slam {
namespace {

Observations extract_milk_scene(bool keep_table) {
  FeaturesConfig config;
  config.plane_removal = !keep_table;
  return FeatureExtractor(config)
      .extract(load_pcd(test::data_file("pcl/milk_cartoon_all_small_clorox.pcd")),
               Eigen::Isometry3d::Identity())
      .obs;
}

const Observations& milk_scene(bool keep_table = false) {
  static const Observations defaults = extract_milk_scene(false);
  static const Observations with_table = extract_milk_scene(true);
  return keep_table ? with_table : defaults;
}

// A sequence of frames of one static scene: the sampler keeps its particles between frames, as in
// the node. Arguments: threads, table kept (0 / 1).
void BM_SamplerStep(benchmark::State& state) {
  const Observations& obs = milk_scene(state.range(1) != 0);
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
BENCHMARK(BM_SamplerStep)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The first frame of a fresh sampler (no clusters yet; the colour lgamma tables are built).
void BM_SamplerFirstFrame(benchmark::State& state) {
  const Observations& obs = milk_scene();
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
