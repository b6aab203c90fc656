// The simulated Kinect: ray-cast depths against closed-form geometry (walls, floor, silhouettes
// of spheres, boxes and cylinders) and the noise statistics against sigma(z) = k z^2.
#include <gtest/gtest.h>

#include <cmath>

#include "signature_slam/sim/simulator.hpp"

namespace signature_slam {
namespace {

// A noise-free camera of the given size with far range limits.
SimulatorConfig exact_camera(int width, int height) {
  SimulatorConfig cfg;
  cfg.width = width;
  cfg.height = height;
  cfg.depth_noise = 0.0;
  cfg.colour_noise = 0.0;
  cfg.min_range = 0.0;
  cfg.max_range = 100.0;
  return cfg;
}

// Optical frame (z forward, x right, y down) at p, looking along +x of the map, level.
Eigen::Isometry3d looking_along_x(const Eigen::Vector3d& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = -Eigen::Vector3d::UnitY();
  T.linear().col(1) = -Eigen::Vector3d::UnitZ();
  T.linear().col(2) = Eigen::Vector3d::UnitX();
  T.translation() = p;
  return T;
}

Scene room(double length, double width, double height) {
  Scene scene({10, 20, 30}, {200, 200, 190}, {240, 240, 240});
  scene.add_room(
      Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d(length, width, height)));
  return scene;
}

double ray_x(const Intrinsics& k, int u) {
  return (u - k.cx) / k.fx;
}
double ray_y(const Intrinsics& k, int v) {
  return (v - k.cy) / k.fy;
}

TEST(Simulator, IntrinsicsScaleWithImageSize) {
  // 160 / 640 = 1/4: fx = 525 / 4; pixel centres scale about the corner: (319.5 + 0.5) / 4 - 0.5.
  SimulatorConfig cfg;
  cfg.width = 160;
  cfg.height = 120;
  const Intrinsics k = scaled_intrinsics(cfg);
  EXPECT_DOUBLE_EQ(k.fx, 131.25);
  EXPECT_DOUBLE_EQ(k.fy, 131.25);
  EXPECT_DOUBLE_EQ(k.cx, 79.5);
  EXPECT_DOUBLE_EQ(k.cy, 59.5);
}

TEST(Simulator, WallFacingTheCameraHasConstantDepth) {
  // Camera 2 m from the wall x = 8, optical axis along its normal: every ray (x', y', 1) meets
  // the plane at depth z = 2, so the point is (2 x', 2 y', 2). The view spans 2 * 0.61 m
  // horizontally and 2 * 0.46 m vertically, inside the 6 x 2.5 m wall around (y, z) = (3, 1.25).
  const DepthCamera camera(exact_camera(64, 48));
  Rng rng(1);
  const RawCloud cloud = camera.render(room(8, 6, 2.5), looking_along_x({6, 3, 1.25}), rng);
  const Intrinsics& k = camera.intrinsics();
  ASSERT_EQ(cloud.size(), 64u * 48u);
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v * k.width + u);
      ASSERT_NEAR(cloud.xyz[3 * i + 2], 2.0, 1e-6);
      ASSERT_NEAR(cloud.xyz[3 * i], 2.0 * ray_x(k, u), 1e-6);
      ASSERT_NEAR(cloud.xyz[3 * i + 1], 2.0 * ray_y(k, v), 1e-6);
      ASSERT_EQ(cloud.labels[i], 0u);
      ASSERT_EQ(cloud.rgb[3 * i], 200);
    }
}

TEST(Simulator, TiltedKinectSeesTheFloorAtTheClosedFormDepth) {
  // Optical axis pitched down by phi, at height h: the ray (x', y', 1) descends by
  // sin(phi) + y' cos(phi) per unit depth, so it meets the floor at z = h / (sin phi + y' cos phi)
  // (rows with a positive denominator), unless the far wall (20 m of room ahead) comes first.
  SimulatorConfig cfg = exact_camera(40, 30);
  cfg.camera_tilt = 0.3;
  cfg.camera_height = 0.5;
  const DepthCamera camera(cfg);
  Eigen::Isometry3d T_map_base = Eigen::Isometry3d::Identity();
  T_map_base.translation() = Eigen::Vector3d(1.0, 5.0, 0.0);
  Rng rng(1);
  const RawCloud cloud = camera.render(room(21, 10, 2.5), T_map_base * kinect_mounting(cfg), rng);
  const Intrinsics& k = camera.intrinsics();
  const double phi = 0.3;
  int checked = 0;
  for (int v = 0; v < k.height; ++v) {
    const double descent = std::sin(phi) + ray_y(k, v) * std::cos(phi);
    if (descent <= 0.0) continue;
    const double z = 0.5 / descent;
    const double ahead = z * (std::cos(phi) - ray_y(k, v) * std::sin(phi));
    if (ahead > 19.0) continue;
    const std::size_t i = static_cast<std::size_t>(v * k.width + k.width / 2);
    EXPECT_NEAR(cloud.xyz[3 * i + 2], z, 1e-5 * z) << "row " << v;
    EXPECT_EQ(cloud.rgb[3 * i], 10) << "floor colour expected at row " << v;
    ++checked;
  }
  EXPECT_GT(checked, 15);
}

TEST(Simulator, SphereSilhouetteIsTheTangentCone) {
  // A sphere of radius R at distance D on the optical axis covers the rays within the half-angle
  // alpha = asin(R / D): x'^2 + y'^2 < tan^2(alpha) = R^2 / (D^2 - R^2). Its nearest point is at
  // depth D - R. Pixel count ~ area pi fx fy tan^2(alpha).
  const double R = 0.5, D = 3.0;
  const DepthCamera camera(exact_camera(160, 120));
  Scene scene = room(10, 6, 2.5);
  scene.add_object(SceneObject{7, ShapeKind::kSphere, {5.0 + D, 3, 1.25}, {R, R, R}, {1, 2, 3}});
  Rng rng(1);
  const RawCloud cloud = camera.render(scene, looking_along_x({5, 3, 1.25}), rng);
  const Intrinsics& k = camera.intrinsics();
  const double tan2 = R * R / (D * D - R * R);
  int mismatches = 0, count = 0;
  float nearest = 1e9f;
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v * k.width + u);
      const double rho2 = std::pow(ray_x(k, u), 2) + std::pow(ray_y(k, v), 2);
      const bool on_sphere = cloud.labels[i] == 7u;
      mismatches += on_sphere != (rho2 < tan2);
      count += on_sphere;
      if (on_sphere) nearest = std::min(nearest, cloud.xyz[3 * i + 2]);
    }
  EXPECT_LE(mismatches, 2);
  EXPECT_NEAR(count, M_PI * k.fx * k.fy * tan2, 0.02 * count);
  EXPECT_NEAR(nearest, D - R, 1e-3);
}

TEST(Simulator, BoxFacingTheCameraIsARectangleAtConstantDepth) {
  // A box centred on the optical axis whose front face is the plane x = 8 (3 m ahead), 1 m wide
  // and 0.6 m tall: its pixels are exactly those with |x'| <= 0.5 / 3 and |y'| <= 0.3 / 3, all at
  // depth 3 (its sides face away from the camera's line of sight).
  const DepthCamera camera(exact_camera(160, 120));
  Scene scene = room(12, 8, 2.5);
  scene.add_object(SceneObject{1, ShapeKind::kBox, {8.5, 3, 1.25}, {0.5, 0.5, 0.3}, {9, 9, 9}});
  Rng rng(1);
  const RawCloud cloud = camera.render(scene, looking_along_x({5, 3, 1.25}), rng);
  const Intrinsics& k = camera.intrinsics();
  int columns = 0, rows = 0, pixels = 0;
  for (int u = 0; u < k.width; ++u) columns += std::abs(ray_x(k, u)) <= 0.5 / 3.0;
  for (int v = 0; v < k.height; ++v) rows += std::abs(ray_y(k, v)) <= 0.3 / 3.0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (cloud.labels[i] != 1u) continue;
    ++pixels;
    EXPECT_NEAR(cloud.xyz[3 * i + 2], 3.0, 1e-5);
  }
  EXPECT_GT(rows, 5);
  EXPECT_EQ(pixels, columns * rows);
}

TEST(Simulator, CylinderSilhouetteFollowsItsTangentLines) {
  // A vertical cylinder of radius r = 0.3 at D = 2.5 on the axis, half height 0.4 around the
  // camera's height: on the centre row it covers |x'| < r / sqrt(D^2 - r^2) (the tangent lines),
  // on the centre column |y'| (D - r) <= 0.4 (its front line, the caps being hidden); the depth
  // on the axis is D - r.
  const DepthCamera camera(exact_camera(160, 120));
  Scene scene = room(12, 8, 2.5);
  scene.add_object(
      SceneObject{2, ShapeKind::kCylinder, {7.5, 3, 1.25}, {0.3, 0.3, 0.4}, {8, 8, 8}});
  Rng rng(1);
  const RawCloud cloud = camera.render(scene, looking_along_x({5, 3, 1.25}), rng);
  const Intrinsics& k = camera.intrinsics();
  int row_hits = 0, row_expected = 0, col_hits = 0, col_expected = 0;
  for (int u = 0; u < k.width; ++u) {
    row_hits += cloud.labels[static_cast<std::size_t>(60 * k.width + u)] == 2u;
    row_expected += std::abs(ray_x(k, u)) < 0.3 / std::sqrt(2.5 * 2.5 - 0.09);
  }
  for (int v = 0; v < k.height; ++v) {
    const std::size_t i = static_cast<std::size_t>(v * k.width + 80);
    col_hits += cloud.labels[i] == 2u;
    col_expected += std::abs(ray_y(k, v)) * 2.2 <= 0.4;
    if (cloud.labels[i] == 2u && std::abs(ray_y(k, v)) < 0.01) {
      EXPECT_NEAR(cloud.xyz[3 * i + 2], 2.2, 1e-3);
    }
  }
  EXPECT_GT(row_expected, 10);
  EXPECT_NEAR(row_hits, row_expected, 1);
  EXPECT_NEAR(col_hits, col_expected, 1);
}

// Depths of a wall facing the camera at `distance`, over `frames` renders.
std::vector<double> wall_depths(const SimulatorConfig& cfg, double distance, int frames, Rng& rng) {
  const DepthCamera camera(cfg);
  const Scene scene = room(10, 10, 5);
  std::vector<double> z;
  for (int f = 0; f < frames; ++f) {
    const RawCloud cloud = camera.render(scene, looking_along_x({10 - distance, 5, 2.5}), rng);
    for (std::size_t i = 0; i < cloud.size(); ++i) z.push_back(cloud.xyz[3 * i + 2]);
  }
  return z;
}

TEST(Simulator, DepthNoiseGrowsWithTheSquareOfRange) {
  // Noise-free every depth equals the distance (test above), so the sample mean and std of the
  // noisy depths estimate z and sigma(z) = 1.425e-3 z^2. With N = 4 * 19200 samples the std's
  // relative standard error is 1 / sqrt(2N) = 0.26 %, the mean's sigma / sqrt(N).
  SimulatorConfig cfg = exact_camera(160, 120);
  cfg.depth_noise = 1.425e-3;
  Rng rng(5);
  for (const double distance : {1.5, 4.0}) {
    const std::vector<double> z = wall_depths(cfg, distance, 4, rng);
    double mean = 0.0, var = 0.0;
    for (const double d : z) mean += d / static_cast<double>(z.size());
    for (const double d : z) var += (d - mean) * (d - mean) / static_cast<double>(z.size() - 1);
    const double sigma = 1.425e-3 * distance * distance;
    EXPECT_NEAR(std::sqrt(var), sigma, 0.015 * sigma) << "at " << distance << " m";
    EXPECT_NEAR(mean, distance, 5.0 * sigma / std::sqrt(static_cast<double>(z.size())));
    // Gaussian shape: P(|e| < sigma) = erf(1 / sqrt 2) = 0.6827, P(|e| < 2 sigma) = 0.9545
    // (binomial standard errors 0.0017 and 0.0008).
    double within1 = 0.0, within2 = 0.0;
    for (const double d : z) {
      within1 += std::abs(d - distance) < sigma;
      within2 += std::abs(d - distance) < 2.0 * sigma;
    }
    EXPECT_NEAR(within1 / static_cast<double>(z.size()), std::erf(M_SQRT1_2), 0.008);
    EXPECT_NEAR(within2 / static_cast<double>(z.size()), std::erf(M_SQRT2), 0.004);
  }
}

TEST(Simulator, ColourNoiseHasTheConfiguredSpread) {
  // Each channel is round(c + N(0, s^2)); rounding adds a uniform error of variance 1/12, so the
  // sample std is sqrt(s^2 + 1/12) (the wall colour 200 is far from the clamps at 0 and 255).
  SimulatorConfig cfg = exact_camera(160, 120);
  cfg.colour_noise = 3.0;
  const DepthCamera camera(cfg);
  Rng rng(9);
  const RawCloud cloud = camera.render(room(10, 10, 5), looking_along_x({8, 5, 2.5}), rng);
  double mean = 0.0, var = 0.0;
  const auto n = static_cast<double>(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) mean += cloud.rgb[3 * i] / n;
  for (std::size_t i = 0; i < cloud.size(); ++i) var += std::pow(cloud.rgb[3 * i] - mean, 2) / n;
  EXPECT_NEAR(mean, 200.0, 0.1);
  EXPECT_NEAR(std::sqrt(var), std::sqrt(9.0 + 1.0 / 12.0), 0.05);
}

TEST(Simulator, RangeLimitsGiveNaN) {
  // Wall at 2 m: with max_range 1.9 every pixel is invalid; with min_range 2.1 too; points
  // are NaN in all three coordinates, never partly.
  for (const auto& [lo, hi] : {std::pair{0.0, 1.9}, std::pair{2.1, 5.0}}) {
    SimulatorConfig cfg = exact_camera(16, 12);
    cfg.min_range = lo;
    cfg.max_range = hi;
    const DepthCamera camera(cfg);
    Rng rng(1);
    const RawCloud cloud = camera.render(room(8, 6, 2.5), looking_along_x({6, 3, 1.25}), rng);
    for (const float c : cloud.xyz) ASSERT_TRUE(std::isnan(c));
  }
}

TEST(Simulator, DoorLetsRaysIntoTheNextRoom) {
  // Two 4 m rooms joined by a door in x = 4 around the camera's line of sight: the centre ray
  // passes the door and meets the far wall x = 8 at depth 6; with the door removed, at 2.
  SimulatorConfig cfg = exact_camera(16, 12);
  const DepthCamera camera(cfg);
  Scene scene({1, 1, 1}, {2, 2, 2}, {3, 3, 3});
  scene.add_room(Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(4, 6, 2.5)));
  scene.add_room(Eigen::AlignedBox3d(Eigen::Vector3d(4, 0, 0), Eigen::Vector3d(8, 6, 2.5)));
  const Scene closed = scene;
  scene.add_door(Eigen::AlignedBox3d(Eigen::Vector3d(4, 2.5, 0), Eigen::Vector3d(4, 3.5, 2)));
  const Eigen::Vector3d eye(2, 3, 1.25);
  EXPECT_NEAR(scene.cast(eye, Eigen::Vector3d::UnitX()).t, 6.0, 1e-12);
  EXPECT_NEAR(closed.cast(eye, Eigen::Vector3d::UnitX()).t, 2.0, 1e-12);
  Rng rng(1);
  const RawCloud cloud = camera.render(scene, looking_along_x(eye), rng);
  const std::size_t centre = 6 * 16 + 8;
  EXPECT_NEAR(cloud.xyz[3 * centre + 2], 6.0, 1e-5);
}

TEST(Simulator, OutsideEveryRoomOnlyObjectsAreSeen) {
  // Documented fallback: the structure is seen from inside only; from outside every ray misses
  // it, so a view with no object is all NaN, and never crashes.
  const DepthCamera camera(exact_camera(16, 12));
  Rng rng(1);
  const RawCloud cloud = camera.render(room(8, 6, 2.5), looking_along_x({-5, 3, 1}), rng);
  for (const float c : cloud.xyz) ASSERT_TRUE(std::isnan(c));
}

}  // namespace
}  // namespace signature_slam
