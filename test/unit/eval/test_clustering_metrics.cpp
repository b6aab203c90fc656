// clustering_scores against values worked out by hand from the contingency table, and one
// larger case against scikit-learn 1.2.1 (adjusted_rand_score, homogeneity_completeness_v_measure,
// run once with /usr/bin/python3 while writing this test).
#include <gtest/gtest.h>

#include <cmath>

#include "signature_slam/eval/clustering_metrics.hpp"

namespace signature_slam {
namespace {

TEST(ClusteringMetrics, SplitClassByHand) {
  // truth {0,0,1,1}, predicted {0,0,1,2}: index = C(2,2) = 1, sum_rows = 2, sum_cols = 1,
  // expected = 2 * 1 / C(4,2) = 1/3, max = 3/2, ARI = (1 - 1/3) / (3/2 - 1/3) = 4/7.
  // Pure clusters: homogeneity 1. H(pred) = 1.5 ln 2, H(pred | truth) = 0.5 ln 2: completeness 2/3.
  const auto s = clustering_scores({0, 0, 1, 1}, {0, 0, 1, 2});
  EXPECT_NEAR(s.ari, 4.0 / 7.0, 1e-12);
  EXPECT_NEAR(s.homogeneity, 1.0, 1e-12);
  EXPECT_NEAR(s.completeness, 2.0 / 3.0, 1e-12);
}

TEST(ClusteringMetrics, MixedCaseByHand) {
  // truth {0,0,0,1,1,1}, predicted {0,0,1,1,2,2}: index = 2, sum_rows = 6, sum_cols = 3,
  // expected = 18 / 15, max = 9 / 2, ARI = 0.8 / 3.3 = 8/33. MI = (2/3) ln 2, H(truth) = ln 2,
  // H(pred) = ln 3: homogeneity 2/3, completeness (2/3) ln 2 / ln 3.
  const auto s = clustering_scores({0, 0, 0, 1, 1, 1}, {0, 0, 1, 1, 2, 2});
  EXPECT_NEAR(s.ari, 8.0 / 33.0, 1e-12);
  EXPECT_NEAR(s.homogeneity, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.completeness, 2.0 / 3.0 * std::log(2.0) / std::log(3.0), 1e-12);
}

TEST(ClusteringMetrics, RelabelledPartitionIsPerfect) {
  const auto s = clustering_scores({0, 0, 1, 1, 2}, {5, 5, 3, 3, 9});
  EXPECT_NEAR(s.ari, 1.0, 1e-12);
  EXPECT_NEAR(s.homogeneity, 1.0, 1e-12);
  EXPECT_NEAR(s.completeness, 1.0, 1e-12);
}

TEST(ClusteringMetrics, OneClusterForEverything) {
  // index = 2 = expected (2 * 6 / 6): ARI 0; MI = 0: homogeneity 0; H(pred) = 0: completeness 1.
  const auto s = clustering_scores({0, 0, 1, 1}, {7, 7, 7, 7});
  EXPECT_NEAR(s.ari, 0.0, 1e-12);
  EXPECT_NEAR(s.homogeneity, 0.0, 1e-12);
  EXPECT_NEAR(s.completeness, 1.0, 1e-12);
}

TEST(ClusteringMetrics, DegenerateConventions) {
  // One point, or every point its own cluster in both: max == expected, ARI 1 (as scikit-learn).
  EXPECT_EQ(clustering_scores({3}, {4}).ari, 1.0);
  const auto s = clustering_scores({0, 1, 2}, {0, 1, 2});
  EXPECT_EQ(s.ari, 1.0);
  EXPECT_NEAR(s.homogeneity, 1.0, 1e-12);
}

TEST(ClusteringMetrics, AgreesWithScikitLearn) {
  const std::vector<std::int64_t> truth = {0, 3, 1, 0, 3, 3, 3, 3, 1, 3, 1, 2, 0, 3, 2, 0, 0,
                                           0, 2, 1, 2, 3, 3, 2, 0, 1, 1, 1, 1, 0, 1, 0, 3, 0,
                                           3, 1, 2, 3, 3, 0, 2, 3, 0, 1, 3, 1, 3, 3, 2, 3};
  const std::vector<std::int64_t> pred = {0, 0, 1, 0, 3, 4, 3, 3, 1, 0, 1, 2, 0, 3, 2, 0, 0,
                                          0, 2, 1, 2, 3, 0, 2, 0, 1, 1, 1, 3, 2, 1, 0, 3, 0,
                                          0, 1, 3, 3, 0, 2, 2, 3, 0, 1, 3, 1, 3, 3, 2, 3};
  const auto s = clustering_scores(truth, pred);
  EXPECT_NEAR(s.ari, 0.5500037814808278, 1e-12);
  EXPECT_NEAR(s.homogeneity, 0.6813875273754537, 1e-12);
  EXPECT_NEAR(s.completeness, 0.6379670950428479, 1e-12);
}

TEST(ClusteringMetrics, RefusesBadInput) {
  EXPECT_THROW(clustering_scores({}, {}), std::invalid_argument);
  try {
    clustering_scores({1, 2}, {1});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("truth has 2 labels, predicted 1"), std::string::npos);
  }
}

}  // namespace
}  // namespace signature_slam
