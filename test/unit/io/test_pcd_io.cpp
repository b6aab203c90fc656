// load_pcd on the real PCD flavours of ../shared/data (x y z rgba, x y z, label x y z rgba;
// binary_compressed); save_pcd and save_features_pcd read back by an independent parse and
// through load_pcd.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "common/test_data.hpp"
#include "signature_slam/features/features.hpp"
#include "signature_slam/io/pcd_io.hpp"

namespace signature_slam {
namespace {

std::size_t finite_count(const RawCloud& c) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    n += std::isfinite(c.xyz[3 * i]) && std::isfinite(c.xyz[3 * i + 1]) &&
                 std::isfinite(c.xyz[3 * i + 2])
             ? 1
             : 0;
  }
  return n;
}

// Counts from data/README.md.
TEST(LoadPcd, OrganisedColourCloud) {
  const RawCloud c = load_pcd(test::data_file("pcl/milk_cartoon_all_small_clorox.pcd"));
  EXPECT_EQ(c.width, 640u);
  EXPECT_EQ(c.height, 480u);
  EXPECT_EQ(c.size(), 307200u);
  EXPECT_EQ(finite_count(c), 241407u);
  ASSERT_TRUE(c.has_colour());
  EXPECT_EQ(c.rgb.size(), 3 * c.size());
  EXPECT_TRUE(c.labels.empty());
}

TEST(LoadPcd, UnorganisedAndColourless) {
  const RawCloud milk = load_pcd(test::data_file("pcl/milk_color.pcd"));
  EXPECT_EQ(milk.size(), 13704u);
  EXPECT_EQ(milk.height, 1u);
  const RawCloud room = load_pcd(test::data_file("kinect_sequence/room_capture0001.pcd"));
  EXPECT_EQ(room.size(), 307200u);
  EXPECT_FALSE(room.has_colour());
}

// mOSD: label 0 exactly on the invalid (NaN) points, table parts 1-9, objects 20 and up.
TEST(LoadPcd, LabelledScene) {
  const RawCloud c = load_pcd(test::data_file("mosd/learn0.pcd"));
  ASSERT_EQ(c.labels.size(), c.size());
  ASSERT_TRUE(c.has_colour());
  for (std::size_t i = 0; i < c.size(); ++i) {
    const bool valid = std::isfinite(c.xyz[3 * i + 2]);
    ASSERT_EQ(c.labels[i] == 0, !valid) << "point " << i;
    ASSERT_TRUE(c.labels[i] < 10 || c.labels[i] >= 20) << "label " << c.labels[i];
  }
}

TEST(LoadPcd, BadFilesAreNamed) {
  const auto message = [](const std::string& path) {
    try {
      load_pcd(path);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("/nonexistent/x.pcd").find("/nonexistent/x.pcd"), std::string::npos);
  const std::string garbage = ::testing::TempDir() + "garbage.pcd";
  std::ofstream(garbage) << "this is not a point cloud\n";
  EXPECT_NE(message(garbage).find(garbage), std::string::npos);
  const std::string no_xyz = ::testing::TempDir() + "no_xyz.pcd";
  std::ofstream(no_xyz) << "VERSION 0.7\nFIELDS a b\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\n"
                           "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2\n";
  EXPECT_NE(message(no_xyz).find("no float field 'x'"), std::string::npos);
}

// The written positions and colours come back through the reader (float positions, so to
// float precision); the colour counts are there as a field of kColourBins values.
TEST(SaveFeaturesPcd, RoundTrip) {
  const RawCloud milk = load_pcd(test::data_file("pcl/milk_color.pcd"));
  const FeatureResult r =
      FeatureExtractor(FeaturesConfig{}).extract(milk, Eigen::Isometry3d::Identity());
  ASSERT_GT(r.obs.size(), 50u);
  const std::string path = ::testing::TempDir() + "features.pcd";
  save_features_pcd(path, r);
  const RawCloud back = load_pcd(path);
  ASSERT_EQ(back.size(), r.obs.size());
  ASSERT_TRUE(back.has_colour());
  for (std::size_t i = 0; i < back.size(); ++i) {
    for (int d = 0; d < 3; ++d) {
      EXPECT_NEAR(back.xyz[3 * i + d], r.obs.positions(static_cast<Eigen::Index>(i), d), 1e-6);
      EXPECT_EQ(back.rgb[3 * i + d], r.rgb[3 * i + d]);
    }
  }
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  std::getline(in, line);
  EXPECT_EQ(line, "FIELDS x y z rgb angle voxel colour");
  EXPECT_THROW(save_features_pcd("/nonexistent/dir/f.pcd", r), std::runtime_error);
}

TEST(SavePcd, WritesBinaryPcdThatReadsBack) {
  // An independent parse: header lines up to "DATA binary", then 20 bytes per point.
  RawCloud cloud;
  cloud.width = 2;
  cloud.height = 1;
  cloud.xyz = {1.5f, -2.0f, 3.25f, std::nanf(""), std::nanf(""), std::nanf("")};
  cloud.rgb = {255, 128, 1, 0, 0, 0};
  cloud.labels = {7, 0};
  const std::string path = ::testing::TempDir() + "/save_test.pcd";
  save_pcd(path, cloud);
  std::ifstream in(path, std::ios::binary);
  std::string line, header;
  while (std::getline(in, line) && line != "DATA binary") header += line + "\n";
  EXPECT_NE(header.find("FIELDS x y z rgb label\n"), std::string::npos);
  EXPECT_NE(header.find("WIDTH 2\nHEIGHT 1\n"), std::string::npos);
  EXPECT_NE(header.find("POINTS 2\n"), std::string::npos);
  char data[40];
  in.read(data, 40);
  ASSERT_EQ(in.gcount(), 40);
  float xyz[3];
  std::uint32_t rgb = 0, label = 0;
  std::memcpy(xyz, data, 12);
  std::memcpy(&rgb, data + 12, 4);
  std::memcpy(&label, data + 16, 4);
  EXPECT_EQ(xyz[2], 3.25f);
  EXPECT_EQ(rgb, (255u << 16) | (128u << 8) | 1u);
  EXPECT_EQ(label, 7u);
  std::memcpy(xyz, data + 20, 12);
  EXPECT_TRUE(std::isnan(xyz[0]));
  EXPECT_EQ(in.peek(), EOF);
  const RawCloud back = load_pcd(path);
  EXPECT_EQ(back.width, 2u);
  EXPECT_EQ(back.xyz[0], 1.5f);
  EXPECT_EQ(back.rgb, cloud.rgb);
  EXPECT_EQ(back.labels, cloud.labels);
  std::remove(path.c_str());
}

TEST(SavePcd, RefusesInconsistentCloudsAndBadPaths) {
  RawCloud cloud;
  cloud.width = 3;
  cloud.height = 1;
  cloud.xyz = {0, 0, 1, 0, 0, 2};
  EXPECT_THROW(save_pcd(::testing::TempDir() + "/x.pcd", cloud), std::invalid_argument);
  cloud.width = 2;
  cloud.labels = {1};
  EXPECT_THROW(save_pcd(::testing::TempDir() + "/x.pcd", cloud), std::invalid_argument);
  cloud.labels.clear();
  try {
    save_pcd("/nonexistent/dir/x.pcd", cloud);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/x.pcd"), std::string::npos);
  }
}

}  // namespace
}  // namespace signature_slam
