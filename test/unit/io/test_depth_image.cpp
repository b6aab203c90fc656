// Back-projection against hand-computed pinhole geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "signature_slam/io/depth_image.hpp"

namespace signature_slam {
namespace {

PinholeIntrinsics intrinsics() {
  return PinholeIntrinsics{500.0, 400.0, 1.5, 0.5};
}

TEST(BackProject, MetresFollowThePinholeModel) {
  // 4 x 2 image; pixel (u=3, v=1) at 2 m: x = (3 - 1.5) * 2 / 500 = 0.006, y = (1 - 0.5) * 2 / 400
  // = 0.0025.
  std::vector<float> depth(8, 2.0f);
  const RawCloud cloud = back_project({4, 2, depth.data(), nullptr}, nullptr, intrinsics());
  ASSERT_EQ(cloud.size(), 8u);
  EXPECT_EQ(cloud.width, 4u);
  EXPECT_EQ(cloud.height, 2u);
  const float* p = &cloud.xyz[3 * 7];
  EXPECT_NEAR(p[0], 0.006, 1e-7);
  EXPECT_NEAR(p[1], 0.0025, 1e-7);
  EXPECT_FLOAT_EQ(p[2], 2.0f);
  EXPECT_FALSE(cloud.has_colour());
}

TEST(BackProject, MillimetresAndInvalidPixels) {
  // 1500 mm = 1.5 m; 0 mm is "no reading" and must become NaN.
  std::vector<std::uint16_t> depth = {1500, 0, 1500, 1500};
  const std::vector<std::uint8_t> rgb = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  const RawCloud cloud = back_project({2, 2, nullptr, depth.data()}, rgb.data(), intrinsics());
  EXPECT_FLOAT_EQ(cloud.xyz[2], 1.5f);
  EXPECT_TRUE(std::isnan(cloud.xyz[3]) && std::isnan(cloud.xyz[4]) && std::isnan(cloud.xyz[5]));
  ASSERT_TRUE(cloud.has_colour());
  EXPECT_EQ(cloud.rgb, rgb);
}

TEST(BackProject, RefusesBadInput) {
  std::vector<float> depth(4, 1.0f);
  std::vector<std::uint16_t> mm(4, 1000);
  EXPECT_THROW(back_project({0, 0, depth.data(), nullptr}, nullptr, intrinsics()),
               std::invalid_argument);
  EXPECT_THROW(back_project({2, 2, nullptr, nullptr}, nullptr, intrinsics()),
               std::invalid_argument);
  EXPECT_THROW(back_project({2, 2, depth.data(), mm.data()}, nullptr, intrinsics()),
               std::invalid_argument);
  EXPECT_THROW(back_project({2, 2, depth.data(), nullptr}, nullptr, {0.0, 1.0, 0.0, 0.0}),
               std::invalid_argument);
}

}  // namespace
}  // namespace signature_slam
