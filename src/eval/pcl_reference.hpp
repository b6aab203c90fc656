// The plain PCL chain that the feature stages replace, as the yardstick of the tests (each
// replaced stage is checked against it on real data) and of bench_features (its case 1).
// No PCL in this header; the implementation calls PCL directly with its stock classes.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "features/stages.hpp"
#include "signature_slam/common/types.hpp"

namespace signature_slam::pcl_reference {

/// removeNaNFromPointCloud then pcl::VoxelGrid (downsample_all_data): centroids and, with colour,
/// mean colours (3 bytes per point).
features::PointsF voxel_grid(const RawCloud& cloud, double leaf, std::vector<std::uint8_t>& rgb);

/// pcl::VoxelGrid<pcl::PointXYZRGB> (the same leaf on every axis, colours averaged) on a cloud as
/// it comes, organised and with its NaN (VoxelGrid skips non-finite points itself), converted to
/// a PCL cloud once at construction: the peer that bench_pipeline times beside the pipeline.
class VoxelGridPeer {
 public:
  explicit VoxelGridPeer(const RawCloud& cloud);
  ~VoxelGridPeer();
  VoxelGridPeer(const VoxelGridPeer&) = delete;
  VoxelGridPeer& operator=(const VoxelGridPeer&) = delete;

  /// Runs the filter; returns the number of occupied voxels.
  std::size_t filter(double leaf) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// pcl::NormalEstimationOMP with a radius search (viewpoint at the origin); NaN rows where PCL
/// finds no normal.
features::PointsF normals(const features::PointsF& points, double radius, int threads);

/// Row-major N x 33 FPFH signatures (three 11-bin sub-histograms, each summing to 100).
using Fpfh = Eigen::Matrix<float, Eigen::Dynamic, 33, Eigen::RowMajor>;

/// pcl::FPFHEstimationOMP with a radius search over `points` and their `normals`.
Fpfh fpfh(const features::PointsF& points, const features::PointsF& normals, double radius,
          int threads);

/// pcl::StatisticalOutlierRemoval (mean distance to `mean_k` neighbours beyond mean + `stddev`
/// standard deviations): 1 for each point it keeps.
std::vector<std::uint8_t> outlier_filter(const features::PointsF& points, int mean_k,
                                         double stddev);

/// pcl::SACSegmentation (plane model, RANSAC of `iterations`, inliers within `distance` m, the
/// least-squares refit): the plane (n, d), |n| = 1, and 1 for each of its inliers.
Eigen::Vector4f plane(const features::PointsF& points, double distance, int iterations,
                      std::vector<std::uint8_t>& inlier);

/// pcl::KdTreeFLANN::nearestKSearch: the k nearest points of every point (itself included).
std::vector<std::vector<int>> k_nearest(const features::PointsF& points, int k);

/// The whole plain chain (case 1 of bench_features): removeNaN -> VoxelGrid(leaf) ->
/// NormalEstimationOMP(normal_radius) -> FPFHEstimationOMP(fpfh_radius) -> k-NN colour lookup
/// (colour_bin of the k nearest, counted). Returns the number of output points.
std::size_t chain(const RawCloud& cloud, double leaf, double normal_radius, double fpfh_radius,
                  int k, int threads);

}  // namespace signature_slam::pcl_reference
