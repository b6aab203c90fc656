// The optional PCL filters of the feature pipeline (thesis Figure 10: "Stat removal", "RANSAC"):
// statistical outlier removal and removal of dominant planes (floor, walls, table top).
// PCL's templates are instantiated here rather than taken precompiled from the PCL libraries:
// under AddressSanitizer Eigen allocates with its own aligned malloc while the PCL binaries use
// plain malloc, and an Eigen buffer allocated on one side and freed on the other aborts (CI's
// sanitizer build). Compiled here, allocation and release match.
// GCC's -Wmaybe-uninitialized misfires inside PCL's plane-model templates compiled at -O3.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#define PCL_NO_PRECOMPILE
#include <pcl/ModelCoefficients.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include "signature_slam/feature_stages.hpp"

namespace signature_slam::features {
namespace {

// The kept points as a PCL cloud, and the point index of each of its rows.
pcl::PointCloud<pcl::PointXYZ>::Ptr kept_cloud(const PointsF& points,
                                               const std::vector<std::uint8_t>& keep,
                                               std::vector<std::uint32_t>& rows) {
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  rows.clear();
  for (std::uint32_t p = 0; p < keep.size(); ++p) {
    if (keep[p] == 0) continue;
    cloud->push_back(pcl::PointXYZ(points(p, 0), points(p, 1), points(p, 2)));
    rows.push_back(p);
  }
  return cloud;
}

}  // namespace

std::size_t remove_outliers(const PointsF& points, std::vector<std::uint8_t>& keep, int mean_k,
                            double stddev) {
  std::vector<std::uint32_t> rows;
  const auto cloud = kept_cloud(points, keep, rows);
  if (cloud->size() <= static_cast<std::size_t>(mean_k)) return 0;
  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
  sor.setInputCloud(cloud);
  sor.setMeanK(mean_k);
  sor.setStddevMulThresh(stddev);
  pcl::Indices inliers;
  sor.filter(inliers);
  std::vector<std::uint8_t> inlier(rows.size(), 0);
  for (const auto i : inliers) inlier[static_cast<std::size_t>(i)] = 1;
  std::size_t removed = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (inlier[r] == 0) {
      keep[rows[r]] = 0;
      ++removed;
    }
  }
  return removed;
}

std::size_t remove_planes(const PointsF& points, std::vector<std::uint8_t>& keep, int count,
                          double distance, int iterations, int min_points, std::size_t& removed) {
  removed = 0;
  std::size_t planes = 0;
  for (int plane = 0; plane < count; ++plane) {
    std::vector<std::uint32_t> rows;
    const auto cloud = kept_cloud(points, keep, rows);
    if (cloud->size() < static_cast<std::size_t>(min_points)) break;
    pcl::SACSegmentation<pcl::PointXYZ> seg;
    seg.setModelType(pcl::SACMODEL_PLANE);
    seg.setMethodType(pcl::SAC_RANSAC);
    seg.setDistanceThreshold(distance);
    seg.setMaxIterations(iterations);
    seg.setInputCloud(cloud);
    pcl::PointIndices inliers;
    pcl::ModelCoefficients coefficients;
    seg.segment(inliers, coefficients);
    if (inliers.indices.size() < static_cast<std::size_t>(min_points)) break;
    for (const auto i : inliers.indices) keep[rows[static_cast<std::size_t>(i)]] = 0;
    removed += inliers.indices.size();
    ++planes;
  }
  return planes;
}

}  // namespace signature_slam::features
