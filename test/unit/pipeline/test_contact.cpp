// contact::touching on hand-placed voxel means: clusters touch when a voxel of one is one of the
// 26 neighbours of a voxel of the other (face, edge or corner), not across an empty voxel, and
// the grid is the sensor frame's whatever the map frame.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "pipeline/contact.hpp"

namespace signature_slam {
namespace {

constexpr double kLeaf = 0.03;  // m

// Voxel (i, j, k)'s centre in the sensor frame.
Eigen::Vector3d centre(int i, int j, int k) {
  return kLeaf * (Eigen::Vector3d(i, j, k) + Eigen::Vector3d::Constant(0.5));
}

struct Frame {
  Observations obs;
  std::vector<ClusterSummary> clusters;
  Eigen::Isometry3d T_map_sensor = Eigen::Isometry3d::Identity();

  // A cluster of the given voxels' centres, stored in the map frame.
  void add(const std::vector<Eigen::Vector3i>& voxels) {
    ClusterSummary c;
    for (const Eigen::Vector3i& v : voxels) {
      const Eigen::Index row = obs.positions.rows();
      obs.positions.conservativeResize(row + 1, 3);
      obs.positions.row(row) = (T_map_sensor * centre(v.x(), v.y(), v.z())).transpose();
      c.point_indices.push_back(static_cast<std::uint32_t>(row));
    }
    clusters.push_back(c);
  }
  bool touching(std::size_t a, std::size_t b) const {
    return contact::touching(obs, clusters[a], clusters[b], T_map_sensor.inverse(), kLeaf);
  }
};

TEST(Contact, NeighbouringVoxelsTouchAndAGapDoesNot) {
  Frame f;
  f.add({{0, 0, 30}, {1, 0, 30}});
  f.add({{2, 0, 30}, {3, 0, 30}});  // face neighbour of (1, 0, 30)
  f.add({{2, 1, 31}});              // corner neighbour of (1, 0, 30)
  f.add({{3, 3, 30}});              // two voxels from every voxel of cluster 0
  EXPECT_TRUE(f.touching(0, 1));
  EXPECT_TRUE(f.touching(1, 0));
  EXPECT_TRUE(f.touching(0, 2));
  EXPECT_FALSE(f.touching(0, 3));
}

TEST(Contact, TheGridIsTheSensorsWhateverTheMapFrame) {
  Frame f;
  f.T_map_sensor = Eigen::Translation3d(1.3, -0.7, 0.2) *
                   Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  f.add({{5, 5, 40}});
  f.add({{6, 6, 40}});  // edge neighbour
  f.add({{7, 5, 40}});  // one empty voxel between
  EXPECT_TRUE(f.touching(0, 1));
  EXPECT_FALSE(f.touching(0, 2));
}

TEST(Contact, NegativeIndicesAreFlooredNotTruncated) {
  // Voxels -1 and 0 along x are neighbours; -1 and 1 are not (truncation would merge -1 and 0).
  Frame f;
  f.add({{-1, 0, 30}});
  f.add({{0, 0, 30}});
  f.add({{1, 0, 30}});
  EXPECT_TRUE(f.touching(0, 1));
  EXPECT_FALSE(f.touching(0, 2));
}

}  // namespace
}  // namespace signature_slam
