// FeatureExtractor on real Kinect frames (../shared/data, README there): the thesis's milk scene,
// three frames of a still camera, a cloud without colour, and a labelled mOSD scene.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "common/feature_clouds.hpp"
#include "common/test_data.hpp"
#include "features/stages.hpp"
#include "signature_slam/features/features.hpp"
#include "signature_slam/io/pcd_io.hpp"

namespace signature_slam {
namespace {

const Eigen::Isometry3d kIdentity = Eigen::Isometry3d::Identity();

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

Eigen::VectorXd colour_distribution(const ColourCounts& counts) {
  const Eigen::VectorXd total = counts.cast<double>().colwise().sum().transpose();
  return total / total.sum();
}

// Total variation distance between two discrete distributions.
double tv(const Eigen::VectorXd& p, const Eigen::VectorXd& q) {
  return 0.5 * (p - q).cwiseAbs().sum();
}

// The table is the scene's dominant plane: its RANSAC inliers (the plane stage on the voxel
// grid) must be flat, a near 0; the milk carton (located through pcl/milk_color.pcd, the carton
// cut out of this same frame: each of its points shares a voxel with the scene's points, so a
// centroid lies within the voxel diagonal sqrt(3) leaf of it) is a
// box of 2-3 voxels across, all edges at 3 cm, so its a must be clearly larger. Thresholds: on
// the table Kinect noise leaves most pairs in the central bins (median a < 0.05, against 0 for an
// ideal plane); on the carton a 90 degree edge puts a crossing pair 3 bins off (a >= 0.2 x the
// crossing fraction, which is at least 1/2 on a box this narrow): median above 0.15 and 5 x the
// table's. Colours: a white-and-blue carton against a brown table, distributions at least 0.3
// apart in total variation.
TEST(FeaturesOnData, MilkSceneTableFlatCartonEdgesAndColours) {
  const RawCloud scene = load_pcd(test::data_file("pcl/milk_cartoon_all_small_clorox.pcd"));
  const RawCloud milk = load_pcd(test::data_file("pcl/milk_color.pcd"));
  const FeaturesConfig config = test::keep_planes();
  const FeatureResult r = FeatureExtractor(config).extract(scene, kIdentity);
  ASSERT_TRUE(r.colour);
  ASSERT_EQ(r.counts.input_points, 307200u);
  ASSERT_EQ(r.counts.finite_points, 241407u);  // data/README.md
  ASSERT_GT(r.obs.size(), 3000u);

  const auto grid =
      features::voxel_downsample(scene, config.min_depth, config.max_depth, config.leaf);
  std::vector<std::uint8_t> keep(static_cast<std::size_t>(grid.points.rows()), 1);
  std::size_t table_points = 0;
  const features::PlaneBand band{static_cast<float>(config.plane_distance), 0.0f};
  ASSERT_EQ(features::remove_planes(grid.points, keep, 1, band, config.plane_iterations,
                                    config.plane_min_points, static_cast<float>(config.leaf),
                                    table_points)
                .size(),
            1u);

  std::vector<std::uint8_t> carton(r.obs.size(), 0);
  for (std::size_t i = 0; i < milk.size(); ++i) {
    const Eigen::Vector3d p(milk.xyz[3 * i], milk.xyz[3 * i + 1], milk.xyz[3 * i + 2]);
    Eigen::Index row = 0;
    const double d2 =
        (r.obs.positions.rowwise() - p.transpose()).rowwise().squaredNorm().minCoeff(&row);
    ASSERT_LT(d2, 3.0 * config.leaf * config.leaf) << "milk point " << i << " is not in the scene";
    carton[static_cast<std::size_t>(row)] = 1;
  }
  std::vector<double> a_table, a_carton;
  ColourCounts c_table(0, kColourBins), c_carton(0, kColourBins);
  for (std::size_t row = 0; row < r.obs.size(); ++row) {
    const auto ro = static_cast<Eigen::Index>(row);
    const bool on_table = keep[static_cast<std::size_t>(r.obs.voxel[row])] == 0;
    if (!on_table && carton[row] == 0) continue;
    auto& a = on_table ? a_table : a_carton;
    auto& c = on_table ? c_table : c_carton;
    a.push_back(r.obs.angles[ro]);
    c.conservativeResize(c.rows() + 1, Eigen::NoChange);
    c.row(c.rows() - 1) = r.obs.colour_counts.row(ro);
  }
  ASSERT_GT(a_table.size(), 2000u);
  ASSERT_GT(a_carton.size(), 40u);
  EXPECT_LT(median(a_table), 0.05);
  EXPECT_GT(median(a_carton), 0.15);
  EXPECT_GT(median(a_carton), 5.0 * median(a_table));
  EXPECT_GT(tv(colour_distribution(c_table), colour_distribution(c_carton)), 0.3);

  // The same RANSAC inside the extractor removes exactly those table points, less the carton's
  // base that restore_plane_contacts gives back.
  FeaturesConfig planes = config;
  planes.plane_removal = true;
  const FeatureResult without = FeatureExtractor(planes).extract(scene, kIdentity);
  EXPECT_EQ(without.counts.planes_removed, 1u);
  EXPECT_GT(without.counts.plane_contacts_kept, 0u);
  EXPECT_EQ(without.counts.plane_points_removed + without.counts.plane_contacts_kept, table_points);
  EXPECT_EQ(without.counts.output_points + without.counts.isolated_removed +
                without.counts.plane_points_removed,
            without.counts.voxels);
}

// Three frames 0.25 s apart, camera still. Kinect depth noise at 1-2 m is 0.5-1 cm, which moves
// centroids across voxel borders but not by a whole leaf, and cannot change the scene's shape or
// colours; far points drop in and out (the third frame has 4% fewer). Tolerances: point counts
// within 10%; 90% of the points of one frame have a point of
// the other within one leaf; the distributions of a (10 bins on [0, 1]) and of the colour bins
// within 0.1 in total variation.
TEST(FeaturesOnData, StillKinectFramesMatch) {
  const char* names[3] = {"frame_20121214T142255.814212.pcd", "frame_20121214T142256.068683.pcd",
                          "frame_20121214T142256.332395.pcd"};
  const FeaturesConfig config = test::keep_planes();
  const FeatureExtractor extractor(config);
  std::vector<Observations> frames;
  for (const char* name : names) {
    const FeatureResult r = extractor.extract(
        load_pcd(test::data_file(std::string("kinect_sequence/") + name)), kIdentity);
    ASSERT_TRUE(r.colour);
    ASSERT_GT(r.obs.size(), 1000u);
    frames.push_back(r.obs);
  }
  const auto angle_histogram = [](const Observations& o) {
    Eigen::VectorXd h = Eigen::VectorXd::Zero(10);
    for (Eigen::Index i = 0; i < o.angles.size(); ++i) h[std::min(9, int(o.angles[i] * 10))] += 1;
    return Eigen::VectorXd(h / h.sum());
  };
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      if (a == b) continue;
      const Observations& A = frames[static_cast<std::size_t>(a)];
      const Observations& B = frames[static_cast<std::size_t>(b)];
      EXPECT_NEAR(double(A.size()), double(B.size()), 0.1 * double(A.size()));
      std::size_t matched = 0;
      for (Eigen::Index i = 0; i < A.positions.rows(); ++i) {
        const double d2 =
            (B.positions.rowwise() - A.positions.row(i)).rowwise().squaredNorm().minCoeff();
        matched += d2 <= config.leaf * config.leaf ? 1 : 0;
      }
      EXPECT_GE(double(matched), 0.9 * double(A.size())) << a << " -> " << b;
      EXPECT_LT(tv(angle_histogram(A), angle_histogram(B)), 0.1) << a << " -> " << b;
      EXPECT_LT(tv(colour_distribution(A.colour_counts), colour_distribution(B.colour_counts)),
                0.1);
    }
  }
}

TEST(FeaturesOnData, CloudWithoutColourDisablesColour) {
  const RawCloud room = load_pcd(test::data_file("kinect_sequence/room_capture0001.pcd"));
  ASSERT_FALSE(room.has_colour());
  const FeatureResult r = FeatureExtractor(FeaturesConfig{}).extract(room, kIdentity);
  EXPECT_FALSE(r.colour);
  EXPECT_EQ(r.obs.colour_counts.rows(), 0);
  EXPECT_EQ(r.obs.colour_counts.cols(), 0);
  EXPECT_EQ(r.obs.colour_k, 0);
  EXPECT_FALSE(r.obs.has_colour());
  EXPECT_GT(r.obs.size(), 5000u);
  EXPECT_TRUE(r.obs.positions.allFinite());
  EXPECT_TRUE(r.obs.angles.allFinite());
  EXPECT_GE(r.obs.angles.minCoeff(), 0.0);
  EXPECT_LE(r.obs.angles.maxCoeff(), 1.0);
}

// point_of_raw on a labelled scene: every raw point in a row lies in that row's voxel, and
// (object-level labels, data/README.md) a 3 cm voxel straddles an object border only along the
// border, so at least 97% of the mapped raw points carry their row's majority label.
TEST(FeaturesOnData, PointOfRawFollowsVoxelsOnLabelledScene) {
  const RawCloud scene = load_pcd(test::data_file("mosd/learn0.pcd"));
  ASSERT_EQ(scene.labels.size(), scene.size());
  const FeaturesConfig config = test::keep_planes();
  const FeatureResult r = FeatureExtractor(config).extract(scene, kIdentity);
  std::vector<std::map<std::uint32_t, int>> labels(r.obs.size());
  std::size_t mapped = 0;
  for (std::size_t i = 0; i < scene.size(); ++i) {
    const std::int32_t row = r.point_of_raw[i];
    if (row < 0) continue;
    ++mapped;
    for (int d = 0; d < 3; ++d) {
      // Point and centroid share a voxel: closer than one leaf on every axis.
      ASSERT_LT(std::abs(scene.xyz[3 * i + d] - r.obs.positions(row, d)), config.leaf);
    }
    const std::uint32_t label = scene.labels[i];
    ++labels[static_cast<std::size_t>(row)][label < 10 ? 1 : label / 10];
  }
  ASSERT_EQ(r.counts.isolated_removed, 0u);
  EXPECT_EQ(mapped, r.counts.in_range_points);  // no voxel dropped: every kept point is mapped
  std::size_t agree = 0;
  for (const auto& row : labels) {
    int best = 0;
    for (const auto& entry : row) best = std::max(best, entry.second);
    agree += static_cast<std::size_t>(best);
  }
  EXPECT_GE(double(agree), 0.97 * double(mapped));
}

}  // namespace
}  // namespace signature_slam
