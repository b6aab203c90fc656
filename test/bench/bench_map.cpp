// Map store and decision layer figures: file bytes per landmark at 1,000 and 10,000
// landmarks (V = 10 colour bins), the decision of one frame of 20 clusters against 1,000 and
// 10,000 stored landmarks, and save / load times.
//
// Maps keep a constant landmark density: 1,000 landmarks over 20 m x 20 m (x 2 m height), so a
// larger map is a larger area, as in a growing lifelong map; the decision cost should then not
// depend on the number of landmarks.
#include <benchmark/benchmark.h>
#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <random>
#include <string>

#include "common/random_landmarks.hpp"
#include "signature_slam/matching/decision.hpp"
#include "signature_slam/matching/map_store.hpp"

namespace {

using namespace signature_slam;
namespace fs = std::filesystem;

constexpr int kBins = 10;

MapStore make_map(int n) {
  Rng rng(static_cast<Rng::result_type>(n));
  const double side = 20.0 * std::sqrt(n / 1000.0);
  MapStore map;
  for (int i = 0; i < n; ++i) map.add(test::random_landmark(rng, kBins, side));
  return map;
}

std::string temp_dir() {
  static const std::string dir = [] {
    std::string templ = (fs::temp_directory_path() / "bench_map.XXXXXX").string();
    if (::mkdtemp(templ.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    return templ;
  }();
  return dir;
}

// Clusters re-observing 20 stored landmarks: 1 cm off, same shape, colour and lambda.
std::vector<ClusterSummary> frame_for(const MapStore& map) {
  std::vector<ClusterSummary> clusters;
  const std::vector<Landmark> all = map.all();
  for (std::size_t k = 0; k < 20; ++k) {
    const Landmark& lm = all[k * all.size() / 20];
    ClusterSummary c;
    c.n_points = 150;
    c.mu = lm.mean.cast<double>() + Eigen::Vector3d(0.01, 0.0, 0.0);
    c.sigma = lm.covariance.cast<double>();
    c.colour_probs = lm.colour_probs.cast<double>();
    c.colour_probs /= c.colour_probs.sum();
    c.lambda = lm.lambda;
    clusters.push_back(c);
  }
  return clusters;
}

void BM_Decision(benchmark::State& state) {
  MapStore map = make_map(static_cast<int>(state.range(0)));
  DecisionLayer layer(DecisionConfig{}, map);
  const std::vector<ClusterSummary> clusters = frame_for(map);
  StampNs stamp = 0;
  std::size_t matched = 0, candidates = 0, frames = 0;
  for (auto _ : state) {
    const auto result = layer.process(clusters, ++stamp);
    for (const ClusterDecision& d : result) {
      matched += d.is_new ? 0 : 1;
      candidates += d.candidates;
    }
    ++frames;
  }
  state.counters["matched_per_frame"] = static_cast<double>(matched) / static_cast<double>(frames);
  state.counters["candidates_per_cluster"] =
      static_cast<double>(candidates) / static_cast<double>(20 * frames);
  state.counters["landmarks"] = static_cast<double>(map.size());
}
BENCHMARK(BM_Decision)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);

// A frame of 20 clusters that match nothing (each a new landmark, an R*Tree insert): the worst
// case of a frame. The map grows by 20 landmarks per iteration.
void BM_DecisionAllNew(benchmark::State& state) {
  MapStore map = make_map(static_cast<int>(state.range(0)));
  DecisionLayer layer(DecisionConfig{}, map);
  std::vector<ClusterSummary> clusters = frame_for(map);
  StampNs stamp = 0;
  for (auto _ : state) {
    ++stamp;
    for (std::size_t k = 0; k < clusters.size(); ++k) {
      clusters[k].mu =
          Eigen::Vector3d(0.5 * static_cast<double>(k), 0.5 * static_cast<double>(stamp), 50.0);
    }
    benchmark::DoNotOptimize(layer.process(clusters, stamp));
  }
}
BENCHMARK(BM_DecisionAllNew)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);

void BM_Save(benchmark::State& state) {
  const MapStore map = make_map(static_cast<int>(state.range(0)));
  const std::string file = temp_dir() + "/save_" + std::to_string(state.range(0)) + ".db";
  for (auto _ : state) map.save(file);
  const auto bytes = static_cast<double>(fs::file_size(file));
  state.counters["file_bytes"] = bytes;
  state.counters["bytes_per_landmark"] = bytes / static_cast<double>(map.size());
}
BENCHMARK(BM_Save)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

void BM_Load(benchmark::State& state) {
  const std::string file = temp_dir() + "/load_" + std::to_string(state.range(0)) + ".db";
  make_map(static_cast<int>(state.range(0))).save(file);
  std::size_t landmarks = 0;
  for (auto _ : state) {
    const MapStore map = MapStore::load(file);
    landmarks = map.size();
    benchmark::DoNotOptimize(landmarks);
  }
  state.counters["landmarks"] = static_cast<double>(landmarks);
}
BENCHMARK(BM_Load)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  fs::remove_all(temp_dir());
  return 0;
}
