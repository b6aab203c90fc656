// The stages that replace PCL's (voxel grid, radius search + normals, FPFH, k-NN colour lookup,
// outlier removal, RANSAC plane)
// against PCL's own classes on the thesis's scene (pcl/milk_cartoon_all_small_clorox.pcd, 3 cm).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "common/test_data.hpp"
#include "eval/pcl_reference.hpp"
#include "features/stages.hpp"
#include "signature_slam/features/features.hpp"
#include "signature_slam/io/pcd_io.hpp"

namespace signature_slam {
namespace {

using features::PointsF;

constexpr double kLeaf = 0.03;  // m, the thesis's leaf

class FeaturesVsPcl : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    cloud_ = new RawCloud(load_pcd(test::data_file("pcl/milk_cartoon_all_small_clorox.pcd")));
    grid_ = new features::VoxelGrid(features::voxel_downsample(*cloud_, 0.0, 1.0e6, kLeaf));
  }
  static void TearDownTestSuite() {
    delete grid_;
    delete cloud_;
  }
  static RawCloud* cloud_;
  static features::VoxelGrid* grid_;
};
RawCloud* FeaturesVsPcl::cloud_ = nullptr;
features::VoxelGrid* FeaturesVsPcl::grid_ = nullptr;

// Same voxels in the same order; centroids equal up to float accumulation (PCL sums in float:
// ~1e4 points of ~1 m at 6e-8 relative rounding each, far below 1e-5 m); colours within 1 level
// (PCL truncates the mean, we round it).
TEST_F(FeaturesVsPcl, VoxelGridMatchesPcl) {
  std::vector<std::uint8_t> rgb;
  const PointsF reference = pcl_reference::voxel_grid(*cloud_, kLeaf, rgb);
  ASSERT_EQ(reference.rows(), grid_->points.rows());
  EXPECT_LT((reference - grid_->points).cwiseAbs().maxCoeff(), 1e-5);
  ASSERT_EQ(rgb.size(), grid_->rgb.size());
  for (std::size_t i = 0; i < rgb.size(); ++i) {
    ASSERT_LE(std::abs(int(rgb[i]) - int(grid_->rgb[i])), 1) << "colour byte " << i;
  }
}

// Normals: PCA in double here, in float in PCL. Tolerance: 99% of points within 1 degree (the
// rest are near-isotropic neighbourhoods whose smallest eigenvector is ill-conditioned).
TEST_F(FeaturesVsPcl, NormalsMatchPcl) {
  const PointsF& points = grid_->points;
  const features::PointGrid search(points, static_cast<float>(5 * kLeaf));
  const auto nb = search.radius_neighbours(static_cast<float>(5 * kLeaf), 2);
  std::vector<std::uint8_t> valid;
  const PointsF ours =
      features::estimate_normals(points, nb, static_cast<float>(2.5 * kLeaf), valid, 2);
  const PointsF reference = pcl_reference::normals(points, 2.5 * kLeaf, 2);
  std::size_t compared = 0, close = 0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const bool pcl_valid = reference.row(i).allFinite();
    ASSERT_EQ(pcl_valid, valid[static_cast<std::size_t>(i)] != 0) << "point " << i;
    if (!pcl_valid) continue;
    ++compared;
    const double cosine = ours.row(i).cast<double>().dot(reference.row(i).cast<double>());
    if (cosine > std::cos(M_PI / 180.0)) ++close;
  }
  ASSERT_GT(compared, 3000u);
  EXPECT_GE(static_cast<double>(close), 0.99 * static_cast<double>(compared));
}

// The angle scalar a of PCL's FPFH, by its definition (docs/model.md section 1): the mean earth
// mover's distance of the three sub-histograms (mass 100 each) to the plane's, bin 5.
double angle_of_fpfh(const float* fpfh_row) {
  double moved = 0.0;
  for (int b = 0; b < 33; ++b) moved += static_cast<double>(fpfh_row[b]) * std::abs(b % 11 - 5);
  return moved / 1500.0;
}

// The angle scalar from the same normals (PCL's), so that only the search and the FPFH arithmetic
// are compared; ours never forms the 33 bins. Differences come from the atan2 approximation and
// float summation order, which move a pair's contribution to the next bin only at a bin edge:
// within 0.001 for 99% of points and 0.01 for all.
TEST_F(FeaturesVsPcl, AngleScalarMatchesPclFpfh) {
  const PointsF& points = grid_->points;
  const PointsF normals = pcl_reference::normals(points, 2.5 * kLeaf, 2);
  std::vector<std::uint8_t> valid(static_cast<std::size_t>(points.rows()));
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    valid[static_cast<std::size_t>(i)] = normals.row(i).allFinite() ? 1 : 0;
  }
  ASSERT_EQ(std::count(valid.begin(), valid.end(), 0), 0) << "the scene has isolated points";
  const features::PointGrid search(points, static_cast<float>(5 * kLeaf));
  const auto nb = search.radius_neighbours(static_cast<float>(5 * kLeaf), 2);
  const std::vector<double> ours = features::angle_scalars(points, normals, nb, valid, 2);
  const pcl_reference::Fpfh reference = pcl_reference::fpfh(points, normals, 5 * kLeaf, 2);
  ASSERT_EQ(std::count(valid.begin(), valid.end(), 0), 0) << "every point has an FPFH in PCL";
  std::size_t close = 0;
  double worst = 0.0, spread = 0.0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const double expected = angle_of_fpfh(reference.row(i).data());
    const double error = std::abs(ours[static_cast<std::size_t>(i)] - expected);
    close += error < 0.001 ? 1 : 0;
    worst = std::max(worst, error);
    spread = std::max(spread, expected);
  }
  EXPECT_GT(spread, 0.1);  // the scene has edges: the comparison is not of planes only
  EXPECT_GE(static_cast<double>(close), 0.99 * static_cast<double>(points.rows()));
  EXPECT_LT(worst, 0.01);
}

// Statistical outlier removal (20 neighbours, 1 standard deviation) against
// pcl::StatisticalOutlierRemoval: the same mean distances up to float summation order (k-d tree
// against grid), so only points within rounding of the threshold may differ: 99.9% the same.
TEST_F(FeaturesVsPcl, OutlierRemovalMatchesPcl) {
  const PointsF& points = grid_->points;
  std::vector<std::uint8_t> keep(static_cast<std::size_t>(points.rows()), 1);
  const std::size_t removed = features::remove_outliers(points, keep, 20, 1.0);
  const std::vector<std::uint8_t> reference = pcl_reference::outlier_filter(points, 20, 1.0);
  std::size_t same = 0, pcl_removed = 0;
  for (std::size_t i = 0; i < keep.size(); ++i) {
    same += keep[i] == reference[i] ? 1 : 0;
    pcl_removed += reference[i] == 0 ? 1 : 0;
  }
  EXPECT_GT(pcl_removed, 100u);  // the test means something: the filter removes points here
  EXPECT_GE(static_cast<double>(same), 0.999 * static_cast<double>(keep.size()));
  EXPECT_NEAR(static_cast<double>(removed), static_cast<double>(pcl_removed), 4.0);
}

// The dominant plane (the table) against pcl::SACSegmentation with the same band (2 cm) and
// iterations (200): both are RANSAC with a least-squares refit, ours scored on a sample of 2,000
// of the 3,747 points and refitted until its inliers stop growing. Two fits of the same table's
// ~3,400 inliers agree to a fraction of a degree and a millimetre; the inlier sets may differ
// only by points within that margin of the band's edge: at most 1% of them.
TEST_F(FeaturesVsPcl, PlaneMatchesPcl) {
  const PointsF& points = grid_->points;
  std::vector<std::uint8_t> keep(static_cast<std::size_t>(points.rows()), 1);
  std::size_t removed = 0;
  const auto planes = features::remove_planes(points, keep, 1, {0.02f, 0.0f}, 200, 500,
                                              static_cast<float>(kLeaf), removed);
  ASSERT_EQ(planes.size(), 1u);
  std::vector<std::uint8_t> inlier;
  Eigen::Vector4f reference = pcl_reference::plane(points, 0.02, 200, inlier);
  if (reference.head<3>().dot(planes[0].head<3>()) < 0.0f) reference = -reference;
  EXPECT_GT(reference.head<3>().dot(planes[0].head<3>()), std::cos(0.5 * M_PI / 180.0));
  EXPECT_NEAR(reference[3], planes[0][3], 0.001);
  std::size_t differ = 0, pcl_inliers = 0;
  for (std::size_t i = 0; i < keep.size(); ++i) {
    differ += (keep[i] == 0) != (inlier[i] != 0) ? 1 : 0;
    pcl_inliers += inlier[i];
  }
  EXPECT_GT(pcl_inliers, 2000u);
  EXPECT_LE(static_cast<double>(differ), 0.01 * static_cast<double>(pcl_inliers));
}

// Colour signatures from our grid's k nearest against PCL's kd-tree k nearest. Neighbours are
// the same sets except for exact distance ties, so 99.5% of rows must be identical.
TEST_F(FeaturesVsPcl, ColourNeighboursMatchPclKdTree) {
  const PointsF& points = grid_->points;
  const int k = 10;
  const features::PointGrid search(points, static_cast<float>(5 * kLeaf));
  const auto nb = search.radius_neighbours(static_cast<float>(5 * kLeaf), 2);
  const std::vector<std::uint8_t> usable(static_cast<std::size_t>(points.rows()), 1);
  const ColourCounts ours = features::colour_signatures(search, nb, grid_->rgb, usable, k, 2);
  const auto knn = pcl_reference::k_nearest(points, k);
  std::size_t same = 0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    Eigen::Matrix<std::int32_t, 1, kColourBins> expected =
        Eigen::Matrix<std::int32_t, 1, kColourBins>::Zero();
    for (const int q : knn[static_cast<std::size_t>(i)]) {
      const auto u = static_cast<std::size_t>(q);
      ++expected[colour_bin(grid_->rgb[3 * u], grid_->rgb[3 * u + 1], grid_->rgb[3 * u + 2])];
    }
    ASSERT_EQ(ours.row(i).sum(), k);
    same += (ours.row(i) == expected) ? 1 : 0;
  }
  EXPECT_GE(static_cast<double>(same), 0.995 * static_cast<double>(points.rows()));
}

}  // namespace
}  // namespace signature_slam
