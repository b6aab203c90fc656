// Association scoring on hand-built frames whose expected counts follow from the definitions in
// association_evaluation.hpp.
#include <gtest/gtest.h>

#include <stdexcept>

#include "signature_slam/eval/association_evaluation.hpp"

namespace signature_slam {
namespace {

// One cluster per entry of `clusters`, each with its own observation row. Cluster k's row gets
// one raw point per label in clusters[k].labels; decisions[k] is its decision.
struct Cluster {
  std::vector<std::uint32_t> labels;
  std::uint64_t landmark = 0;
  bool is_new = false;
};

struct Frame {
  RawCloud cloud;
  FrameReport report;
};

Frame frame(double stamp_s, const std::vector<Cluster>& clusters) {
  Frame f;
  f.report.stamp_ns = static_cast<StampNs>(stamp_s * 1e9);
  f.report.features.obs.positions = Positions::Zero(static_cast<Eigen::Index>(clusters.size()), 3);
  for (std::size_t k = 0; k < clusters.size(); ++k) {
    for (const std::uint32_t label : clusters[k].labels) {
      f.cloud.xyz.insert(f.cloud.xyz.end(), {0.f, 0.f, 1.f});
      f.cloud.labels.push_back(label);
      f.report.features.point_of_raw.push_back(static_cast<std::int32_t>(k));
    }
    ClusterSummary c;
    c.point_indices = {static_cast<std::uint32_t>(k)};
    f.report.clusters.push_back(c);
    f.report.mapped.push_back(k);
    ClusterDecision d;
    d.landmark_id = clusters[k].landmark;
    d.is_new = clusters[k].is_new;
    f.report.decisions.push_back(d);
  }
  // A raw point the features dropped: it votes for no cluster.
  f.cloud.xyz.insert(f.cloud.xyz.end(), {0.f, 0.f, 9.f});
  f.cloud.labels.push_back(7);
  f.report.features.point_of_raw.push_back(-1);
  return f;
}

void add(AssociationScorer& scorer, const Frame& f) {
  scorer.add(f.cloud, f.report);
}

TEST(AssociationScorer, CountsRevisitMatchesAndDuplicates) {
  AssociationScorer scorer(2.0);
  // First visits: objects 1 and 2 make landmarks 1 and 2 (cluster of labels {1, 1, 2}: object 1).
  add(scorer, frame(0.0, {{{1, 1, 2}, 1, true}, {{2}, 2, true}}));
  add(scorer, frame(0.1, {{{1}, 1, false}}));  // same visit: not scored
  // 5 s later (> gap): revisits of 1 and 2. Object 1 matches its landmark (correct), object 2
  // matches landmark 1 (wrong).
  add(scorer, frame(5.0, {{{1}, 1, false}, {{2}, 1, false}}));
  // Object 2, same revisit, makes landmark 3 (a duplicate), then matches it (younger than the
  // visit: not scored). A second new landmark in the same revisit counts once.
  add(scorer, frame(5.1, {{{2}, 3, true}}));
  add(scorer, frame(5.2, {{{2}, 3, false}, {{2, 2}, 4, true}}));
  // Object 3's first visit makes a landmark; the structure (0) is never scored.
  add(scorer, frame(9.0, {{{3}, 5, true}, {{0, 0}, 6, true}}));

  const AssociationScores& s = scorer.scores();
  EXPECT_EQ(s.revisits, 2u);
  EXPECT_EQ(s.revisit_matches, 2u);
  EXPECT_EQ(s.correct_matches, 1u);
  EXPECT_EQ(s.duplicate_revisits, 1u);
  EXPECT_EQ(s.objects, 3u);
  EXPECT_EQ(s.object_landmarks, 5u);  // landmarks 1, 2, 3, 4, 5
  EXPECT_DOUBLE_EQ(s.precision(), 0.5);
  EXPECT_DOUBLE_EQ(s.duplicate_share(), 0.5);
}

TEST(AssociationScorer, GapsShorterThanTheVisitGapKeepOneVisit) {
  AssociationScorer scorer(2.0);
  add(scorer, frame(0.0, {{{4}, 1, true}}));
  add(scorer, frame(1.9, {{{4}, 1, false}}));  // 1.9 s < 2 s: the same visit
  add(scorer, frame(3.8, {{{4}, 1, false}}));  // 1.9 s again: still the same visit
  EXPECT_EQ(scorer.scores().revisits, 0u);
  add(scorer, frame(6.0, {{{4}, 1, false}}));  // 2.2 s: a new visit, and a revisit
  EXPECT_EQ(scorer.scores().revisits, 1u);
  EXPECT_EQ(scorer.scores().correct_matches, 1u);
}

// Rows take the majority object of their raw points; an object is seen once it is the majority of
// `seen_rows` rows in one frame, whether or not it was mapped.
TEST(AssociationScorer, CountsObjectsSeenInEnoughRows) {
  AssociationScorer scorer(2.0, 2);
  Frame f = frame(0.0, {{{1, 1, 2}, 1, true}, {{2, 2}, 2, true}, {{3}, 3, true}});
  const auto row = [&](std::int32_t r, std::uint32_t label) {
    f.cloud.xyz.insert(f.cloud.xyz.end(), {0.f, 0.f, 2.f});
    f.cloud.labels.push_back(label);
    f.report.features.point_of_raw.push_back(r);
  };
  row(3, 4);  // an unmapped row of object 4 and one of the structure
  row(4, 0);
  f.report.features.obs.positions = Positions::Zero(5, 3);
  add(scorer, f);
  // Rows of objects: 1 (row 0), 2 (row 1), 3 (row 2), 4 (row 3): none twice yet.
  EXPECT_EQ(scorer.scores().objects_seen, 0u);
  Frame g = frame(1.0, {{{2}, 2, false}, {{2, 2, 1}, 2, false}, {{4}, 0, true}, {{4, 0}, 0, true}});
  add(scorer, g);  // object 2 in rows 0 and 1; object 4 in row 2 only (row 3 is a 1:1 tie, which
                   // goes to the lower label)
  EXPECT_EQ(scorer.scores().objects_seen, 1u);
  add(scorer, frame(2.0, {{{4}, 0, true}, {{4, 4}, 0, true}}));
  EXPECT_EQ(scorer.scores().objects_seen, 2u);
}

TEST(AssociationScorer, EmptyRunHasNeutralScores) {
  const AssociationScorer scorer;
  EXPECT_DOUBLE_EQ(scorer.scores().precision(), 1.0);
  EXPECT_DOUBLE_EQ(scorer.scores().duplicate_share(), 0.0);
}

TEST(AssociationScorer, RefusesBadInput) {
  EXPECT_THROW(AssociationScorer(0.0), std::invalid_argument);
  EXPECT_THROW(AssociationScorer(std::nan("")), std::invalid_argument);
  EXPECT_THROW(AssociationScorer(2.0, 0), std::invalid_argument);
  AssociationScorer scorer;
  Frame f = frame(0.0, {{{1}, 1, true}});
  f.cloud.labels.clear();  // no ground truth
  EXPECT_THROW(scorer.add(f.cloud, f.report), std::invalid_argument);
  f = frame(0.0, {{{1}, 1, true}});
  f.report.features.point_of_raw.pop_back();  // a report of another cloud
  EXPECT_THROW(scorer.add(f.cloud, f.report), std::invalid_argument);
}

}  // namespace
}  // namespace signature_slam
