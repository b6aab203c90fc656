// Speed targets of the feature stage on the thesis's own scene (milk_cartoon_all_small_clorox.pcd,
// 640x480):
//  1. the plain PCL chain: removeNaN -> VoxelGrid -> NormalEstimationOMP(2.5 leaf) ->
//     FPFHEstimationOMP(5 leaf) -> 10-NN colour lookup;
//  2. FeatureExtractor at the same leaf and radii (no crop, no optional filters);
//  3. FeatureExtractor at its defaults.
// Target: (2) at least 3x faster than (1) in the same run at 3 cm; (3) at most 25 ms per frame.
#include <benchmark/benchmark.h>

#include "common/test_data.hpp"
#include "eval/pcl_reference.hpp"
#include "signature_slam/features/features.hpp"
#include "signature_slam/io/pcd_io.hpp"

namespace {

using signature_slam::FeaturesConfig;

const signature_slam::RawCloud& scene() {
  static const signature_slam::RawCloud cloud = signature_slam::load_pcd(
      signature_slam::test::data_file("pcl/milk_cartoon_all_small_clorox.pcd"));
  return cloud;
}

constexpr int kThreads = 2;

double leaf_of(const benchmark::State& state) {
  return static_cast<double>(state.range(0)) / 100.0;
}

void BM_PclChain(benchmark::State& state) {
  const double leaf = leaf_of(state);
  std::size_t points = 0;
  for (auto _ : state) {
    points =
        signature_slam::pcl_reference::chain(scene(), leaf, 2.5 * leaf, 5.0 * leaf, 10, kThreads);
    benchmark::DoNotOptimize(points);
  }
  state.counters["points"] = static_cast<double>(points);
}

void run_extractor(benchmark::State& state, const FeaturesConfig& config) {
  const signature_slam::FeatureExtractor extractor(config);
  signature_slam::FeatureResult result;
  for (auto _ : state) {
    result = extractor.extract(scene(), Eigen::Isometry3d::Identity());
    benchmark::DoNotOptimize(result.obs.angles.data());
  }
  state.counters["points"] = static_cast<double>(result.counts.output_points);
  state.counters["fpfh_ms"] = result.ms.fpfh;
  state.counters["voxel_ms"] = result.ms.voxel;
}

void BM_ExtractorSameAsPcl(benchmark::State& state) {
  FeaturesConfig config;
  config.min_depth = 0.0;
  config.max_depth = 1.0e6;
  config.leaf = leaf_of(state);
  config.normal_radius = 2.5 * config.leaf;
  config.fpfh_radius = 5.0 * config.leaf;
  config.threads = kThreads;
  run_extractor(state, config);
}

void BM_ExtractorDefaults(benchmark::State& state) {
  run_extractor(state, FeaturesConfig{});
}

}  // namespace

BENCHMARK(BM_PclChain)->Arg(3)->Arg(5)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ExtractorSameAsPcl)->Arg(3)->Arg(5)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ExtractorDefaults)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
