// PCL's label-free object segmentation, supervoxels then locally convex connected patches
// (pcl::SupervoxelClustering, pcl::LCCPSegmentation; Papon et al. CVPR 2013, Stein et al.
// CVPR 2014), as the peer that the segmentation stage is measured against (docs/model.md
// section 1b). No PCL in this header.
#pragma once

#include <cstdint>
#include <vector>

#include "signature_slam/common/types.hpp"

namespace signature_slam {

/// The settings of the peer, PCL's own example values for table-top Kinect scenes.
struct LccpParams {
  double voxel = 0.0075;              // m, octree voxel of the supervoxels
  double seed = 0.03;                 // m, supervoxel seed spacing
  double colour_importance = 0.0;     // weight of colour in the supervoxel distance
  double spatial_importance = 1.0;    // weight of position in the supervoxel distance
  double normal_importance = 4.0;     // weight of the normal in the supervoxel distance
  double concavity_tolerance = 10;    // deg, a concave connection below this still joins
  bool sanity_check = true;           // switch, LCCP's sanity criterion on singular connections
  bool smoothness_check = true;       // switch, LCCP's smoothness criterion
  double smoothness_threshold = 0.1;  // LCCP's smoothness threshold
  int k_factor = 0;                   // common neighbours required for a convex connection
  int min_segment_size = 0;           // supervoxels, smaller segments are merged into neighbours
};

/// One label per point of `cloud` (0 for a point with a non-finite coordinate or that no
/// supervoxel took; segments from 1). Runs on the finite points, unorganised.
std::vector<std::uint32_t> lccp_segment(const RawCloud& cloud, const LccpParams& params = {});

}  // namespace signature_slam
