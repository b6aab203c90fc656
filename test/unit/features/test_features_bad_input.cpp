// FeatureExtractor on bad input: empty, all-NaN, infinite, too small, k larger than
// the cloud, malformed clouds and transforms, invalid configuration. Never a crash, never NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/feature_clouds.hpp"
#include "signature_slam/features/features.hpp"

namespace signature_slam {
namespace {

using test::add_patch;
using test::expect_finite;
using test::small_config;

FeatureResult run(const RawCloud& cloud, const FeaturesConfig& config = small_config()) {
  const FeatureResult r = FeatureExtractor(config).extract(cloud, Eigen::Isometry3d::Identity());
  expect_finite(r);
  return r;
}

TEST(FeaturesBadInput, EmptyCloudGivesEmptyResult) {
  const FeatureResult r = run(RawCloud{});
  EXPECT_EQ(r.obs.size(), 0u);
  EXPECT_NE(r.empty_reason.find("no finite point"), std::string::npos);
}

TEST(FeaturesBadInput, AllNanCloudGivesEmptyResult) {
  RawCloud cloud;
  cloud.width = 4;
  cloud.height = 2;
  cloud.xyz.assign(24, std::numeric_limits<float>::quiet_NaN());
  const FeatureResult r = run(cloud);
  EXPECT_EQ(r.obs.size(), 0u);
  EXPECT_EQ(r.counts.finite_points, 0u);
  EXPECT_EQ(r.point_of_raw, std::vector<std::int32_t>(8, -1));
  EXPECT_FALSE(r.empty_reason.empty());
}

TEST(FeaturesBadInput, InfiniteCoordinatesAreDropped) {
  RawCloud cloud;
  add_patch(cloud, {-0.2, -0.2, 1.0}, {0.4, 0.0, 0.0}, {0.0, 0.4, 0.0}, 0.005, {90, 90, 90});
  const std::size_t n = cloud.size();
  const float inf = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < n; i += 7) cloud.xyz[3 * i + (i % 3)] = (i % 2 != 0) ? inf : -inf;
  const FeatureResult r = run(cloud);
  EXPECT_EQ(r.counts.finite_points, n - (n + 6) / 7);
  EXPECT_GT(r.obs.size(), 100u);
  for (std::size_t i = 0; i < n; i += 7) EXPECT_EQ(r.point_of_raw[i], -1);
}

// Two points cannot make a normal (3 needed): every point is isolated, the result is empty.
TEST(FeaturesBadInput, CloudSmallerThanANeighbourhood) {
  RawCloud cloud;
  cloud.xyz = {0.0f, 0.0f, 1.0f, 0.05f, 0.0f, 1.0f};  // two voxels, 5 cm apart
  cloud.width = 2;
  cloud.height = 1;
  const FeatureResult r = run(cloud);
  EXPECT_EQ(r.obs.size(), 0u);
  EXPECT_EQ(r.counts.isolated_removed, 2u);
  EXPECT_NE(r.empty_reason.find("neighbourhood"), std::string::npos);
}

// A flat wall 1.2 m square, 1 m ahead: one plane of 40 x 40 squares of 3 cm takes every voxel,
// and the result says so.
TEST(FeaturesBadInput, APlaneOnlyFrameSaysThePlanesTookIt) {
  RawCloud cloud;
  add_patch(cloud, {-0.6, -0.6, 1.0}, {1.2, 0.0, 0.0}, {0.0, 1.2, 0.0}, 0.005, {90, 90, 90});
  const FeatureResult r = run(cloud, FeaturesConfig{});
  EXPECT_EQ(r.obs.size(), 0u);
  EXPECT_EQ(r.counts.planes_removed, 1u);
  EXPECT_NE(r.empty_reason.find("plane removal took every voxel"), std::string::npos)
      << r.empty_reason;
}

// A 4 cm square at 2 cm leaves gives 9 voxels at most: fewer than colour_neighbours = 10.
TEST(FeaturesBadInput, ColourKLargerThanTheCloud) {
  RawCloud cloud;
  add_patch(cloud, {0.001, 0.001, 1.0}, {0.038, 0.0, 0.0}, {0.0, 0.038, 0.0}, 0.002, {9, 9, 9});
  const FeatureResult r = run(cloud);
  EXPECT_EQ(r.obs.size(), 0u);
  EXPECT_NE(r.empty_reason.find("features/colour_neighbours"), std::string::npos);
  cloud.rgb.clear();  // without colour k plays no part
  EXPECT_GT(run(cloud).obs.size(), 0u);
}

TEST(FeaturesBadInput, MalformedCloudThrows) {
  RawCloud cloud;
  add_patch(cloud, {0.0, 0.0, 1.0}, {0.1, 0.0, 0.0}, {0.0, 0.1, 0.0}, 0.01, {9, 9, 9});
  const FeatureExtractor extractor(small_config());
  const auto message = [&](const RawCloud& c, const Eigen::Isometry3d& T) {
    try {
      extractor.extract(c, T);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  RawCloud bad = cloud;
  bad.xyz.pop_back();
  EXPECT_NE(message(bad, I).find("not 3 per point"), std::string::npos);
  bad = cloud;
  bad.height = 2;
  EXPECT_NE(message(bad, I).find("x 2 but has"), std::string::npos);
  bad = cloud;
  bad.rgb.resize(5);
  EXPECT_NE(message(bad, I).find("colour bytes"), std::string::npos);
  bad = cloud;
  bad.labels.resize(3);
  EXPECT_NE(message(bad, I).find("labels"), std::string::npos);
  Eigen::Isometry3d T = I;
  T.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(cloud, T).find("T_map_sensor"), std::string::npos);
}

// A finite coordinate far beyond any sensor (x = 1e20 m, up to the largest float) in range of the
// depth crop: the voxel index would not fit in 64 bits. Refused with a message, with no undefined
// float-to-integer conversion on the way (UBSan checks that in CI).
TEST(FeaturesBadInput, HugeFiniteCoordinatesAreRefused) {
  for (const float huge : {1e20f, -1e30f, std::numeric_limits<float>::max()}) {
    RawCloud cloud;
    add_patch(cloud, {-0.2, -0.2, 1.0}, {0.4, 0.0, 0.0}, {0.0, 0.4, 0.0}, 0.01, {90, 90, 90});
    cloud.xyz[3] = huge;
    try {
      FeatureExtractor(small_config()).extract(cloud, Eigen::Isometry3d::Identity());
      ADD_FAILURE() << huge << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("voxel index overflow"), std::string::npos) << e.what();
    }
  }
}

TEST(FeaturesConfig, ValidationNamesTheField) {
  const auto message = [](FeaturesConfig c) {
    try {
      FeatureExtractor{c};
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  FeaturesConfig c;
  EXPECT_EQ(message(c), "");
  c.leaf = 0.0;
  EXPECT_NE(message(c).find("features/leaf"), std::string::npos);
  c.leaf = -0.01;
  EXPECT_NE(message(c).find("features/leaf"), std::string::npos);
  c = FeaturesConfig{};
  c.fpfh_radius = c.normal_radius / 2;
  EXPECT_NE(message(c).find("features/fpfh_radius"), std::string::npos);
  c = FeaturesConfig{};
  c.colour_k = 0;
  EXPECT_NE(message(c).find("features/colour_neighbours"), std::string::npos);
  c = FeaturesConfig{};
  c.max_depth = c.min_depth;
  EXPECT_NE(message(c).find("features/max_depth"), std::string::npos);
  c = FeaturesConfig{};
  c.threads = 0;
  EXPECT_NE(message(c).find("features/threads"), std::string::npos);
}

}  // namespace
}  // namespace signature_slam
