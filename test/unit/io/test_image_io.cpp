// Image readers on the real slambook frames and on malformed files.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "common/test_data.hpp"
#include "signature_slam/io/image_io.hpp"

namespace signature_slam {
namespace {

TEST(ImageIo, ReadsSlambookFrame) {
  const RgbImage colour = read_png(test::data_file("slambook_joinmap/color/1.png"));
  EXPECT_EQ(colour.width, 640u);
  EXPECT_EQ(colour.height, 480u);
  EXPECT_EQ(colour.rgb.size(), 640u * 480u * 3u);
  const Depth16Image depth = read_pgm16(test::data_file("slambook_joinmap/depth/1.pgm"));
  ASSERT_EQ(depth.values.size(), 640u * 480u);
  // An indoor Kinect frame in millimetres: most pixels read 0.5-8 m.
  std::size_t plausible = 0;
  for (const auto v : depth.values) plausible += (v >= 500 && v <= 8000) ? 1 : 0;
  EXPECT_GT(plausible, depth.values.size() / 2);
}

TEST(ImageIo, Pgm16IsBigEndian) {
  const std::string path = ::testing::TempDir() + "/two.pgm";
  {
    std::ofstream f(path, std::ios::binary);
    f << "P5\n2 1\n65535\n";
    const unsigned char samples[4] = {0x01, 0x02, 0xff, 0x00};
    f.write(reinterpret_cast<const char*>(samples), 4);
  }
  const Depth16Image depth = read_pgm16(path);
  EXPECT_EQ(depth.values, (std::vector<std::uint16_t>{0x0102, 0xff00}));
  std::remove(path.c_str());
}

TEST(ImageIo, BadFilesAreNamed) {
  const std::string path = ::testing::TempDir() + "/bad.pgm";
  {
    std::ofstream f(path, std::ios::binary);
    f << "P5\n4 4\n65535\n\x01\x02";
  }
  try {
    read_pgm16(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": truncated"), std::string::npos);
  }
  EXPECT_THROW(read_png(path), std::runtime_error);
  EXPECT_THROW(read_pgm16("/nonexistent.pgm"), std::runtime_error);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace signature_slam
