// The stages of FeatureExtractor (features.hpp), callable one by one so that tests can check
// each against PCL on real data and against closed forms. No PCL in this header.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "signature_slam/common/types.hpp"

namespace signature_slam::features {

/// Row-major N x 3 single-precision points or normals (sensor frame).
using PointsF = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;
constexpr int kFpfhBins = 11;  // bins per FPFH sub-histogram (PCL's FPFHSignature33)

struct VoxelGrid {
  PointsF points;                    // m, sensor frame, centroid of each occupied voxel
  std::vector<std::uint8_t> rgb;     // 0-255, mean colour, 3 per voxel (empty without colour)
  std::vector<std::int32_t> of_raw;  // per raw point: its voxel, -1 if cropped or not finite
  std::size_t finite = 0;            // raw points with three finite coordinates
  std::size_t in_range = 0;          // finite points with sensor depth z in [min_depth, max_depth]
};

/// Stages 1-2 in one pass over the raw cloud: of the points with finite coordinates and sensor
/// depth z in [min_depth, max_depth] (m), one point per occupied voxel of edge `leaf` (m), in
/// the order of pcl::VoxelGrid: voxels sorted by (i - i_min) + nx ((j - j_min) + ny (k - k_min)),
/// (i, j, k) = floor(p / leaf) in float arithmetic. The result does not depend on `threads`.
/// Throws std::invalid_argument when a point lies 2^30 leaves or more from the sensor or the
/// extent has more than 4e18 cells (voxel index overflow).
VoxelGrid voxel_downsample(const RawCloud& cloud, double min_depth, double max_depth, double leaf,
                           int threads = 1);

/// Statistical outlier removal (pcl::StatisticalOutlierRemoval, mean distance to `mean_k`
/// neighbours beyond mean + stddev * sigma) among the points with keep[p]; clears their keep.
/// Returns the number removed.
std::size_t remove_outliers(const PointsF& points, std::vector<std::uint8_t>& keep, int mean_k,
                            double stddev);

/// The inlier band of a plane around a point at sensor depth z: `distance` (m), widened to
/// 3 sigma(z) where the sensor's depth noise sigma(z) = noise z^2 (noise in 1/m) exceeds it.
struct PlaneBand {
  float distance = 0.02f;  // m
  float noise = 0.0f;      // 1/m
  float at(float z) const { return std::max(distance, 3.0f * noise * z * z); }
};

/// Removes up to `count` dominant planes, largest first, among the points with keep[p]: RANSAC
/// (its fixed seed, hypotheses scored on a fixed-size sample of the points, at most `iterations`)
/// with inliers within `band` of the plane, then least-squares refits, as pcl::SACSegmentation;
/// stops at a plane whose inliers, projected onto it, cover fewer than `min_points` squares of
/// edge `cell` (m; the voxel leaf, so that the points lie within 2^30 cells of the origin).
/// Returns the planes removed, as (n, d) with |n| = 1 and n . p + d the signed distance (m) of
/// p; `removed` gets their points.
std::vector<Eigen::Vector4f> remove_planes(const PointsF& points, std::vector<std::uint8_t>& keep,
                                           int count, const PlaneBand& band, int iterations,
                                           int min_points, float cell, std::size_t& removed);

/// Gives back the plane points that touch an object (features.hpp, stage 4): a point that
/// remove_planes took (keep_before set, keep cleared) is kept again when it lies farther than
/// `min_height` (m) from every plane of `planes` and within `radius` (m) of a point that no plane
/// took and that stands more than twice its `band` (the band remove_planes used) off every plane:
/// an object, not the noise of a far plane. One pass: a point given back does not give back
/// others. Returns the number of points given back.
std::size_t restore_plane_contacts(const PointsF& points,
                                   const std::vector<Eigen::Vector4f>& planes,
                                   const std::vector<std::uint8_t>& keep_before,
                                   std::vector<std::uint8_t>& keep, const PlaneBand& band,
                                   double min_height, double radius);

/// Radius neighbourhoods: the neighbours of point p (itself included, at distance 0) are
/// index[begin[p] .. end[p]) with squared distances sq_dist at the same positions.
struct Neighbourhoods {
  std::vector<std::uint32_t> begin, end;
  std::vector<std::uint32_t> index;
  std::vector<float> sq_dist;  // m^2
  std::size_t size(std::size_t p) const { return end[p] - begin[p]; }
};

/// A uniform grid of cubic cells over a point set, for exact radius and k-nearest searches.
class PointGrid {
 public:
  /// `cell` (m) > 0; the grid keeps a reference to `points`, which must outlive it.
  PointGrid(const PointsF& points, float cell);

  /// All points within `radius` <= cell of every point (distance <= radius), on `threads`.
  Neighbourhoods radius_neighbours(float radius, int threads) const;

  /// The points within `radius` <= cell of `q` (distance <= radius), which need not be one of
  /// the points; in no particular order.
  std::vector<std::uint32_t> within(const Eigen::Vector3f& q, float radius) const;

  /// The k points nearest to point p among those with usable[q] != 0 (ties by index), nearest
  /// first. Exact; returns fewer only when fewer are usable.
  std::vector<std::uint32_t> k_nearest(std::uint32_t p, int k,
                                       const std::vector<std::uint8_t>& usable) const;

 private:
  using Range = std::pair<std::size_t, std::size_t>;  // a range of order_

  std::array<std::int64_t, 3> cell_of(const float* xyz) const;
  std::array<std::int64_t, 3> cell_of(std::uint32_t p) const { return cell_of(&points_(p, 0)); }
  std::uint64_t key(const std::array<std::int64_t, 3>& c) const;
  // Points of the cells (c0 .. c0 + span, c1, c2) along the x row.
  Range row(std::int64_t c0, std::int64_t span, std::int64_t c1, std::int64_t c2) const;
  // Points of the 27 cells around `home` (itself included), as 9 x rows.
  std::array<Range, 9> rows_around(const std::array<std::int64_t, 3>& home) const;

  const PointsF& points_;
  float inv_cell_;
  float cell_;
  std::array<std::int64_t, 3> min_{}, dims_{};
  std::vector<std::uint32_t> order_;  // point indices sorted by cell key
  std::vector<std::uint64_t> keys_;   // cell key of order_[i]
  PointsF sorted_;                    // m, the coordinates of order_[i], contiguous
};

/// PCA normals from the neighbours within `normal_radius` (a subset of `nb`), flipped so that
/// n . (viewpoint - p) >= 0 with the viewpoint at the sensor origin. valid[p] = 0 (normal NaN)
/// when fewer than 3 points are in the neighbourhood, as pcl::NormalEstimation.
PointsF estimate_normals(const PointsF& points, const Neighbourhoods& nb, float normal_radius,
                         std::vector<std::uint8_t>& valid, int threads);

/// The Darboux pair features (f1 = theta, f2 = alpha, f3 = phi) of pcl::computePairFeatures
/// (theta through an atan2 accurate to ~1e-6 rad instead of std::atan2).
/// Returns false (features 0) for coincident points or a pair direction parallel to the normal.
bool pair_features(const Eigen::Vector3f& p1, const Eigen::Vector3f& n1, const Eigen::Vector3f& p2,
                   const Eigen::Vector3f& n2, float& f1, float& f2, float& f3);

/// The angular scalar a (features.hpp, docs/model.md section 1) of every point with valid[p]: that
/// of its FPFH over the neighbourhoods `nb`, using only neighbours with valid normals
/// (pcl::FPFHEstimation arithmetic), in [0, 1] and 0 for a plane. Points whose FPFH is undefined
/// (no neighbour with a pair) get valid[p] = 0 and a = 0.
std::vector<double> angle_scalars(const PointsF& points, const PointsF& normals,
                                  const Neighbourhoods& nb, std::vector<std::uint8_t>& valid,
                                  int threads);

/// Colour counts (N x kColourBins) of the k nearest usable points of every usable point; rows of
/// unusable points are 0. `rgb` holds 3 bytes per point.
ColourCounts colour_signatures(const PointGrid& grid, const Neighbourhoods& nb,
                               const std::vector<std::uint8_t>& rgb,
                               const std::vector<std::uint8_t>& usable, int k, int threads);

}  // namespace signature_slam::features
