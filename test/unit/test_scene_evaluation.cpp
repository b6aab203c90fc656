// The per-row diagnostics of scene_evaluation.hpp: objects of rows, the partition without
// straddling rows (expected partitions worked out by hand in the comments), and colour
// signatures within groups (against the features stage on a real mOSD scene, and by hand).
#include <gtest/gtest.h>

#include <stdexcept>

#include "common/test_data.hpp"
#include "signature_slam/features.hpp"
#include "signature_slam/pcd_io.hpp"
#include "signature_slam/scene_evaluation.hpp"

namespace signature_slam {
namespace {

bool is_object(std::int64_t object) {
  return object >= 2;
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
