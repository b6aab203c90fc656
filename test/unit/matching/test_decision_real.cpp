// The decision layer on real frames: the three still kinect_sequence frames (camera unmoved) are
// clustered by the real feature stage and sampler; the clusters of frames 2 and 3 should match
// the landmarks made from frame 1, each at most one voxel from the landmark it matched (the
// voxel's diagonal, sqrt(3) x leaf: the farthest two points of one voxel can be apart).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "common/test_data.hpp"
#include "signature_slam/features/features.hpp"
#include "signature_slam/io/pcd_io.hpp"
#include "signature_slam/matching/decision.hpp"
#include "signature_slam/sampler/sampler.hpp"

namespace signature_slam {
namespace {

const char* const kFrames[3] = {"kinect_sequence/frame_20121214T142255.814212.pcd",
                                "kinect_sequence/frame_20121214T142256.068683.pcd",
                                "kinect_sequence/frame_20121214T142256.332395.pcd"};

TEST(DecisionReal, StillFramesMatchTheFirstFramesLandmarks) {
  const FeaturesConfig features_config;
  const FeatureExtractor extractor(features_config);
  SmcSampler sampler{SamplerConfig()};
  MapStore map;
  DecisionLayer decision(DecisionConfig(), map);
  Rng rng(11);
  std::size_t matched = 0, compared = 0;
  for (int f = 0; f < 3; ++f) {
    const RawCloud cloud = load_pcd(test::data_file(kFrames[f]));
    const FeatureResult features = extractor.extract(cloud, Eigen::Isometry3d::Identity());
    std::vector<ClusterSummary> clusters;
    for (ClusterSummary& c : sampler.step(features.obs, rng).clusters)
      if (c.n_points >= 30) clusters.push_back(std::move(c));  // the pipeline's default minimum
    std::map<std::uint64_t, Eigen::Vector3d> before;
    for (const Landmark& lm : map.all()) before[lm.id] = lm.mean.cast<double>();
    const auto decisions = decision.process(clusters, static_cast<StampNs>(f) * 250'000'000);
    ASSERT_EQ(decisions.size(), clusters.size());
    for (std::size_t i = 0; i < decisions.size() && f > 0; ++i) {
      ++compared;
      if (decisions[i].is_new) continue;
      ++matched;
      const double distance = (clusters[i].mu - before.at(decisions[i].landmark_id)).norm();
      EXPECT_LE(distance, std::sqrt(3.0) * features_config.leaf)
          << "cluster " << i << " of frame " << f + 1;
    }
    if (f == 0) {
      EXPECT_GT(map.size(), 3u);
    }
  }
  ASSERT_GT(compared, 0u);
  std::printf("%zu of %zu clusters of frames 2 and 3 matched\n", matched, compared);
  EXPECT_GE(static_cast<double>(matched) / static_cast<double>(compared), 0.8);
}

}  // namespace
}  // namespace signature_slam
