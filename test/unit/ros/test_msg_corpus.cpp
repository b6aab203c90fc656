// from_message and from_images on every serialized message of the hostile-input corpus
// (test/corpus/pointcloud2, test/corpus/image): offsets near 2^32, point_step 0, sizes that
// overflow 32 bits, wrong datatypes and encodings, short data, bad camera_info. Each is refused
// with std::invalid_argument naming the field or the image and the problem, never a crash.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "common/corpus.hpp"
#include "common/ros_wire.hpp"
#include "signature_slam/ros/cloud_msg.hpp"

namespace signature_slam::ros_glue {
namespace {

using test::CorpusEntry;

std::vector<std::uint8_t> bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class PointCloud2Corpus : public ::testing::TestWithParam<CorpusEntry> {};

TEST_P(PointCloud2Corpus, RefusedNamingTheFieldOrRead) {
  const std::vector<std::uint8_t> bytes = bytes_of(GetParam().path);
  const auto msg = test::read_point_cloud2(bytes.data(), bytes.size());
  ASSERT_TRUE(msg) << GetParam().name << " is not a serialized PointCloud2";
  test::expect_outcome<std::invalid_argument>(GetParam(), false, [&] {
    const RawCloud cloud = from_message(*msg);
    EXPECT_EQ(cloud.size(), std::size_t{msg->width} * msg->height);
  });
}

INSTANTIATE_TEST_SUITE_P(Corpus, PointCloud2Corpus,
                         ::testing::ValuesIn(test::corpus_entries("pointcloud2")),
                         test::corpus_test_name);

class ImageCorpus : public ::testing::TestWithParam<CorpusEntry> {};

TEST_P(ImageCorpus, RefusedNamingTheImageOrRead) {
  const std::vector<std::uint8_t> bytes = bytes_of(GetParam().path);
  const auto set = test::read_image_set(bytes.data(), bytes.size());
  ASSERT_TRUE(set) << GetParam().name << " is not a serialized image set";
  test::expect_outcome<std::invalid_argument>(GetParam(), false, [&] {
    const RawCloud cloud =
        from_images(set->depth, set->colour ? &*set->colour : nullptr, set->info);
    EXPECT_EQ(cloud.size(), std::size_t{set->depth.width} * set->depth.height);
  });
}

INSTANTIATE_TEST_SUITE_P(Corpus, ImageCorpus, ::testing::ValuesIn(test::corpus_entries("image")),
                         test::corpus_test_name);

}  // namespace
}  // namespace signature_slam::ros_glue
