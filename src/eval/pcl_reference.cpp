// The plain PCL chain (pcl_reference.hpp): stock PCL classes with their default settings.
// PCL's templates are instantiated here rather than taken precompiled from the PCL libraries:
// under AddressSanitizer Eigen allocates with its own aligned malloc while the PCL binaries use
// plain malloc, and an Eigen buffer allocated on one side and freed on the other aborts (CI's
// sanitizer build). Compiled here, allocation and release match.
// GCC's -Wmaybe-uninitialized misfires inside PCL's plane-model templates compiled at -O3.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#define PCL_NO_PRECOMPILE
#include "eval/pcl_reference.hpp"

#include <pcl/ModelCoefficients.h>
#include <pcl/features/fpfh_omp.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/filters/filter.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>

#include "signature_slam/features/features.hpp"

namespace signature_slam::pcl_reference {
namespace {

using CloudRGB = pcl::PointCloud<pcl::PointXYZRGB>;
using CloudXYZ = pcl::PointCloud<pcl::PointXYZ>;

CloudRGB::Ptr to_pcl(const RawCloud& cloud) {
  auto out = pcl::make_shared<CloudRGB>();
  out->width = cloud.width;
  out->height = cloud.height;
  out->is_dense = false;
  out->resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    auto& p = (*out)[i];
    p.x = cloud.xyz[3 * i];
    p.y = cloud.xyz[3 * i + 1];
    p.z = cloud.xyz[3 * i + 2];
    if (cloud.has_colour()) {
      p.r = cloud.rgb[3 * i];
      p.g = cloud.rgb[3 * i + 1];
      p.b = cloud.rgb[3 * i + 2];
    }
  }
  return out;
}

CloudXYZ::Ptr to_pcl(const features::PointsF& points) {
  auto out = pcl::make_shared<CloudXYZ>();
  out->resize(static_cast<std::size_t>(points.rows()));
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    (*out)[static_cast<std::size_t>(i)] = pcl::PointXYZ(points(i, 0), points(i, 1), points(i, 2));
  }
  return out;
}

CloudRGB::Ptr downsample(const RawCloud& cloud, double leaf) {
  CloudRGB::Ptr input = to_pcl(cloud);
  auto finite = pcl::make_shared<CloudRGB>();
  pcl::Indices kept;
  pcl::removeNaNFromPointCloud(*input, *finite, kept);
  auto out = pcl::make_shared<CloudRGB>();
  pcl::VoxelGrid<pcl::PointXYZRGB> grid;
  const auto l = static_cast<float>(leaf);
  grid.setLeafSize(l, l, l);
  grid.setInputCloud(finite);
  grid.filter(*out);
  return out;
}

}  // namespace

struct VoxelGridPeer::Impl {
  CloudRGB::Ptr cloud;
};

VoxelGridPeer::VoxelGridPeer(const RawCloud& cloud) : impl_(std::make_unique<Impl>()) {
  impl_->cloud = to_pcl(cloud);
}

VoxelGridPeer::~VoxelGridPeer() = default;

std::size_t VoxelGridPeer::filter(double leaf) const {
  CloudRGB out;
  pcl::VoxelGrid<pcl::PointXYZRGB> grid;
  const auto l = static_cast<float>(leaf);
  grid.setLeafSize(l, l, l);
  grid.setInputCloud(impl_->cloud);
  grid.filter(out);
  return out.size();
}

namespace {

template <class PointT>
pcl::PointCloud<pcl::Normal>::Ptr pcl_normals(const typename pcl::PointCloud<PointT>::Ptr& cloud,
                                              double radius, int threads) {
  pcl::NormalEstimationOMP<PointT, pcl::Normal> ne(static_cast<unsigned>(threads));
  ne.setInputCloud(cloud);
  ne.setSearchMethod(pcl::make_shared<pcl::search::KdTree<PointT>>());
  ne.setRadiusSearch(radius);
  auto out = pcl::make_shared<pcl::PointCloud<pcl::Normal>>();
  ne.compute(*out);
  return out;
}

template <class PointT>
pcl::PointCloud<pcl::FPFHSignature33>::Ptr pcl_fpfh(
    const typename pcl::PointCloud<PointT>::Ptr& cloud,
    const pcl::PointCloud<pcl::Normal>::Ptr& normals, double radius, int threads) {
  pcl::FPFHEstimationOMP<PointT, pcl::Normal, pcl::FPFHSignature33> fe(
      static_cast<unsigned>(threads));
  fe.setInputCloud(cloud);
  fe.setInputNormals(normals);
  fe.setSearchMethod(pcl::make_shared<pcl::search::KdTree<PointT>>());
  fe.setRadiusSearch(radius);
  auto out = pcl::make_shared<pcl::PointCloud<pcl::FPFHSignature33>>();
  fe.compute(*out);
  return out;
}

}  // namespace

features::PointsF voxel_grid(const RawCloud& cloud, double leaf, std::vector<std::uint8_t>& rgb) {
  const CloudRGB::Ptr out = downsample(cloud, leaf);
  features::PointsF points(static_cast<Eigen::Index>(out->size()), 3);
  rgb.clear();
  for (std::size_t i = 0; i < out->size(); ++i) {
    const auto& p = (*out)[i];
    points.row(static_cast<Eigen::Index>(i)) << p.x, p.y, p.z;
    if (cloud.has_colour()) rgb.insert(rgb.end(), {p.r, p.g, p.b});
  }
  return points;
}

features::PointsF normals(const features::PointsF& points, double radius, int threads) {
  const auto out = pcl_normals<pcl::PointXYZ>(to_pcl(points), radius, threads);
  features::PointsF result(points.rows(), 3);
  for (std::size_t i = 0; i < out->size(); ++i) {
    const auto& n = (*out)[i];
    result.row(static_cast<Eigen::Index>(i)) << n.normal_x, n.normal_y, n.normal_z;
  }
  return result;
}

Fpfh fpfh(const features::PointsF& points, const features::PointsF& normals, double radius,
          int threads) {
  auto cloud_normals = pcl::make_shared<pcl::PointCloud<pcl::Normal>>();
  cloud_normals->resize(static_cast<std::size_t>(normals.rows()));
  for (Eigen::Index i = 0; i < normals.rows(); ++i) {
    (*cloud_normals)[static_cast<std::size_t>(i)] =
        pcl::Normal(normals(i, 0), normals(i, 1), normals(i, 2));
  }
  const auto out = pcl_fpfh<pcl::PointXYZ>(to_pcl(points), cloud_normals, radius, threads);
  Fpfh result(points.rows(), 33);
  for (std::size_t i = 0; i < out->size(); ++i) {
    for (int b = 0; b < 33; ++b) result(static_cast<Eigen::Index>(i), b) = (*out)[i].histogram[b];
  }
  return result;
}

std::vector<std::uint8_t> outlier_filter(const features::PointsF& points, int mean_k,
                                         double stddev) {
  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
  sor.setInputCloud(to_pcl(points));
  sor.setMeanK(mean_k);
  sor.setStddevMulThresh(stddev);
  pcl::Indices kept;
  sor.filter(kept);
  std::vector<std::uint8_t> out(static_cast<std::size_t>(points.rows()), 0);
  for (const auto i : kept) out[static_cast<std::size_t>(i)] = 1;
  return out;
}

Eigen::Vector4f plane(const features::PointsF& points, double distance, int iterations,
                      std::vector<std::uint8_t>& inlier) {
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(distance);
  seg.setMaxIterations(iterations);
  seg.setInputCloud(to_pcl(points));
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  seg.segment(inliers, coefficients);
  inlier.assign(static_cast<std::size_t>(points.rows()), 0);
  for (const auto i : inliers.indices) inlier[static_cast<std::size_t>(i)] = 1;
  const Eigen::Vector4f model(coefficients.values.data());
  return model / model.head<3>().norm();
}

std::vector<std::vector<int>> k_nearest(const features::PointsF& points, int k) {
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  const CloudXYZ::Ptr cloud = to_pcl(points);
  tree.setInputCloud(cloud);
  std::vector<std::vector<int>> out(cloud->size());
  std::vector<float> dists;
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    pcl::Indices nn;
    tree.nearestKSearch((*cloud)[i], k, nn, dists);
    out[i].assign(nn.begin(), nn.end());
  }
  return out;
}

std::size_t chain(const RawCloud& cloud, double leaf, double normal_radius, double fpfh_radius,
                  int k, int threads) {
  const CloudRGB::Ptr points = downsample(cloud, leaf);
  const auto cloud_normals = pcl_normals<pcl::PointXYZRGB>(points, normal_radius, threads);
  const auto signatures = pcl_fpfh<pcl::PointXYZRGB>(points, cloud_normals, fpfh_radius, threads);
  pcl::KdTreeFLANN<pcl::PointXYZRGB> tree;
  tree.setInputCloud(points);
  ColourCounts counts = ColourCounts::Zero(static_cast<Eigen::Index>(points->size()), kColourBins);
  pcl::Indices nn;
  std::vector<float> dists;
  for (std::size_t i = 0; i < points->size(); ++i) {
    tree.nearestKSearch((*points)[i], k, nn, dists);
    for (const auto q : nn) {
      const auto& p = (*points)[static_cast<std::size_t>(q)];
      ++counts(static_cast<Eigen::Index>(i), colour_bin(p.r, p.g, p.b));
    }
  }
  return std::min(signatures->size(), static_cast<std::size_t>(counts.rows()));
}

}  // namespace signature_slam::pcl_reference
