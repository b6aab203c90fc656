// The plain PCL chain that the feature stages replace, as the yardstick of the tests (each
// replaced stage is checked against it on real data) and of bench_features (its case 1).
// No PCL in this header; the implementation calls PCL directly with its stock classes.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "features/stages.hpp"
#include "signature_slam/common/types.hpp"

namespace signature_slam::pcl_reference {

/// removeNaNFromPointCloud then pcl::VoxelGrid (downsample_all_data): centroids and, with colour,
/// mean colours (3 bytes per point).
features::PointsF voxel_grid(const RawCloud& cloud, double leaf, std::vector<std::uint8_t>& rgb);

/// pcl::NormalEstimationOMP with a radius search (viewpoint at the origin); NaN rows where PCL
/// finds no normal.
features::PointsF normals(const features::PointsF& points, double radius, int threads);

/// pcl::FPFHEstimationOMP with a radius search over `points` and their `normals`.
features::Fpfh fpfh(const features::PointsF& points, const features::PointsF& normals,
                    double radius, int threads);

/// pcl::KdTreeFLANN::nearestKSearch: the k nearest points of every point (itself included).
std::vector<std::vector<int>> k_nearest(const features::PointsF& points, int k);

/// The whole plain chain (case 1 of bench_features): removeNaN -> VoxelGrid(leaf) ->
/// NormalEstimationOMP(normal_radius) -> FPFHEstimationOMP(fpfh_radius) -> k-NN colour lookup
/// (colour_bin of the k nearest, counted). Returns the number of output points.
std::size_t chain(const RawCloud& cloud, double leaf, double normal_radius, double fpfh_radius,
                  int k, int threads);

}  // namespace signature_slam::pcl_reference
