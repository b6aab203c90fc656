// load_pcd on every PCD of the hostile-input corpus (test/corpus/pcd): each malformed file is
// refused with a std::runtime_error naming the file and the problem, the valid ones are read.
#include <gtest/gtest.h>

#include <cmath>

#include "common/corpus.hpp"
#include "signature_slam/io/pcd_io.hpp"

namespace signature_slam {
namespace {

using test::CorpusEntry;

class PcdCorpus : public ::testing::TestWithParam<CorpusEntry> {};

TEST_P(PcdCorpus, RefusedWithTheFileAndTheProblemOrRead) {
  test::expect_outcome<std::runtime_error>(GetParam(), true, [&] {
    const RawCloud cloud = load_pcd(GetParam().path);
    EXPECT_EQ(std::size_t{cloud.width} * cloud.height, cloud.size());
    EXPECT_TRUE(cloud.rgb.empty() || cloud.rgb.size() == cloud.xyz.size());
    EXPECT_TRUE(cloud.labels.empty() || cloud.labels.size() == cloud.size());
  });
}

INSTANTIATE_TEST_SUITE_P(Corpus, PcdCorpus, ::testing::ValuesIn(test::corpus_entries("pcd")),
                         test::corpus_test_name);

// The generator writes the same four points (one NaN) in each encoding: x y z, packed colour,
// label.
TEST(PcdCorpusValues, EveryEncodingGivesTheWrittenPoints) {
  const float xyz[4][3] = {
      {0.1f, 0.2f, 1.0f}, {NAN, NAN, NAN}, {-0.3f, 0.05f, 1.5f}, {0.25f, -0.1f, 0.9f}};
  const std::uint8_t rgb[4][3] = {
      {0xff, 0x80, 0x00}, {0, 0, 0}, {0x00, 0x80, 0xff}, {0x10, 0x20, 0x30}};
  const std::uint32_t labels[4] = {21, 0, 22, 21};
  for (const char* name : {"valid_binary.pcd", "valid_ascii.pcd", "valid_compressed.pcd",
                           "valid_organised_rgb_float.pcd"}) {
    const RawCloud cloud = load_pcd(test::corpus_dir() + "/pcd/" + name);
    ASSERT_EQ(cloud.size(), 4u) << name;
    ASSERT_TRUE(cloud.has_colour()) << name;
    ASSERT_EQ(cloud.labels.size(), 4u) << name;
    for (int i = 0; i < 4; ++i) {
      for (int d = 0; d < 3; ++d) {
        const float v = cloud.xyz[3 * i + d];
        EXPECT_TRUE(std::isnan(xyz[i][d]) ? std::isnan(v) : v == xyz[i][d]) << name << " " << i;
        EXPECT_EQ(cloud.rgb[3 * i + d], rgb[i][d]) << name << " " << i;
      }
      EXPECT_EQ(cloud.labels[i], labels[i]) << name;
    }
  }
  EXPECT_EQ(load_pcd(test::corpus_dir() + "/pcd/valid_organised_rgb_float.pcd").height, 2u);
  const RawCloud padded =
      load_pcd(test::corpus_dir() + "/pcd/valid_compressed_padding_and_repeats.pcd");
  ASSERT_EQ(padded.size(), 40u);
  EXPECT_EQ(padded.xyz[3 * 39 + 2], 1.0f);
  EXPECT_EQ(padded.rgb[3 * 39 + 2], 7);
  EXPECT_EQ(padded.labels[39], 3u);
}

}  // namespace
}  // namespace signature_slam
