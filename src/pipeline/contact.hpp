// Whether two clusters of a frame touch (docs/model.md section 6, step 3): some voxel of one is
// one of the 26 neighbours of a voxel of the other in the frame's own voxel grid, so no empty
// voxel lies between them. The grid is that of the features' voxel stage: edge `leaf` in the
// sensor frame, each row a voxel's mean, which lies inside its voxel.
#pragma once

#include <Eigen/Geometry>

#include "signature_slam/common/types.hpp"

namespace signature_slam::contact {

/// Whether clusters `a` and `b` (rows of `obs`, map frame) touch in the voxel grid of edge
/// `leaf` (m) in the sensor frame, `T_sensor_map` taking map coordinates to it.
bool touching(const Observations& obs, const ClusterSummary& a, const ClusterSummary& b,
              const Eigen::Isometry3d& T_sensor_map, double leaf);

}  // namespace signature_slam::contact
