// Plane removal and the contacts it gives back (features/stages.hpp, stage 4), on a synthetic
// table with a box face standing on it, where the expected sets follow from the geometry, and
// on a far wall with the sensor's depth noise.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "features/stages.hpp"

namespace signature_slam {
namespace {

constexpr double kDistance = 0.02;  // m, RANSAC inlier distance
const features::PlaneBand kBand{static_cast<float>(kDistance), 0.0f};
constexpr double kMinHeight = 0.005;  // m, contact height
constexpr double kRadius = 0.045;     // m, contact radius (1.5 leaves of 3 cm)

// A 1 m table at z = 0 sampled every 3 cm, one stray table point 12 mm high far from anything,
// and a vertical box face at y = 0.2 whose rows stand at the heights `face_z`.
struct Scene {
  std::vector<Eigen::Vector3f> points;
  std::vector<float> face_z{0.003f, 0.008f, 0.015f, 0.03f, 0.045f, 0.06f, 0.075f, 0.09f};
  std::size_t first_face = 0;  // index of the first face point (7 per row, row by row)
  std::size_t stray = 0;       // index of the stray table point

  Scene() {
    for (int i = 0; i < 34; ++i) {
      for (int j = 0; j < 34; ++j)
        points.emplace_back(-0.5f + 0.03f * static_cast<float>(i),
                            -0.5f + 0.03f * static_cast<float>(j), 0.0f);
    }
    stray = 0;
    points[stray].z() = 0.012f;
    first_face = points.size();
    for (const float z : face_z) {
      for (int i = -3; i <= 3; ++i) points.emplace_back(0.03f * static_cast<float>(i), 0.2f, z);
    }
  }

  features::PointsF matrix() const {
    features::PointsF m(static_cast<Eigen::Index>(points.size()), 3);
    for (std::size_t p = 0; p < points.size(); ++p) m.row(static_cast<Eigen::Index>(p)) = points[p];
    return m;
  }
};

TEST(PlaneRemoval, FindsTheTableAndReturnsItsModel) {
  const Scene scene;
  const features::PointsF points = scene.matrix();
  std::vector<std::uint8_t> keep(points.rows(), 1);
  std::size_t removed = 0;
  const auto planes = features::remove_planes(points, keep, 3, kBand, 200, 500, 0.03f, removed);
  // The table and the face's three rows at most 2 cm high are one plane; what is left (35 face
  // points) is fewer than 500, so the removal stops there.
  ASSERT_EQ(planes.size(), 1u);
  EXPECT_EQ(removed, 34u * 34u + 3u * 7u);
  EXPECT_NEAR(planes[0].head<3>().norm(), 1.0f, 1e-6f);
  EXPECT_NEAR(std::abs(planes[0].z()), 1.0f, 1e-3f);
  // Least squares over the inliers lifts the plane by their mean height, 0.16 mm.
  EXPECT_NEAR(planes[0][3] / planes[0].z(), 0.0f, 1e-3f);
  for (std::size_t p = 0; p < scene.points.size(); ++p) {
    const bool low = scene.points[p].z() <= static_cast<float>(kDistance);
    EXPECT_EQ(keep[p], low ? 0 : 1) << "point " << p;
  }
}

// Given back: the face rows 8 and 15 mm high (above kMinHeight, within kRadius of the row 4.5 cm
// high, which stands more than 2 kDistance off the table).
// Not given back: the 3 mm row (below kMinHeight), the table under the face (height 0), and the
// stray point 12 mm high whose neighbours are all table.
TEST(PlaneRemoval, ContactsOfKeptPointsComeBack) {
  const Scene scene;
  const features::PointsF points = scene.matrix();
  const std::vector<std::uint8_t> before(points.rows(), 1);
  std::vector<std::uint8_t> keep = before;
  std::size_t removed = 0;
  const auto planes = features::remove_planes(points, keep, 1, kBand, 200, 500, 0.03f, removed);
  ASSERT_EQ(planes.size(), 1u);
  const std::size_t restored =
      features::restore_plane_contacts(points, planes, before, keep, kBand, kMinHeight, kRadius);
  EXPECT_EQ(restored, 2u * 7u);
  for (std::size_t p = 0; p < scene.first_face; ++p) EXPECT_EQ(keep[p], 0) << "table point " << p;
  for (std::size_t row = 0; row < scene.face_z.size(); ++row) {
    for (std::size_t i = 0; i < 7; ++i) {
      EXPECT_EQ(keep[scene.first_face + 7 * row + i], row == 0 ? 0 : 1) << "face row " << row;
    }
  }
  EXPECT_EQ(keep[scene.stray], 0);
}

TEST(PlaneRemoval, ContactsNeedAKeptNeighbour) {
  const Scene scene;
  const features::PointsF points = scene.matrix();
  std::vector<std::uint8_t> before(points.rows(), 1);
  // Without the face rows above 3 cm the only kept row is 3 cm high, less than 2 kDistance: it
  // could be the noise of a far plane, so nothing comes back.
  for (std::size_t p = scene.first_face + 4 * 7; p < before.size(); ++p) before[p] = 0;
  std::vector<std::uint8_t> keep = before;
  std::size_t removed = 0;
  const auto planes = features::remove_planes(points, keep, 1, kBand, 200, 500, 0.03f, removed);
  ASSERT_EQ(planes.size(), 1u);
  EXPECT_EQ(
      features::restore_plane_contacts(points, planes, before, keep, kBand, kMinHeight, kRadius),
      0u);
}

// The band: plane_distance near the sensor, 3 sigma(z) = 3 * 1.425e-3 z^2 beyond
// z = sqrt(0.02 / (3 * 1.425e-3)) = 2.163 m.
TEST(PlaneRemoval, BandWidensWithTheDepthNoise) {
  const features::PlaneBand band{0.02f, 1.425e-3f};
  EXPECT_EQ(band.at(1.0f), 0.02f);
  EXPECT_EQ(band.at(2.16f), 0.02f);
  EXPECT_NEAR(band.at(4.0f), 3.0f * 1.425e-3f * 16.0f, 1e-7f);
  EXPECT_EQ(kBand.at(4.0f), 0.02f);
}

// A wall 4 m in front of the sensor, 2 m x 2 m every 3 cm, its depths drawn with the sensor's
// noise sigma = 1.425e-3 * 4^2 = 2.28 cm. A 2 cm band holds P(|N(0, 1)| < 0.877) = 62% of it, so
// one plane takes well under three quarters and the rest stays behind as a second and third
// plane; the depth-noise band (3 sigma) holds 99.7%: one plane takes at least 99%.
TEST(PlaneRemoval, NoisyFarWallIsOnePlane) {
  std::mt19937 rng(4);
  const float sigma = 1.425e-3f * 16.0f;
  std::normal_distribution<float> noise(0.0f, sigma);
  std::vector<Eigen::Vector3f> wall;
  for (int i = 0; i < 67; ++i) {
    for (int j = 0; j < 67; ++j) {
      wall.emplace_back(-1.0f + 0.03f * static_cast<float>(i),
                        -1.0f + 0.03f * static_cast<float>(j), 4.0f + noise(rng));
    }
  }
  features::PointsF points(static_cast<Eigen::Index>(wall.size()), 3);
  for (std::size_t p = 0; p < wall.size(); ++p) points.row(static_cast<Eigen::Index>(p)) = wall[p];
  const auto taken = [&](const features::PlaneBand& band) {
    std::vector<std::uint8_t> keep(wall.size(), 1);
    std::size_t removed = 0;
    features::remove_planes(points, keep, 1, band, 200, 500, 0.03f, removed);
    return static_cast<double>(removed) / static_cast<double>(wall.size());
  };
  EXPECT_LT(taken(kBand), 0.75);
  EXPECT_GT(taken(features::PlaneBand{0.02f, 1.425e-3f}), 0.99);
}

// A wall 2 m x 2 m at z = 4 sampled every 3 cm, and 0.5 m in front of it a box face of
// `columns` x `rows` points every 3 cm in `layers` layers 1 cm apart in depth (as depth noise
// spreads a face over voxel layers), offset by half a cell from the squares the area is counted
// in. The wall is the first plane; the face is the second only if it covers 500 squares of 3 cm:
// 20 x 12 = 240 squares in 3 layers (720 points) does not, 30 x 24 = 720 in one layer does.
std::size_t planes_with_face(int columns, int rows, int layers, std::size_t& face_kept) {
  std::vector<Eigen::Vector3f> cloud;
  for (int i = 0; i < 67; ++i) {
    for (int j = 0; j < 67; ++j)
      cloud.emplace_back(-1.0f + 0.03f * static_cast<float>(i),
                         -1.0f + 0.03f * static_cast<float>(j), 4.0f);
  }
  const std::size_t first_face = cloud.size();
  for (int layer = 0; layer < layers; ++layer) {
    for (int i = 0; i < columns; ++i) {
      for (int j = 0; j < rows; ++j)
        cloud.emplace_back(0.015f + 0.03f * static_cast<float>(i),
                           0.015f + 0.03f * static_cast<float>(j),
                           3.49f + 0.01f * static_cast<float>(layer));
    }
  }
  features::PointsF points(static_cast<Eigen::Index>(cloud.size()), 3);
  for (std::size_t p = 0; p < cloud.size(); ++p)
    points.row(static_cast<Eigen::Index>(p)) = cloud[p];
  std::vector<std::uint8_t> keep(cloud.size(), 1);
  std::size_t removed = 0;
  const auto planes = features::remove_planes(points, keep, 3, kBand, 200, 500, 0.03f, removed);
  face_kept = 0;
  for (std::size_t p = first_face; p < cloud.size(); ++p) face_kept += keep[p];
  return planes.size();
}

TEST(PlaneRemoval, AFaceInLayersIsMeasuredByItsArea) {
  std::size_t kept = 0;
  EXPECT_EQ(planes_with_face(20, 12, 3, kept), 1u);
  EXPECT_EQ(kept, 720u);
  EXPECT_EQ(planes_with_face(30, 24, 1, kept), 2u);
  EXPECT_EQ(kept, 0u);
}

}  // namespace
}  // namespace signature_slam
