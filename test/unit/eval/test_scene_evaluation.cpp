// scene_evaluation.hpp: the voxel scores of a hand-built scene, and the per-row diagnostics:
// objects of rows, the partition without straddling rows (expected partitions worked out by hand in
// the comments), and colour signatures within groups (against the features stage on a real mOSD
// scene, and by hand).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "common/test_data.hpp"
#include "signature_slam/eval/scene_evaluation.hpp"
#include "signature_slam/features/features.hpp"
#include "signature_slam/io/pcd_io.hpp"

namespace signature_slam {
namespace {

bool is_object(std::int64_t object) {
  return object >= 2;
}

// Raw points in unit voxels (leaf 1 m), each voxel x = 0..5 holding the points listed:
//   x=0: 3 x label 21, row 0 (cluster 5)          -> object 2, cluster 5
//   x=1: 2 x label 21 and 1 x 31, row 1 (cluster 5) -> object 2 (majority), cluster 5
//   x=2: 3 x label 31, row 2 (cluster 6)          -> object 3, cluster 6
//   x=3: 2 x label 31, dropped                    -> object 3, the dropped cluster
//   x=4: 2 x label 5 (table), row 3 (cluster 6)   -> not an object, not evaluated
//   plus one NaN point, skipped.
// So truth (2, 2, 3, 3) against clusters (5, 5, 6, dropped): every cluster pure (homogeneity 1),
// object 3 split in two (completeness < 1).
TEST(SceneEvaluation, ScoresTheMajoritiesOfTheVoxels) {
  RawCloud cloud;
  FeatureResult features;
  const auto add = [&](float x, std::uint32_t label, std::int32_t row) {
    cloud.xyz.insert(cloud.xyz.end(), {x, 0.5f, 0.5f});
    cloud.labels.push_back(label);
    features.point_of_raw.push_back(row);
  };
  for (int i = 0; i < 3; ++i) add(0.5f, 21, 0);
  for (int i = 0; i < 2; ++i) add(1.5f, 21, 1);
  add(1.5f, 31, 1);
  for (int i = 0; i < 3; ++i) add(2.5f, 31, 2);
  for (int i = 0; i < 2; ++i) add(3.5f, 31, -1);
  for (int i = 0; i < 2; ++i) add(4.5f, 5, 3);
  add(std::nanf(""), 21, -1);
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  features.obs.positions = Positions::Zero(4, 3);
  std::vector<ClusterSummary> clusters(2);
  clusters[0].id = 5;
  clusters[0].point_indices = {0, 1};
  clusters[1].id = 6;
  clusters[1].point_indices = {2, 3};
  const SceneScores s =
      evaluate_scene(cloud, features, clusters, 1.0, mosd_object_label, is_object);
  const ClusteringScores expected = clustering_scores({2, 2, 3, 3}, {5, 5, 6, -1});
  EXPECT_EQ(s.voxels, 4u);
  EXPECT_EQ(s.objects, 2u);
  EXPECT_EQ(s.clusters, 3u);
  EXPECT_DOUBLE_EQ(s.scores.homogeneity, 1.0);
  EXPECT_LT(s.scores.completeness, 1.0);
  EXPECT_DOUBLE_EQ(s.scores.completeness, expected.completeness);
  EXPECT_DOUBLE_EQ(s.scores.ari, expected.ari);
  cloud.labels.pop_back();
  EXPECT_THROW(evaluate_scene(cloud, features, clusters, 1.0, mosd_object_label, is_object),
               std::invalid_argument);
}

TEST(SceneEvaluation, ObjectOfRowsIsTheMajorityOfTheRowsRawPoints) {
  RawCloud cloud;
  cloud.xyz.assign(3 * 6, 0.0f);
  cloud.width = 6;
  cloud.height = 1;
  cloud.labels = {21, 22, 31, 5, 0, 31};  // objects 2, 2, 3, table, invalid, 3
  FeatureResult features;
  features.obs.positions.resize(2, 3);
  features.point_of_raw = {0, 0, 0, 1, 1, -1};  // row 0: 2, 2, 3; row 1: table, invalid
  const std::vector<std::int64_t> objects = object_of_rows(cloud, features, mosd_object_label);
  EXPECT_EQ(objects, (std::vector<std::int64_t>{2, -1}));  // a tie goes to the smaller label
}

// Clusters (label: objects of its rows):
//   10: 2 2 2 3     majority 2, the 3 moves to 20 (the largest cluster of majority 3)
//   20: 3 3 0       majority 3 (the table row 0 is not kept, so it neither counts nor moves)
//   30: 3           majority 3, smaller than 20, keeps its row
//   40: 2 2 5       majority 2, the 5 moves to -1, the only cluster of majority 5
//   -1: 5           (dropped rows) majority 5, keeps its row
TEST(SceneEvaluation, WithoutStraddlingMovesOnlyTheMinorityRows) {
  const std::vector<std::int64_t> clusters = {10, 10, 10, 10, 20, 20, 20, 30, 40, 40, 40, -1};
  const std::vector<std::int64_t> objects = {2, 2, 2, 3, 3, 3, 0, 3, 2, 2, 5, 5};
  const std::vector<std::int64_t> fixed = without_straddling(clusters, objects, is_object);
  EXPECT_EQ(fixed, (std::vector<std::int64_t>{10, 10, 10, 20, 20, 20, 20, 30, 40, 40, -1, -1}));
}

TEST(SceneEvaluation, WithoutStraddlingOpensOneClusterPerHomelessObject) {
  const std::vector<std::int64_t> clusters = {7, 7, 7, 7, 7};
  const std::vector<std::int64_t> objects = {2, 2, 2, 4, 4};
  EXPECT_EQ(without_straddling(clusters, objects, is_object),
            (std::vector<std::int64_t>{7, 7, 7, 8, 8}));
  EXPECT_THROW(without_straddling(clusters, {2, 2}, is_object), std::invalid_argument);
}

// With every row in one group the neighbours are the features stage's, so c is the same.
TEST(SceneEvaluation, ColourWithinOneGroupIsTheFeaturesColour) {
  const RawCloud cloud = load_pcd(test::data_file("mosd/learn0.pcd"));
  const FeatureResult f =
      FeatureExtractor(FeaturesConfig{}).extract(cloud, Eigen::Isometry3d::Identity());
  ASSERT_GT(f.obs.size(), 100u);
  const ColourCounts c =
      colour_signatures_within_groups(f.obs, f.rgb, std::vector<std::int64_t>(f.obs.size(), 0));
  EXPECT_EQ(c, f.obs.colour_counts);
}

// Four rows on a line at x = 0, 1, 2, 3 cm; rows 0-1 red (bin 3), rows 2-3 blue (bin 7); k = 3.
// One group: row 1's 3 nearest are 1, 0, 2 -> 2 red, 1 blue. Groups {0, 1} and {2, 3}: row 1
// takes 1 and 0 from its group, then the nearest other row, 2 -> the same counts; row 0 takes
// 0, 1, then 2 (nearer than 3) -> 2 red, 1 blue, as in one group; row 3 takes 3, 2, then 1 ->
// 1 red, 2 blue. Groups {0, 2} and {1, 3}: row 0 takes 0, 2 (its group), then 1 -> 2 red, 1 blue.
TEST(SceneEvaluation, ColourWithinGroupsTakesTheGroupFirst) {
  Observations obs;
  obs.positions.resize(4, 3);
  obs.positions << 0.0, 0.0, 1.0, 0.01, 0.0, 1.0, 0.02, 0.0, 1.0, 0.03, 0.0, 1.0;
  obs.angles = Eigen::Vector4d::Zero();
  obs.colour_k = 3;
  obs.colour_counts = ColourCounts::Zero(4, kColourBins);
  obs.colour_counts.col(0).setConstant(3);
  const std::vector<std::uint8_t> rgb = {200, 20, 20, 200, 20, 20, 20, 20, 200, 20, 20, 200};
  ASSERT_EQ(colour_bin(200, 20, 20), 3);
  ASSERT_EQ(colour_bin(20, 20, 200), 7);
  const ColourCounts c = colour_signatures_within_groups(obs, rgb, {0, 0, 1, 1});
  EXPECT_EQ(c(0, 3), 2);
  EXPECT_EQ(c(0, 7), 1);
  EXPECT_EQ(c(1, 3), 2);
  EXPECT_EQ(c(3, 3), 1);
  EXPECT_EQ(c(3, 7), 2);
  const ColourCounts crossed = colour_signatures_within_groups(obs, rgb, {0, 1, 0, 1});
  EXPECT_EQ(crossed(0, 3), 2);
  EXPECT_EQ(crossed(0, 7), 1);
  // Row 3's group {1, 3}: 3 (blue), 1 (red), then the nearest other, 2 (blue).
  EXPECT_EQ(crossed(3, 3), 1);
  EXPECT_EQ(crossed(3, 7), 2);
  for (Eigen::Index r = 0; r < 4; ++r) EXPECT_EQ(c.row(r).sum(), 3);
}

TEST(SceneEvaluation, ColourWithinGroupsRefusesAFrameWithoutColour) {
  Observations obs;
  obs.positions = Positions::Zero(2, 3);
  obs.angles = Eigen::Vector2d::Zero();
  EXPECT_THROW(colour_signatures_within_groups(obs, {0, 0, 0, 0, 0, 0}, {0, 0}),
               std::invalid_argument);
  obs.colour_k = 1;
  obs.colour_counts = ColourCounts::Ones(2, kColourBins);
  EXPECT_THROW(colour_signatures_within_groups(obs, {0, 0, 0}, {0, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace signature_slam
