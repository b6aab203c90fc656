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

#include <algorithm>
#include <cmath>
#include <limits>

#include "features/stages.hpp"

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

std::vector<Eigen::Vector4f> remove_planes(const PointsF& points, std::vector<std::uint8_t>& keep,
                                           int count, double distance, int iterations,
                                           int min_points, std::size_t& removed) {
  removed = 0;
  std::vector<Eigen::Vector4f> planes;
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
    Eigen::Vector4f model(coefficients.values.data());
    planes.push_back(model / model.head<3>().norm());
  }
  return planes;
}

std::size_t restore_plane_contacts(const PointsF& points,
                                   const std::vector<Eigen::Vector4f>& planes,
                                   const std::vector<std::uint8_t>& keep_before,
                                   std::vector<std::uint8_t>& keep, double distance,
                                   double min_height, double radius) {
  const auto height = [&](std::uint32_t p) {
    float h = std::numeric_limits<float>::infinity();
    for (const Eigen::Vector4f& plane : planes) {
      h = std::min(h, std::abs(points.row(p).dot(plane.head<3>()) + plane[3]));
    }
    return h;
  };
  const auto reach = static_cast<float>(distance + radius);
  std::vector<std::uint32_t> rows;   // candidates and anchors
  std::vector<std::uint8_t> anchor;  // per entry of rows: an object point (else a candidate)
  for (std::uint32_t p = 0; p < keep.size(); ++p) {
    if (keep_before[p] == 0) continue;
    const float h = height(p);
    const bool candidate = keep[p] == 0 && h > min_height;
    const bool is_anchor = keep[p] != 0 && h > 2.0f * static_cast<float>(distance) && h < reach;
    if (!candidate && !is_anchor) continue;
    rows.push_back(p);
    anchor.push_back(is_anchor ? 1 : 0);
  }
  PointsF subset(static_cast<Eigen::Index>(rows.size()), 3);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    subset.row(static_cast<Eigen::Index>(i)) = points.row(rows[i]);
  }
  const PointGrid grid(subset, static_cast<float>(radius));
  const Neighbourhoods nb = grid.radius_neighbours(static_cast<float>(radius), 1);
  std::size_t restored = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (anchor[i] != 0) continue;
    for (std::size_t j = nb.begin[i]; j < nb.end[i]; ++j) {
      if (anchor[nb.index[j]] == 0) continue;
      keep[rows[i]] = 1;
      ++restored;
      break;
    }
  }
  return restored;
}

}  // namespace signature_slam::features
