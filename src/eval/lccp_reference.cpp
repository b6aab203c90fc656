// pcl::SupervoxelClustering then pcl::LCCPSegmentation on one cloud (lccp_reference.hpp).
// Templates instantiated here, as in pcl_reference.cpp (allocation under AddressSanitizer).
#define PCL_NO_PRECOMPILE
#include "signature_slam/eval/lccp_reference.hpp"

#include <pcl/point_types.h>
#include <pcl/segmentation/lccp_segmentation.h>
#include <pcl/segmentation/supervoxel_clustering.h>

#include <cmath>
#include <map>

namespace signature_slam {

std::vector<std::uint32_t> lccp_segment(const RawCloud& cloud, const LccpParams& params) {
  using Point = pcl::PointXYZRGBA;
  auto finite = pcl::make_shared<pcl::PointCloud<Point>>();
  std::vector<std::size_t> raw_of;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const float* p = &cloud.xyz[3 * i];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) continue;
    Point q;
    q.x = p[0];
    q.y = p[1];
    q.z = p[2];
    if (cloud.has_colour()) {
      q.r = cloud.rgb[3 * i];
      q.g = cloud.rgb[3 * i + 1];
      q.b = cloud.rgb[3 * i + 2];
    }
    q.a = 255;
    finite->push_back(q);
    raw_of.push_back(i);
  }
  std::vector<std::uint32_t> out(cloud.size(), 0);
  if (finite->empty()) return out;

  pcl::SupervoxelClustering<Point> supervoxels(static_cast<float>(params.voxel),
                                               static_cast<float>(params.seed));
  supervoxels.setInputCloud(finite);
  supervoxels.setColorImportance(static_cast<float>(params.colour_importance));
  supervoxels.setSpatialImportance(static_cast<float>(params.spatial_importance));
  supervoxels.setNormalImportance(static_cast<float>(params.normal_importance));
  std::map<std::uint32_t, pcl::Supervoxel<Point>::Ptr> clusters;
  supervoxels.extract(clusters);
  std::multimap<std::uint32_t, std::uint32_t> adjacency;
  supervoxels.getSupervoxelAdjacency(adjacency);

  pcl::LCCPSegmentation<Point> lccp;
  lccp.setConcavityToleranceThreshold(static_cast<float>(params.concavity_tolerance));
  lccp.setSanityCheck(params.sanity_check);
  lccp.setSmoothnessCheck(params.smoothness_check, static_cast<float>(params.voxel),
                          static_cast<float>(params.seed),
                          static_cast<float>(params.smoothness_threshold));
  lccp.setKFactor(static_cast<std::uint32_t>(params.k_factor));
  lccp.setMinSegmentSize(static_cast<std::uint32_t>(params.min_segment_size));
  lccp.setInputSupervoxels(clusters, adjacency);
  lccp.segment();
  pcl::PointCloud<pcl::PointXYZL>::Ptr labelled = supervoxels.getLabeledCloud();
  lccp.relabelCloud(*labelled);
  for (std::size_t i = 0; i < labelled->size(); ++i) out[raw_of[i]] = (*labelled)[i].label;
  return out;
}

}  // namespace signature_slam
