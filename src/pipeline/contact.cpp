// Contact of two clusters in the frame's voxel grid (contact.hpp).
#include "pipeline/contact.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace signature_slam::contact {
namespace {

using Ijk = std::array<long, 3>;

// The voxels of a cluster's rows, sorted and unique.
std::vector<Ijk> voxels_of(const Observations& obs, const ClusterSummary& c,
                           const Eigen::Isometry3d& T_sensor_map, double leaf) {
  std::vector<Ijk> out;
  out.reserve(c.point_indices.size());
  for (const std::uint32_t row : c.point_indices) {
    const Eigen::Vector3d p =
        T_sensor_map * obs.positions.row(static_cast<Eigen::Index>(row)).transpose();
    out.push_back({static_cast<long>(std::floor(p.x() / leaf)),
                   static_cast<long>(std::floor(p.y() / leaf)),
                   static_cast<long>(std::floor(p.z() / leaf))});
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace

bool touching(const Observations& obs, const ClusterSummary& a, const ClusterSummary& b,
              const Eigen::Isometry3d& T_sensor_map, double leaf) {
  const std::vector<Ijk> va = voxels_of(obs, a, T_sensor_map, leaf);
  const std::vector<Ijk> vb = voxels_of(obs, b, T_sensor_map, leaf);
  const std::vector<Ijk>& few = va.size() <= vb.size() ? va : vb;
  const std::vector<Ijk>& many = va.size() <= vb.size() ? vb : va;
  for (const Ijk& v : few) {
    for (long dx = -1; dx <= 1; ++dx) {
      for (long dy = -1; dy <= 1; ++dy) {
        for (long dz = -1; dz <= 1; ++dz) {
          if (std::binary_search(many.begin(), many.end(), Ijk{v[0] + dx, v[1] + dy, v[2] + dz})) {
            return true;
          }
        }
      }
    }
  }
  return false;
}

}  // namespace signature_slam::contact
