// TUM trajectory files: exact round trips, the real TUM RGB-D files, and malformed lines
// reported with file and line.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "common/test_data.hpp"
#include "signature_slam/io/trajectory_io.hpp"

namespace signature_slam {
namespace {

Trajectory random_trajectory(std::size_t n, Rng& rng) {
  std::uniform_real_distribution<double> uniform(-10.0, 10.0);
  std::uniform_int_distribution<StampNs> gap(1, 2000000000);
  Trajectory out;
  StampNs stamp = 1305031098123456789;  // an epoch-sized stamp with all nine decimals used
  for (std::size_t i = 0; i < n; ++i) {
    StampedPose p;
    p.stamp_ns = stamp;
    stamp += gap(rng);
    p.pose.translation() = Eigen::Vector3d(uniform(rng), uniform(rng), uniform(rng));
    p.pose.linear() = Eigen::Quaterniond(uniform(rng), uniform(rng), uniform(rng), uniform(rng))
                          .normalized()
                          .toRotationMatrix();
    out.push_back(p);
  }
  return out;
}

std::string error_of(const std::string& text) {
  std::istringstream in(text);
  try {
    read_tum(in, "traj.txt");
  } catch (const TrajectoryFormatError& e) {
    return e.what();
  }
  return "";
}

TEST(TrajectoryIo, RoundTripKeepsStampsExactlyAndPosesToRounding) {
  // Stamps are integers written as exact decimals; 17 significant digits reproduce a double, so
  // translations come back bit for bit and rotations up to the quaternion conversion (~1e-15).
  Rng rng(3);
  const Trajectory original = random_trajectory(200, rng);
  std::stringstream text;
  write_tum(text, original);
  const Trajectory back = read_tum(text, "memory");
  ASSERT_EQ(back.size(), original.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].stamp_ns, original[i].stamp_ns);
    EXPECT_EQ(back[i].pose.translation(), original[i].pose.translation());
    EXPECT_TRUE(back[i].pose.linear().isApprox(original[i].pose.linear(), 1e-13));
  }
}

TEST(TrajectoryIo, FileRoundTripAndMissingFile) {
  Rng rng(4);
  const Trajectory original = random_trajectory(5, rng);
  const std::string path = ::testing::TempDir() + "/traj_test.txt";
  write_tum(path, original);
  EXPECT_EQ(read_tum(path).size(), 5u);
  std::remove(path.c_str());
  try {
    read_tum("/nonexistent/traj.txt");
    FAIL() << "no exception";
  } catch (const TrajectoryFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/traj.txt"), std::string::npos);
  }
  EXPECT_THROW(write_tum("/nonexistent/dir/traj.txt", original), std::runtime_error);
}

TEST(TrajectoryIo, ReadsTheRealTumFiles) {
  // Every non-comment line of the TUM RGB-D files is a pose (counted here independently), and
  // the first pose of freiburg1_xyz's ground truth is the file's line 4:
  // "1305031098.6659 1.3563 0.6305 1.6380 0.6132 0.5962 -0.3311 -0.3986".
  for (const char* name : {"freiburg1_xyz-groundtruth.txt", "freiburg1_xyz-rgbdslam.txt",
                           "fr2_desk_groundtruth.txt", "fr2_desk_ORB.txt"}) {
    const std::string path = test::data_file(std::string("tum_groundtruth/") + name);
    std::ifstream in(path);
    std::size_t lines = 0;
    for (std::string line; std::getline(in, line);) lines += !line.empty() && line[0] != '#';
    EXPECT_EQ(read_tum(path).size(), lines) << name;
  }
  const Trajectory gt = read_tum(test::data_file("tum_groundtruth/freiburg1_xyz-groundtruth.txt"));
  EXPECT_EQ(gt.front().stamp_ns, 1305031098665900000);
  EXPECT_TRUE(gt.front().pose.translation().isApprox(Eigen::Vector3d(1.3563, 0.6305, 1.6380)));
  const Eigen::Quaterniond q(-0.3986, 0.6132, 0.5962, -0.3311);
  EXPECT_TRUE(Eigen::Quaterniond(gt.front().pose.linear()).isApprox(q.normalized(), 1e-9) ||
              Eigen::Quaterniond(gt.front().pose.linear())
                  .coeffs()
                  .isApprox(-q.normalized().coeffs(), 1e-9));
}

TEST(TrajectoryIo, StampsFormatAsExactDecimalSeconds) {
  EXPECT_EQ(format_stamp(1305031102160407000), "1305031102.160407000");
  EXPECT_EQ(format_stamp(7), "0.000000007");
  EXPECT_EQ(format_stamp(-1500000000), "-1.500000000");
}

TEST(TrajectoryIo, CommentsBlankLinesAndCrLfAreAccepted) {
  std::istringstream in(
      "# header\n\n  \n1 0 0 0 0 0 0 1\r\n  # indented comment\n2.5 1 2 3 0 0 0 1\n");
  const Trajectory t = read_tum(in, "memory");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[1].stamp_ns, 2500000000);
  EXPECT_EQ(t[1].pose.translation(), Eigen::Vector3d(1, 2, 3));
}

TEST(TrajectoryIo, MalformedLinesNameFileAndLine) {
  const std::pair<const char*, const char*> cases[] = {
      {"# c\n1 0 0 0 0 0 1\n", "traj.txt:2: expected 8 fields"},
      {"1 0 0 0 0 0 0 1 9\n", "traj.txt:1: expected 8 fields"},
      {"1 0 x 0 0 0 0 1\n", "traj.txt:1: field 3 'x' is not a number"},
      {"1 0 0 0 0 0 0 1e\n", "traj.txt:1: field 8 '1e' is not a number"},
      {"1 inf 0 0 0 0 0 1\n", "traj.txt:1: field 2 is not finite"},
      {"1 0 0 0 0 0 0 nan\n", "traj.txt:1: field 8 is not finite"},
      {"1 0 0 0 0 0 0 0.5\n", "traj.txt:1: quaternion norm 0.5"},
      {"abc 0 0 0 0 0 0 1\n", "traj.txt:1: time stamp 'abc'"},
      {"1e9 0 0 0 0 0 0 1\n", "traj.txt:1: time stamp '1e9'"},
      {"1.0000000001 0 0 0 0 0 0 1\n", "traj.txt:1: time stamp '1.0000000001' is finer than 1 ns"},
      {"9223372036 0 0 0 0 0 0 1\n", "traj.txt:1: time stamp '9223372036' is out of range"},
      {"1305031102160407000 0 0 0 0 0 0 1\n", "nanoseconds? TUM stamps are seconds"},
      {"1 2e9 0 0 0 0 0 1\n", "traj.txt:1: field 2 (2e+09) is beyond 1e+09 m"},
      {"2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n", "traj.txt:2: time stamp 1.000000000 is before"},
  };
  for (const auto& [text, expected] : cases)
    EXPECT_NE(error_of(text).find(expected), std::string::npos)
        << "'" << text << "' gave '" << error_of(text) << "'";
  EXPECT_EQ(error_of("1.000000000 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n"), "");
  // The largest stamps int64 nanoseconds hold, and leading zeros, are read exactly.
  std::istringstream edge("9223372035.999999999 0 0 0 0 0 0 1\n-9223372035.5 0 0 0 0 0 0 1\n");
  EXPECT_THROW(read_tum(edge, "edge"), TrajectoryFormatError);  // second is before the first
  std::istringstream largest(
      "-9223372035.5 0 0 0 0 0 0 1\n0009223372035.999999999 0 0 0 0 0 0 1\n");
  const Trajectory t = read_tum(largest, "largest");
  EXPECT_EQ(t[0].stamp_ns, -9223372035500000000);
  EXPECT_EQ(t[1].stamp_ns, 9223372035999999999);
}

}  // namespace
}  // namespace signature_slam
