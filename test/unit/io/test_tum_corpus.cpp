// read_tum on every trajectory of the hostile-input corpus (test/corpus/tum): each malformed
// file is refused with a TrajectoryFormatError naming the file, the line and the problem.
#include <gtest/gtest.h>

#include "common/corpus.hpp"
#include "signature_slam/io/trajectory_io.hpp"

namespace signature_slam {
namespace {

using test::CorpusEntry;

class TumCorpus : public ::testing::TestWithParam<CorpusEntry> {};

TEST_P(TumCorpus, RefusedWithTheFileLineAndProblemOrRead) {
  test::expect_outcome<TrajectoryFormatError>(
      GetParam(), true, [&] { EXPECT_FALSE(read_tum(GetParam().path).empty()); });
}

INSTANTIATE_TEST_SUITE_P(Corpus, TumCorpus, ::testing::ValuesIn(test::corpus_entries("tum")),
                         test::corpus_test_name);

}  // namespace
}  // namespace signature_slam
