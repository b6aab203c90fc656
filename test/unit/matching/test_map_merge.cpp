// Merging two sessions' maps: a map merged with itself is unchanged; another session's view of
// the same landmarks (moved into this frame) is pooled, its new landmarks are added; a later
// version of the same landmark replaces the older; other colour bins are refused.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "signature_slam/matching/map_merge.hpp"

namespace signature_slam {
namespace {

constexpr int kBins = 9;

Landmark object(const Eigen::Vector3d& mean, int colour, StampNs first_seen,
                std::uint32_t observations = 3) {
  Landmark lm;
  lm.mean = mean.cast<float>();
  lm.covariance = Eigen::Vector3f(0.01f, 0.006f, 0.004f).asDiagonal();
  lm.colour_probs = Eigen::VectorXf::Constant(kBins, 0.02f);
  lm.colour_probs[colour] += 1.0f - 0.02f * kBins;
  lm.lambda = 2.0f;
  lm.weight = 100.0f;
  lm.first_seen = first_seen;
  lm.last_seen = first_seen + 10;
  lm.observations = observations;
  return lm;
}

MapStore room() {
  MapStore map;
  map.add(object({1, 1, 0.2}, 0, 100));
  map.add(object({3, 1, 0.3}, 1, 200));
  map.add(object({2, 4, 0.2}, 2, 300));
  return map;
}

TEST(MapMerge, AMapMergedWithItselfIsUnchanged) {
  MapStore map = room();
  const std::vector<Landmark> before = map.all();
  const MapMergeResult r = merge_maps(map, before, DecisionConfig{});
  EXPECT_EQ(r.unchanged, 3u);
  EXPECT_EQ(r.added + r.merged + r.replaced, 0u);
  const std::vector<Landmark> after = map.all();
  ASSERT_EQ(after.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(after[i].mean, before[i].mean);
    EXPECT_EQ(after[i].weight, before[i].weight);
    EXPECT_EQ(after[i].observations, before[i].observations);
  }
  EXPECT_EQ(map.next_id(), 4u);
}

TEST(MapMerge, AnotherSessionIsPooledAndItsNewLandmarksAdded) {
  // Session B saw two of A's objects (2 cm off) and one A never saw, in its own frame T_B_A.
  MapStore a = room();
  const Eigen::Isometry3d T_A_B =
      Eigen::Translation3d(0.5, -2.0, 0.0) * Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitZ());
  std::vector<Landmark> b = {object({1.02, 1, 0.2}, 0, 5000, 2), object({3, 1.02, 0.3}, 1, 5000, 4),
                             object({5, 5, 0.4}, 5, 5000, 1)};
  const MapMergeResult r =
      merge_maps(a, transformed(transformed(b, T_A_B.inverse()), T_A_B), DecisionConfig{});
  EXPECT_EQ(r.merged, 2u);
  EXPECT_EQ(r.added, 1u);
  ASSERT_EQ(a.size(), 4u);
  const Landmark first = a.get(1);
  EXPECT_NEAR(first.mean.x(), 1.01f, 1e-5f);  // equal weights: the midpoint
  EXPECT_EQ(first.weight, 200.0f);
  EXPECT_EQ(first.observations, 5u);
  EXPECT_EQ(first.first_seen, 100);
  EXPECT_EQ(first.last_seen, 5010);
  const Landmark added = a.get(4);
  EXPECT_EQ(added.first_seen, 5000);
  EXPECT_EQ(added.observations, 1u);
  EXPECT_NEAR(added.mean.x(), 5.0f, 1e-5f);
}

TEST(MapMerge, ALaterVersionOfTheSameLandmarkReplacesTheOlder) {
  // B continued A (loaded it, then mapped on): its landmark 2 was seen again (same first_seen,
  // more observations) and moved by the filter; it is taken over, not pooled with itself.
  MapStore a = room();
  std::vector<Landmark> b = a.all();
  b[1].mean.x() += 0.05f;
  b[1].observations = 9;
  const MapMergeResult r = merge_maps(a, b, DecisionConfig{});
  EXPECT_EQ(r.replaced, 1u);
  EXPECT_EQ(r.unchanged, 2u);
  EXPECT_EQ(a.get(2).observations, 9u);
  EXPECT_EQ(a.get(2).weight, 100.0f);
  EXPECT_NEAR(a.get(2).mean.x(), 3.05f, 1e-6f);
}

TEST(MapMerge, OtherColourBinsAreRefusedAndTheMapKept) {
  MapStore a = room();
  Landmark odd = object({1, 1, 0.2}, 0, 100);
  odd.colour_probs = Eigen::VectorXf::Constant(12, 1.0f / 12);
  EXPECT_THROW(merge_maps(a, {object({6, 6, 0.2}, 3, 9), odd}, DecisionConfig{}),
               std::invalid_argument);
  EXPECT_EQ(a.size(), 3u);
}

}  // namespace
}  // namespace signature_slam
