// Synthetic clouds with closed-form features for the features tests: planar patches on a
// regular grid, and the checks every FeatureResult must pass.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <array>

#include "signature_slam/features/features.hpp"

namespace signature_slam::test {

// A grid of points with `spacing` (m) over the rectangle origin + s u + t v, s, t in [0, 1].
inline void add_patch(RawCloud& cloud, const Eigen::Vector3d& origin, const Eigen::Vector3d& u,
                      const Eigen::Vector3d& v, double spacing, std::array<std::uint8_t, 3> rgb) {
  const int nu = static_cast<int>(u.norm() / spacing), nv = static_cast<int>(v.norm() / spacing);
  for (int i = 0; i <= nu; ++i) {
    for (int j = 0; j <= nv; ++j) {
      const Eigen::Vector3d p = origin + u * (double(i) / nu) + v * (double(j) / nv);
      for (int d = 0; d < 3; ++d) cloud.xyz.push_back(static_cast<float>(p[d]));
      cloud.rgb.insert(cloud.rgb.end(), rgb.begin(), rgb.end());
    }
  }
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
}

inline void expect_finite(const FeatureResult& r) {
  EXPECT_TRUE(r.obs.positions.allFinite());
  EXPECT_TRUE(r.obs.angles.allFinite());
  EXPECT_EQ(r.obs.size(), r.counts.output_points);
  EXPECT_EQ(static_cast<std::size_t>(r.obs.angles.size()), r.obs.size());
  EXPECT_EQ(r.obs.voxel.size(), r.obs.size());
  EXPECT_EQ(r.point_of_raw.size(), r.counts.input_points);
}

// Small leaf and radii so that synthetic patches stay small.
/// The defaults without plane removal: for tests that look at planes (a table, a synthetic plane).
inline FeaturesConfig keep_planes() {
  FeaturesConfig config;
  config.plane_removal = false;
  return config;
}

inline FeaturesConfig small_config() {
  FeaturesConfig config = keep_planes();
  config.leaf = 0.02;
  config.normal_radius = 0.05;
  config.fpfh_radius = 0.08;
  return config;
}

}  // namespace signature_slam::test
