// load_pcd against PCL's own reader (pcl::PCDReader), point for point and bit for bit: on every
// PCD of the shared data (all binary_compressed), on PCL's ascii, binary and binary_compressed
// writing of two of them, and on the valid files of the corpus (whose LZF and layout generate.py
// writes without PCL).
#include <gtest/gtest.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <cstring>
#include <filesystem>

#include "common/corpus.hpp"
#include "common/test_data.hpp"
#include "signature_slam/io/pcd_io.hpp"

namespace signature_slam {
namespace {

const pcl::PCLPointField* field(const pcl::PCLPointCloud2& blob, const std::string& name) {
  for (const auto& f : blob.fields)
    if (f.name == name) return &f;
  return nullptr;
}

template <class T>
T at(const pcl::PCLPointCloud2& blob, std::size_t i, const pcl::PCLPointField& f) {
  T value;
  const std::size_t row = i / blob.width, col = i % blob.width;
  std::memcpy(&value, &blob.data[row * blob.row_step + col * blob.point_step + f.offset],
              sizeof(T));
  return value;
}

// PCL's reading of `path`, compared with load_pcd's.
void expect_same_as_pcl(const std::string& path) {
  SCOPED_TRACE(path);
  pcl::PCLPointCloud2 blob;
  ASSERT_EQ(pcl::PCDReader().read(path, blob), 0);
  const RawCloud cloud = load_pcd(path);
  ASSERT_EQ(cloud.width, blob.width);
  ASSERT_EQ(cloud.height, blob.height);
  const std::size_t n = std::size_t{blob.width} * blob.height;
  ASSERT_EQ(cloud.size(), n);
  const char* axes[3] = {"x", "y", "z"};
  for (int d = 0; d < 3; ++d) {
    const pcl::PCLPointField* f = field(blob, axes[d]);
    ASSERT_NE(f, nullptr);
    for (std::size_t i = 0; i < n; ++i) {
      const auto theirs = at<std::uint32_t>(blob, i, *f);
      std::uint32_t ours = 0;
      std::memcpy(&ours, &cloud.xyz[3 * i + d], 4);
      ASSERT_EQ(ours, theirs) << axes[d] << " of point " << i;
    }
  }
  const pcl::PCLPointField* rgb = field(blob, "rgb") ? field(blob, "rgb") : field(blob, "rgba");
  ASSERT_EQ(cloud.has_colour(), rgb != nullptr && n > 0);
  for (std::size_t i = 0; rgb != nullptr && i < n; ++i) {
    const auto packed = at<std::uint32_t>(blob, i, *rgb);
    ASSERT_EQ(cloud.rgb[3 * i], (packed >> 16) & 0xff) << i;
    ASSERT_EQ(cloud.rgb[3 * i + 1], (packed >> 8) & 0xff) << i;
    ASSERT_EQ(cloud.rgb[3 * i + 2], packed & 0xff) << i;
  }
  const pcl::PCLPointField* label = field(blob, "label");
  ASSERT_EQ(cloud.labels.size(), label != nullptr ? n : 0u);  // (0 for an empty cloud)
  for (std::size_t i = 0; label != nullptr && i < n; ++i) {
    ASSERT_EQ(cloud.labels[i], at<std::uint32_t>(blob, i, *label)) << i;
  }
}

TEST(LoadPcdAgainstPcl, EverySharedDataFile) {
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(test::data_dir())) {
    if (entry.path().extension() != ".pcd") continue;
    expect_same_as_pcl(entry.path().string());
    ++files;
  }
  EXPECT_EQ(files, 20u);  // data/README.md: 2 PCL frames, 3 + 5 Kinect frames, 10 mOSD scenes
}

TEST(LoadPcdAgainstPcl, EveryEncodingPclWrites) {
  for (const char* name : {"pcl/milk_color.pcd", "mosd/learn5.pcd"}) {
    pcl::PCLPointCloud2 blob;
    ASSERT_EQ(pcl::PCDReader().read(test::data_file(name), blob), 0);
    const std::string base = ::testing::TempDir() + std::filesystem::path(name).stem().string();
    pcl::PCDWriter writer;
    ASSERT_EQ(writer.writeASCII(base + "_ascii.pcd", blob), 0);
    ASSERT_EQ(writer.writeBinary(base + "_binary.pcd", blob), 0);
    ASSERT_EQ(writer.writeBinaryCompressed(base + "_compressed.pcd", blob), 0);
    for (const char* kind : {"_ascii.pcd", "_binary.pcd", "_compressed.pcd"})
      expect_same_as_pcl(base + kind);
  }
}

// But the one with a padding field '_': PCL 1.13's binary_compressed reader places the unpacked
// fields with the stride of the point without its padding, and so garbles such files (its
// writer leaves padding out of the compressed data, as load_pcd reads it; test_pcd_corpus checks
// that file's values).
TEST(LoadPcdAgainstPcl, TheCorpusValidFiles) {
  std::size_t files = 0;
  for (const test::CorpusEntry& e : test::corpus_entries("pcd")) {
    if (!e.ok || e.name.find("padding") != std::string::npos) continue;
    expect_same_as_pcl(e.path);
    ++files;
  }
  EXPECT_EQ(files, 5u);
}

}  // namespace
}  // namespace signature_slam
