// outline::edge_shares on hand-made depth images whose shares are counted by hand: every cluster
// pixel p is compared with the pixels two steps away in the four image directions that lie inside
// the image and outside the cluster.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pipeline/outline.hpp"

namespace signature_slam {
namespace {

constexpr std::uint32_t kSize = 12;  // px, the images are kSize x kSize

// An organised cloud at depth `z` everywhere (x = y = 0: only the depth is read).
RawCloud wall(float z) {
  RawCloud cloud;
  cloud.width = kSize;
  cloud.height = kSize;
  cloud.xyz.assign(3 * kSize * kSize, 0.0f);
  for (std::size_t i = 0; i < kSize * kSize; ++i) cloud.xyz[3 * i + 2] = z;
  return cloud;
}

void set_depth(RawCloud& cloud, std::uint32_t u0, std::uint32_t u1, std::uint32_t v0,
               std::uint32_t v1, float z) {
  for (std::uint32_t v = v0; v <= v1; ++v) {
    for (std::uint32_t u = u0; u <= u1; ++u) cloud.xyz[3 * (v * kSize + u) + 2] = z;
  }
}

// Cluster 0 is the square of columns and rows 3 .. 6 (16 pixels). Per direction, the pixels
// whose partner two steps out leaves the square are its outer two columns or rows: 2 x 4 = 8
// samples, 32 in all.
std::vector<std::int32_t> square() {
  std::vector<std::int32_t> cluster(kSize * kSize, -1);
  for (std::uint32_t v = 3; v <= 6; ++v) {
    for (std::uint32_t u = 3; u <= 6; ++u) cluster[v * kSize + u] = 0;
  }
  return cluster;
}

const outline::DepthStep kStep{0.05, 0.0};

TEST(EdgeShares, ABoxInFrontOfAWallStandsOutAllRound) {
  RawCloud cloud = wall(3.0f);
  set_depth(cloud, 3, 6, 3, 6, 2.0f);
  EXPECT_DOUBLE_EQ(outline::edge_shares(cloud, square(), 1, kStep)[0], 1.0);
}

TEST(EdgeShares, APieceOfTheWallIsSurroundedByTheWall) {
  EXPECT_DOUBLE_EQ(outline::edge_shares(wall(3.0f), square(), 1, kStep)[0], 0.0);
}

TEST(EdgeShares, WhereTheSurfaceGoesOnTheOutlineIsNoEdge) {
  // Columns 1-2 continue the square's surface (within the 5 cm step): the 8 samples leftwards
  // are no edge, the other 24 are.
  RawCloud cloud = wall(3.0f);
  set_depth(cloud, 3, 6, 3, 6, 2.0f);
  set_depth(cloud, 1, 2, 3, 6, 2.04f);
  EXPECT_DOUBLE_EQ(outline::edge_shares(cloud, square(), 1, kStep)[0], 24.0 / 32.0);
  // A nearer surface there (the square is occluded on its left) is no edge either.
  set_depth(cloud, 1, 2, 3, 6, 1.0f);
  EXPECT_DOUBLE_EQ(outline::edge_shares(cloud, square(), 1, kStep)[0], 24.0 / 32.0);
}

TEST(EdgeShares, NoDepthBesideTheClusterIsAnEdge) {
  // Out of the sensor's range, or the shadow of the object: the 16 samples left and above.
  RawCloud cloud = wall(3.0f);
  set_depth(cloud, 0, kSize - 1, 0, 2, std::numeric_limits<float>::quiet_NaN());
  set_depth(cloud, 0, 2, 0, kSize - 1, std::numeric_limits<float>::quiet_NaN());
  EXPECT_DOUBLE_EQ(outline::edge_shares(cloud, square(), 1, kStep)[0], 16.0 / 32.0);
}

TEST(EdgeShares, TheStepGrowsWithTheDepthNoise) {
  // noise 1.425e-3 1/m at z = 2 m: sigma = 5.7 mm; the square's surface is extended through two
  // of its pixels, so the tolerance is 0.05 + 3 sqrt(6) 5.7e-3 = 0.0919 m.
  const outline::DepthStep kinect{0.05, 1.425e-3};
  RawCloud cloud = wall(2.08f);
  set_depth(cloud, 3, 6, 3, 6, 2.0f);
  EXPECT_DOUBLE_EQ(outline::edge_shares(cloud, square(), 1, kStep)[0], 1.0);
  EXPECT_DOUBLE_EQ(outline::edge_shares(cloud, square(), 1, kinect)[0], 0.0);
  cloud = wall(2.10f);
  set_depth(cloud, 3, 6, 3, 6, 2.0f);
  EXPECT_DOUBLE_EQ(outline::edge_shares(cloud, square(), 1, kinect)[0], 1.0);
}

TEST(EdgeShares, APieceOfASlantedPlaneIsNoObject) {
  // A floor seen at a grazing angle: 1/z = 0.5 - 0.02 v (z from 2 m at the top row to 3.6 m at
  // the bottom), so two rows below the square the floor is 0.31 m farther than its last row. The
  // square's plane, extended, lies exactly there: no edge. Raw depths would call all 8 samples
  // below it edges (and the 8 above, nearer, not).
  RawCloud cloud = wall(1.0f);
  for (std::uint32_t v = 0; v < kSize; ++v) {
    set_depth(cloud, 0, kSize - 1, v, v, 1.0f / (0.5f - 0.02f * static_cast<float>(v)));
  }
  EXPECT_DOUBLE_EQ(outline::edge_shares(cloud, square(), 1, kStep)[0], 0.0);
}

TEST(EdgeShares, ANarrowClusterIsExtendedFromItsOwnPixelsOnly) {
  // A strip two pixels wide (columns 5-6, rows 3-6) at 2 m before a wall at 2.2 m, with an
  // occluder at 1.8 m from column 7 on. Leftwards the pixel inward of p lies on the occluder, not
  // in the strip, so the strip is taken fronto-parallel there: the wall is 0.2 m behind, 8 edges.
  // (Extended through the occluder's 1.8 m, the surface would reach 2.25 m and hide them.)
  // Rightwards the occluder is nearer: 8 samples, no edge. Up and down: 2 x 4 edges. 16 of 24.
  RawCloud cloud = wall(2.2f);
  set_depth(cloud, 7, kSize - 1, 0, kSize - 1, 1.8f);
  set_depth(cloud, 5, 6, 3, 6, 2.0f);
  std::vector<std::int32_t> strip(kSize * kSize, -1);
  for (std::uint32_t v = 3; v <= 6; ++v) {
    for (std::uint32_t u = 5; u <= 6; ++u) strip[v * kSize + u] = 0;
  }
  EXPECT_DOUBLE_EQ(outline::edge_shares(cloud, strip, 1, kStep)[0], 16.0 / 24.0);
}

TEST(EdgeShares, OnlySamplesInsideTheImageCount) {
  // Cluster 1, the 2 x 2 block in the image's corner, has partners rightwards and downwards only:
  // 2 x 2 + 2 x 2 = 8 samples, all on the wall 1 m behind it.
  RawCloud cloud = wall(3.0f);
  std::vector<std::int32_t> clusters = square();
  for (std::uint32_t v = 0; v <= 1; ++v) {
    for (std::uint32_t u = 0; u <= 1; ++u) clusters[v * kSize + u] = 1;
  }
  set_depth(cloud, 0, 1, 0, 1, 2.0f);
  const std::vector<double> share = outline::edge_shares(cloud, clusters, 2, kStep);
  EXPECT_DOUBLE_EQ(share[1], 1.0);
  EXPECT_DOUBLE_EQ(share[0], 0.0);  // the square lies in the wall
}

TEST(EdgeShares, NotCheckedWithoutAnOutlineOrAnImage) {
  const RawCloud cloud = wall(3.0f);
  const std::vector<std::int32_t> everything(kSize * kSize, 0);
  EXPECT_DOUBLE_EQ(outline::edge_shares(cloud, everything, 1, kStep)[0], -1.0);
  RawCloud row = cloud;
  row.width = kSize * kSize;
  row.height = 1;
  EXPECT_DOUBLE_EQ(outline::edge_shares(row, square(), 1, kStep)[0], -1.0);
}

}  // namespace
}  // namespace signature_slam
