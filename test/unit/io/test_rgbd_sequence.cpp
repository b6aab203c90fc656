// The slambook folder: poses parsed, frames back-projected, and the poses make the frames agree
// (a static dining room: points of frame 1 and frame 2 in the world frame overlap).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "common/test_data.hpp"
#include "signature_slam/io/rgbd_sequence.hpp"

namespace signature_slam {
namespace {

std::string folder() {
  return std::filesystem::path(test::data_file("slambook_joinmap/pose.txt")).parent_path();
}

TEST(RgbdSequence, ReadsPosesAndFrames) {
  const RgbdSequence sequence(folder());
  ASSERT_EQ(sequence.size(), 5u);
  const RgbdFrame first = sequence.frame(0);
  EXPECT_EQ(first.cloud.width, 640u);
  EXPECT_EQ(first.cloud.height, 480u);
  EXPECT_TRUE(first.cloud.has_colour());
  // pose.txt line 1: t = (-0.228993, 0.00645704, 0.0287837).
  EXPECT_NEAR(first.T_world_camera.translation().x(), -0.228993, 1e-9);
  // The camera moves about 2 m over the sequence (data README).
  const double travelled =
      (sequence.frame(4).T_world_camera.translation() - first.T_world_camera.translation()).norm();
  EXPECT_GT(travelled, 1.5);
  EXPECT_LT(travelled, 2.5);
}

// Every `stride`-th finite point of the frame, pushed through `T_world_camera`.
std::vector<Eigen::Vector3d> world_points(const RgbdFrame& frame, const Eigen::Isometry3d& T,
                                          std::size_t stride) {
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < frame.cloud.size(); i += stride) {
    const float* p = &frame.cloud.xyz[3 * i];
    if (std::isfinite(p[2])) out.push_back(T * Eigen::Vector3d(p[0], p[1], p[2]));
  }
  return out;
}

// The first quartile of the distances from each query to its nearest reference point.
double quartile_nearest(const std::vector<Eigen::Vector3d>& queries,
                        const std::vector<Eigen::Vector3d>& reference) {
  std::vector<double> nearest;
  for (const auto& q : queries) {
    double best = 1e9;
    for (const auto& r : reference) best = std::min(best, (q - r).squaredNorm());
    nearest.push_back(std::sqrt(best));
  }
  std::nth_element(nearest.begin(), nearest.begin() + nearest.size() / 4, nearest.end());
  return nearest[nearest.size() / 4];
}

TEST(RgbdSequence, PosesRegisterConsecutiveFrames) {
  // A static dining room seen from two poses 0.5 m apart. Frame 2 sees much that frame 1 does
  // not, so compare the best-overlapping quarter: with camera-to-world poses, a quarter of frame
  // 2's points land within a few cm of frame 1's surfaces (measured independently with numpy and
  // a k-d tree: 0.040 m); the inverse convention puts that quartile at 0.86 m.
  const RgbdSequence sequence(folder());
  const RgbdFrame a = sequence.frame(0);
  const RgbdFrame b = sequence.frame(1);
  const auto reference = world_points(a, a.T_world_camera, 37);
  const double right = quartile_nearest(world_points(b, b.T_world_camera, 997), reference);
  const double wrong =
      quartile_nearest(world_points(b, b.T_world_camera.inverse(), 997), reference);
  EXPECT_LT(right, 0.06);
  EXPECT_GT(wrong, 0.5);
}

TEST(RgbdSequence, MalformedPoseNamesTheLine) {
  const std::string dir = ::testing::TempDir() + "/bad_sequence";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/pose.txt") << "0 0 0 0 0 0 1\n0 0 0 0 0\n";
  try {
    RgbdSequence sequence(dir);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("pose.txt:2"), std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace signature_slam
