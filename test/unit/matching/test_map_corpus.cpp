// MapStore::load on every map file of the hostile-input corpus (test/corpus/map): truncated,
// foreign, wrong schema, wrong colour bins, corrupt blobs, NaN covariances, huge counts. Each is
// refused with a MapFileError naming the file and the problem, never a crash.
#include <gtest/gtest.h>

#include "common/corpus.hpp"
#include "signature_slam/matching/map_store.hpp"

namespace signature_slam {
namespace {

using test::CorpusEntry;

class MapCorpus : public ::testing::TestWithParam<CorpusEntry> {};

TEST_P(MapCorpus, RefusedWithTheFileAndTheProblemOrRead) {
  test::expect_outcome<MapFileError>(GetParam(), true, [&] {
    const MapStore map = MapStore::load(GetParam().path);
    EXPECT_EQ(map.size(), map.all().size());
  });
}

INSTANTIATE_TEST_SUITE_P(Corpus, MapCorpus, ::testing::ValuesIn(test::corpus_entries("map")),
                         test::corpus_test_name);

TEST(MapCorpusValues, TheValidMapHoldsTheWrittenLandmarks) {
  const MapStore map = MapStore::load(test::corpus_dir() + "/map/valid_small.db");
  ASSERT_EQ(map.size(), 3u);
  EXPECT_EQ(map.next_id(), 4u);
  EXPECT_EQ(map.colour_bins(), 9);
  const Landmark lm = map.get(2);
  EXPECT_FLOAT_EQ(lm.mean.x(), 0.2f);
  EXPECT_FLOAT_EQ(lm.covariance(0, 1), 0.001f);
  EXPECT_EQ(lm.first_seen, 200);
  EXPECT_EQ(lm.observations, 3u);
}

}  // namespace
}  // namespace signature_slam
