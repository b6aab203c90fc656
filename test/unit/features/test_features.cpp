// FeatureExtractor and its stages on synthetic clouds with closed-form answers: colour bins,
// pair features, exact searches, the angle scalar on planes and at an edge, colour signatures,
// frames, point_of_raw, determinism, outlier removal (bad input: test_features_bad_input).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>

#include "common/feature_clouds.hpp"
#include "features/stages.hpp"
#include "signature_slam/features/features.hpp"

namespace signature_slam {
namespace {

using test::add_patch;
using test::expect_finite;
using test::small_config;

TEST(ColourBin, ClosedForms) {
  EXPECT_EQ(colour_bin(0, 0, 0), 0);        // v = 0: black
  EXPECT_EQ(colour_bin(50, 10, 10), 0);     // v = 0.196 < 0.2: black
  EXPECT_EQ(colour_bin(128, 128, 128), 1);  // s = 0, v = 0.5: grey
  EXPECT_EQ(colour_bin(255, 255, 255), 2);  // s = 0, v = 1: white
  EXPECT_EQ(colour_bin(255, 0, 0), 3);      // hue 0: red
  EXPECT_EQ(colour_bin(255, 255, 0), 4);    // hue 60: yellow
  EXPECT_EQ(colour_bin(0, 255, 0), 5);      // hue 120: green
  EXPECT_EQ(colour_bin(0, 255, 255), 6);    // hue 180: cyan
  EXPECT_EQ(colour_bin(0, 0, 255), 7);      // hue 240: blue
  EXPECT_EQ(colour_bin(255, 0, 255), 8);    // hue 300: magenta
  EXPECT_EQ(colour_bin(255, 0, 40), 3);     // hue 350.6: red (the sector wraps)
  EXPECT_EQ(colour_bin(255, 120, 0), 3);    // hue 60 * 120/255 = 28.2 < 30: still red
  EXPECT_EQ(colour_bin(255, 135, 0), 4);    // hue 31.8 > 30: yellow
}

// Halving even r, g, b (a change of illumination intensity, exact in integers) keeps the hue
// 60 (g - b) / (max - min) and the saturation exactly, so the bin stays whenever v stays above
// the black threshold (max / 2 >= 51). Only saturated colours: grey and white are split by v.
TEST(ColourBin, IntensityChangesKeepTheBin) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> half_byte(0, 127);
  int checked = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    const int r = 2 * half_byte(rng), g = 2 * half_byte(rng), b = 2 * half_byte(rng);
    const int hi = std::max({r, g, b}), lo = std::min({r, g, b});
    if (hi < 102 || 5 * (hi - lo) < hi) continue;
    ++checked;
    const auto bin = colour_bin(std::uint8_t(r), std::uint8_t(g), std::uint8_t(b));
    ASSERT_EQ(colour_bin(std::uint8_t(r / 2), std::uint8_t(g / 2), std::uint8_t(b / 2)), bin)
        << r << " " << g << " " << b;
  }
  EXPECT_GT(checked, 2000);
}

// p1 = 0, n1 = z; p2 = x, n2 = (x + z)/sqrt 2. |n1.d| = 0 < |n2.d| = 0.707, so the pair is
// swapped: u = n2, d = -x, phi = -0.707; v = d x u = (0, 0.707, 0) -> y; w = u x v =
// (-0.707, 0, 0.707); alpha = v.n1 = 0; theta = atan2(w.n1, u.n1) = atan2(0.707, 0.707) = pi/4.
TEST(PairFeatures, ClosedForm) {
  float f1 = 0, f2 = 0, f3 = 0;
  ASSERT_TRUE(features::pair_features(Eigen::Vector3f::Zero(), Eigen::Vector3f::UnitZ(),
                                      Eigen::Vector3f::UnitX(),
                                      Eigen::Vector3f(1, 0, 1).normalized(), f1, f2, f3));
  EXPECT_NEAR(f1, M_PI / 4, 1e-6);
  EXPECT_NEAR(f2, 0.0, 1e-6);
  EXPECT_NEAR(f3, -std::sqrt(0.5), 1e-6);
  EXPECT_FALSE(features::pair_features(Eigen::Vector3f::Zero(), Eigen::Vector3f::UnitZ(),
                                       Eigen::Vector3f::Zero(), Eigen::Vector3f::UnitX(), f1, f2,
                                       f3));  // coincident points
}

// theta against std::atan2 in double of the same Darboux frame, recomputed here, on random
// pairs: within 1e-5 rad everywhere (the float frame's rounding, up to ~5e-6 rad for pairs near
// the swap decision, and the atan2 approximation, <= 1e-6 rad).
TEST(PairFeatures, ThetaMatchesAtan2) {
  std::mt19937 rng(3);
  std::normal_distribution<float> g;
  for (int trial = 0; trial < 20000; ++trial) {
    const Eigen::Vector3f p1(g(rng), g(rng), g(rng)), p2(g(rng), g(rng), g(rng));
    const Eigen::Vector3f n1 = Eigen::Vector3f(g(rng), g(rng), g(rng)).normalized();
    const Eigen::Vector3f n2 = Eigen::Vector3f(g(rng), g(rng), g(rng)).normalized();
    float f1 = 0, f2 = 0, f3 = 0;
    ASSERT_TRUE(features::pair_features(p1, n1, p2, n2, f1, f2, f3));
    Eigen::Vector3d d = (p2 - p1).cast<double>().normalized();
    Eigen::Vector3d u = n1.cast<double>(), other = n2.cast<double>();
    if (std::abs(std::abs(u.dot(d)) - std::abs(other.dot(d))) < 1e-4) continue;  // swap unclear
    if (std::abs(u.dot(d)) < std::abs(other.dot(d))) {
      std::swap(u, other);
      d = -d;
    }
    const Eigen::Vector3d v = d.cross(u).normalized(), w = u.cross(v);
    EXPECT_NEAR(f1, std::atan2(w.dot(other), u.dot(other)), 1e-5);
    EXPECT_NEAR(f2, v.dot(other), 1e-5);
    EXPECT_NEAR(f3, u.dot(d), 1e-5);  // phi = n1.d unswapped, -n2.d swapped: u.d either way
  }
}

features::PointsF random_points(int n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> uni(-0.5f, 0.5f);
  features::PointsF pts(n, 3);
  for (int i = 0; i < n; ++i) pts.row(i) << uni(rng), uni(rng), 1.0f + uni(rng);
  return pts;
}

// Radius neighbourhoods, k nearest and the points around a query against brute force: exact sets.
TEST(PointGrid, SearchesMatchBruteForce) {
  const features::PointsF pts = random_points(1500, 11);
  const float radius = 0.12f;
  const features::PointGrid grid(pts, radius);
  const auto nb = grid.radius_neighbours(radius, 2);
  std::vector<std::uint8_t> usable(1500, 1);
  for (std::size_t i = 0; i < usable.size(); i += 3) usable[i] = 0;
  for (std::uint32_t p = 0; p < 1500; ++p) {
    std::vector<std::uint32_t> found(nb.index.begin() + nb.begin[p], nb.index.begin() + nb.end[p]);
    std::sort(found.begin(), found.end());
    std::vector<std::uint32_t> expected;
    std::vector<std::pair<float, std::uint32_t>> by_distance;
    for (std::uint32_t q = 0; q < 1500; ++q) {
      const float d2 = (pts.row(q) - pts.row(p)).squaredNorm();
      if (d2 <= radius * radius) expected.push_back(q);
      if (usable[q] != 0) by_distance.emplace_back(d2, q);
    }
    ASSERT_EQ(found, expected) << "point " << p;
    std::sort(by_distance.begin(), by_distance.end());
    const auto knn = grid.k_nearest(p, 25, usable);  // 25 reaches beyond one cell sometimes
    ASSERT_EQ(knn.size(), 25u);
    for (std::size_t i = 0; i < knn.size(); ++i) ASSERT_EQ(knn[i], by_distance[i].second);
  }
  // Queries that are not points of the grid, some outside its box.
  const features::PointsF queries = random_points(300, 12) * 1.2f;
  for (Eigen::Index i = 0; i < queries.rows(); ++i) {
    std::vector<std::uint32_t> found = grid.within(queries.row(i).transpose(), radius);
    std::sort(found.begin(), found.end());
    std::vector<std::uint32_t> expected;
    for (std::uint32_t q = 0; q < 1500; ++q) {
      if ((pts.row(q) - queries.row(i)).squaredNorm() <= radius * radius) expected.push_back(q);
    }
    ASSERT_EQ(found, expected) << "query " << i;
  }
}

// The voxel stage against a brute-force grouping by floor(p / leaf) with std::map: the same
// voxels in pcl::VoxelGrid's order (z, then y, then x index), centroids summed in double in
// raw-point order (exact for these coordinates, so equal to the last bit), colours rounded, the
// crop and the non-finite points dropped, and the same on any thread count (the 60,000 points
// are scanned in parts that share voxels at their borders).
TEST(VoxelGrid, MatchesBruteForceOnAnyThreadCount) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> uni(-0.4f, 0.4f);
  RawCloud cloud;
  cloud.width = 300;
  cloud.height = 200;
  for (std::uint32_t i = 0; i < cloud.width * cloud.height; ++i) {
    const float u = static_cast<float>(i % cloud.width) / 300.0f - 0.5f;
    const float v = static_cast<float>(i / cloud.width) / 200.0f - 0.5f;
    const float z = i % 97 == 0 ? std::numeric_limits<float>::quiet_NaN()
                                : (i % 89 == 0 ? 9.0f : 1.5f + 0.05f * uni(rng));
    cloud.xyz.insert(cloud.xyz.end(), {u * z, v * z, z});
    cloud.rgb.insert(cloud.rgb.end(), {static_cast<std::uint8_t>(i % 256),
                                       static_cast<std::uint8_t>(i / 7 % 256), 200});
  }
  constexpr double kLeaf = 0.03, kMin = 0.3, kMax = 8.0;
  struct Sum {
    Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
    std::array<int, 3> rgb{};
    int count = 0;
    std::vector<std::size_t> raw;
  };
  std::map<std::array<std::int64_t, 3>, Sum> voxels;  // keyed (k, j, i): pcl::VoxelGrid's order
  std::size_t finite = 0;
  const float inv = 1.0f / static_cast<float>(kLeaf);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const float* p = &cloud.xyz[3 * i];
    if (!std::isfinite(p[2])) continue;
    ++finite;
    if (p[2] < kMin || p[2] > kMax) continue;
    Sum& s = voxels[{static_cast<std::int64_t>(std::floor(p[2] * inv)),
                     static_cast<std::int64_t>(std::floor(p[1] * inv)),
                     static_cast<std::int64_t>(std::floor(p[0] * inv))}];
    s.xyz += Eigen::Vector3d(p[0], p[1], p[2]);
    for (int d = 0; d < 3; ++d) s.rgb[d] += cloud.rgb[3 * i + d];
    ++s.count;
    s.raw.push_back(i);
  }
  for (const int threads : {1, 2, 3}) {
    const features::VoxelGrid grid = features::voxel_downsample(cloud, kMin, kMax, kLeaf, threads);
    EXPECT_EQ(grid.finite, finite);
    ASSERT_EQ(static_cast<std::size_t>(grid.points.rows()), voxels.size());
    std::vector<std::int32_t> of_raw(cloud.size(), -1);
    Eigen::Index row = 0;
    for (const auto& [key, s] : voxels) {
      const Eigen::Vector3f centroid = (s.xyz / s.count).cast<float>();
      ASSERT_EQ(grid.points.row(row), centroid.transpose()) << "voxel " << row;
      for (int d = 0; d < 3; ++d) {
        ASSERT_EQ(grid.rgb[3 * row + d], (s.rgb[d] + s.count / 2) / s.count);
      }
      for (const std::size_t i : s.raw) of_raw[i] = static_cast<std::int32_t>(row);
      ++row;
    }
    EXPECT_EQ(grid.of_raw, of_raw) << threads << " threads";
  }
}

// A finite coordinate 2^30 leaves or more from the sensor is refused before any float is cast
// to an integer (a cast out of range would be undefined behaviour).
TEST(VoxelGrid, CoordinatesBeyondTheIndexRangeThrow) {
  RawCloud cloud;
  cloud.xyz = {0.0f, 0.0f, 1.0f, 1.0e30f, 0.0f, 1.0f, 0.1f, 0.0f, 1.0f};
  cloud.width = 3;
  cloud.height = 1;
  EXPECT_THROW(features::voxel_downsample(cloud, 0.3, 8.0, 0.03), std::invalid_argument);
  cloud.xyz[3] = -3.0e7f;  // 1e9 leaves: within range
  EXPECT_EQ(features::voxel_downsample(cloud, 0.3, 8.0, 0.03).points.rows(), 3);
}

// On a plane every pair feature is 0, the FPFH is the plane's and a = 0 exactly (features.hpp);
// the plane is tilted so that nothing depends on axis alignment.
TEST(FeatureExtractor, PlaneHasZeroAngle) {
  RawCloud cloud;
  add_patch(cloud, {-0.3, -0.3, 1.0}, {0.6, 0.0, 0.12}, {0.0, 0.6, -0.06}, 0.004, {200, 30, 30});
  const FeatureResult r =
      FeatureExtractor(small_config()).extract(cloud, Eigen::Isometry3d::Identity());
  expect_finite(r);
  ASSERT_GT(r.obs.size(), 500u);
  EXPECT_LT(r.obs.angles.maxCoeff(), 1e-9);
  EXPECT_EQ(r.counts.isolated_removed, 0u);
}

// Two planes meeting at a right angle (a box edge seen from the front). A plane's own border
// is not an edge (its pairs are still coplanar, a = 0 there too). Points farther than
// 2 fpfh_radius + normal_radius from the edge see only their own plane through two levels of
// neighbourhood (their FPFH's neighbours' SPFH neighbours' normals): a = 0 exactly. On the edge
// about half of the pairs cross it with normals 90 degrees apart: theta = +-pi/2 falls 3 bins
// from the centre, so a >= (1/3)(3/5)(fraction crossing) > 0.05 for any crossing fraction
// above a quarter.
TEST(FeatureExtractor, EdgeHasLargerAngleThanFaces) {
  RawCloud cloud;
  add_patch(cloud, {-0.5, -0.2, 1.5}, {0.7, 0.0, 0.0}, {0.0, 0.4, 0.0}, 0.004, {128, 128, 128});
  add_patch(cloud, {0.2, -0.2, 1.0}, {0.0, 0.0, 0.5}, {0.0, 0.4, 0.0}, 0.004, {128, 128, 128});
  const FeaturesConfig config = small_config();
  const FeatureResult r = FeatureExtractor(config).extract(cloud, Eigen::Isometry3d::Identity());
  expect_finite(r);
  const double far = 2 * config.fpfh_radius + config.normal_radius + config.leaf;
  int n_far = 0, n_edge = 0;
  double edge_min = 1.0;
  for (std::size_t i = 0; i < r.obs.size(); ++i) {
    const Eigen::Vector3d s = r.obs.positions.row(static_cast<Eigen::Index>(i)).transpose();
    const double to_edge = std::hypot(s.x() - 0.2, s.z() - 1.5);
    if (to_edge > far) {
      EXPECT_LT(r.obs.angles[static_cast<Eigen::Index>(i)], 1e-9) << "face point " << i;
      ++n_far;
    } else if (to_edge < config.leaf) {
      edge_min = std::min(edge_min, r.obs.angles[static_cast<Eigen::Index>(i)]);
      ++n_edge;
    }
  }
  EXPECT_GT(n_far, 50);
  EXPECT_GT(n_edge, 5);
  EXPECT_GT(edge_min, 0.05);
}

// Left half red, right half blue, 1 cm apart. A point more than k_c neighbours' reach from the
// colour border (here > 5 cm: 10 nearest on a 2 cm grid lie within 2 cm x sqrt(10/pi) ~ 3.6 cm)
// counts k_c points of its own colour; every row sums to k_c.
TEST(FeatureExtractor, ColourSignatureCountsNeighbourColours) {
  RawCloud cloud;
  add_patch(cloud, {-0.3, -0.2, 1.0}, {0.3, 0.0, 0.0}, {0.0, 0.4, 0.0}, 0.005, {220, 20, 20});
  add_patch(cloud, {0.0, -0.2, 1.0}, {0.3, 0.0, 0.0}, {0.0, 0.4, 0.0}, 0.005, {20, 20, 220});
  const FeaturesConfig config = small_config();
  const FeatureResult r = FeatureExtractor(config).extract(cloud, Eigen::Isometry3d::Identity());
  expect_finite(r);
  ASSERT_TRUE(r.colour);
  ASSERT_EQ(r.obs.colour_bins(), kColourBins);
  EXPECT_EQ(r.obs.colour_k, config.colour_k);
  int checked = 0;
  for (std::size_t i = 0; i < r.obs.size(); ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    ASSERT_EQ(r.obs.colour_counts.row(row).sum(), config.colour_k);
    const double x = r.obs.positions(row, 0);
    if (std::abs(x) < 0.05) continue;
    const int bin = x < 0 ? colour_bin(220, 20, 20) : colour_bin(20, 20, 220);
    EXPECT_EQ(r.obs.colour_counts(row, bin), config.colour_k) << "x = " << x;
    ++checked;
  }
  EXPECT_GT(checked, 200);
}

// Positions are T_map_sensor * (voxel centroid); each raw point's row is the row of the voxel it
// fell in, so the centroid of the raw points of a row is that row's position (recomputed here
// from point_of_raw alone); angles and colours do not depend on T_map_sensor.
TEST(FeatureExtractor, MapFrameAndPointOfRaw) {
  RawCloud cloud;
  add_patch(cloud, {-0.3, -0.3, 1.0}, {0.6, 0.0, 0.2}, {0.0, 0.6, 0.0}, 0.006, {200, 200, 30});
  add_patch(cloud, {0.3, -0.3, 1.2}, {0.0, 0.0, 0.4}, {0.0, 0.6, 0.0}, 0.006, {30, 200, 30});
  const Eigen::Isometry3d T_map_sensor =
      Eigen::Translation3d(1.0, -2.0, 0.5) *
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  const FeatureExtractor extractor(small_config());
  const FeatureResult r = extractor.extract(cloud, T_map_sensor);
  const FeatureResult sensor = extractor.extract(cloud, Eigen::Isometry3d::Identity());
  expect_finite(r);
  ASSERT_EQ(r.obs.size(), sensor.obs.size());
  EXPECT_EQ(r.obs.angles, sensor.obs.angles);
  EXPECT_EQ(r.obs.colour_counts, sensor.obs.colour_counts);
  std::vector<Eigen::Vector3d> sum(r.obs.size(), Eigen::Vector3d::Zero());
  std::vector<int> count(r.obs.size(), 0);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::int32_t row = r.point_of_raw[i];
    ASSERT_GE(row, -1);
    ASSERT_LT(row, static_cast<std::int32_t>(r.obs.size()));
    if (row < 0) continue;
    sum[row] += Eigen::Vector3d(cloud.xyz[3 * i], cloud.xyz[3 * i + 1], cloud.xyz[3 * i + 2]);
    ++count[row];
  }
  for (std::size_t row = 0; row < r.obs.size(); ++row) {
    ASSERT_GT(count[row], 0);
    const Eigen::Vector3d expected = T_map_sensor * (sum[row] / count[row]);
    EXPECT_LT((r.obs.positions.row(static_cast<Eigen::Index>(row)).transpose() - expected).norm(),
              1e-6);
  }
}

TEST(FeatureExtractor, SameInputSameOutputOnAnyThreadCount) {
  RawCloud cloud;
  add_patch(cloud, {-0.3, -0.3, 1.0}, {0.6, 0.0, 0.2}, {0.0, 0.6, 0.1}, 0.005, {200, 100, 30});
  add_patch(cloud, {0.3, -0.3, 1.2}, {0.0, 0.1, 0.4}, {0.0, 0.6, 0.0}, 0.005, {30, 100, 200});
  FeaturesConfig one = small_config(), two = small_config();
  one.threads = 1;
  two.threads = 2;
  const FeatureResult a = FeatureExtractor(one).extract(cloud, Eigen::Isometry3d::Identity());
  const FeatureResult b = FeatureExtractor(two).extract(cloud, Eigen::Isometry3d::Identity());
  const FeatureResult c = FeatureExtractor(two).extract(cloud, Eigen::Isometry3d::Identity());
  for (const FeatureResult* other : {&b, &c}) {
    EXPECT_EQ(a.obs.positions, other->obs.positions);
    EXPECT_EQ(a.obs.angles, other->obs.angles);
    EXPECT_EQ(a.obs.colour_counts, other->obs.colour_counts);
    EXPECT_EQ(a.point_of_raw, other->point_of_raw);
  }
}

// Five points 30 cm in front of a 2 cm-leaf plane: their mean distance to 20 neighbours is
// ~0.3 m against ~0.03 m on the plane, far beyond mean + 1 sigma, so outlier removal drops them;
// on a regular grid only the plane's border points have a larger mean distance than the
// interior, so fewer than a fifth of the voxels go in all.
TEST(FeatureExtractor, OutlierRemovalDropsIsolatedPoints) {
  RawCloud cloud;
  add_patch(cloud, {-0.3, -0.3, 1.2}, {0.6, 0.0, 0.0}, {0.0, 0.6, 0.0}, 0.005, {90, 90, 90});
  const std::size_t plane = cloud.size();
  for (int i = 0; i < 5; ++i) {
    cloud.xyz.insert(cloud.xyz.end(), {-0.2f + 0.1f * float(i), 0.05f * float(i), 0.9f});
    cloud.rgb.insert(cloud.rgb.end(), {90, 90, 90});
  }
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  FeaturesConfig config = small_config();
  config.outlier_removal = true;
  const FeatureResult r = FeatureExtractor(config).extract(cloud, Eigen::Isometry3d::Identity());
  expect_finite(r);
  for (std::size_t i = plane; i < cloud.size(); ++i) EXPECT_EQ(r.point_of_raw[i], -1);
  EXPECT_GE(r.counts.outliers_removed, 5u);
  EXPECT_LT(double(r.counts.outliers_removed), 0.2 * double(r.counts.voxels));
  EXPECT_EQ(r.counts.output_points + r.counts.outliers_removed + r.counts.isolated_removed,
            r.counts.voxels);
}

}  // namespace
}  // namespace signature_slam
