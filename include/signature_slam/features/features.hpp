// Features: a Kinect cloud becomes one frame's observations x_n = (s_n, c_n, a_n)
// (docs/model.md sections 1 and 8, step 2). No PCL in this header.
//
// Stages, in order (each one only reduces the set of points):
//  1. range crop on the depth z (sensor frame) and removal of non-finite points: NaN (invalid
//     depth) and +-inf coordinates are both dropped, never propagated;
//  2. voxel grid: one point per occupied voxel of edge `leaf`, at the centroid of its raw points,
//     with their mean colour (same grid, same order as pcl::VoxelGrid);
//  3. statistical outlier removal (optional, the arithmetic of pcl::StatisticalOutlierRemoval);
//  4. removal of up to `plane_count` dominant planes (optional, RANSAC with a fixed seed, so
//     deterministic; the floor, walls, a table top): inliers within `plane_distance` of the
//     plane, or, with `plane_depth_noise` set (off by default), within 3 sigma(z) of the sensor's
//     depth noise where that is wider (far walls); except the inliers higher than
//     `plane_contact_height` above their plane that touch (within 1.5 leaves) a point no plane
//     took that stands more than twice its band off the planes: the bottom of an object standing
//     on the plane;
//  5. one radius search per point (radius `fpfh_radius`, on a uniform grid) shared by
//  6. surface normals (PCA of the neighbours within `normal_radius`, flipped towards the sensor);
//     a point with fewer than 3 such neighbours has no normal and is dropped ("isolated");
//  7. FPFH (Rusu 2009, the exact arithmetic of pcl::FPFHEstimation: 3 x 11 bins, 1/d^2 weights),
//     reduced to the angular scalar a (below), which is linear in it: the bins are never formed;
//  8. the colour signature c (below);
//  9. positions pushed through T_map_sensor into the map frame.
// Observations::voxel holds each row's index in the voxel grid of stage 2 (before the filters);
// FeatureResult::point_of_raw maps every input point to its row (-1: dropped at some stage).
//
// Angular scalar (the exact definition). The FPFH of a point is three 11-bin sub-histograms
// H_f (f = alpha, phi, theta), each summing to 100. On an ideal plane every pair feature is 0, so
// the FPFH of a plane puts all of each sub-histogram's mass in the central bin 5. Then
//     a = (1/3) sum_f  W1(H_f / 100, delta_5) / 5  =  (1/1500) sum_f sum_b H_f[b] |b - 5|,
// the mean 1-D earth mover's distance (in bins) of the sub-histograms to the plane's, scaled to
// [0, 1]. a = 0 on a plane, grows with the bending of the surface, and depends on nothing but the
// point's neighbourhood (FPFH is invariant to rigid motions; no frame statistics enter).
//
// Colour signature. Each voxel's mean colour goes into one of kColourBins = 9 bins chosen so
// that a change of illumination intensity moves few points (hue and saturation do not change
// when r, g, b are scaled together):
//     v = max(r,g,b)/255, s = (max - min)/max;
//     bin 0 black  if v < 0.2;   otherwise if s < 0.2: bin 1 grey if v < 0.75, else bin 2 white;
//     otherwise the hue sector centred on red, yellow, green, cyan, blue, magenta
//     (hue h in degrees: bin 3 + floor(((h + 30) mod 360) / 60)), i.e. bins 3..8.
// c_n counts the bins of the colour_k nearest output points of n (n itself included, ties by
// row), so each row of Observations::colour_counts sums to colour_k.
// A cloud without colour gives colour_counts of 0 x 0 and colour_k = 0: the sampler then leaves
// the colour term out of the likelihood (FeatureResult::colour is false).
//
// Bad input. A malformed RawCloud (xyz not 3 per point, rgb or labels of the wrong length,
// width x height not the point count) or a non-finite T_map_sensor throws std::invalid_argument
// naming the problem. A cloud that leaves no usable point (empty, all NaN, all out of range, a
// cloud smaller than one neighbourhood, fewer output points than colour_k) gives an empty result
// (0 observations, every point_of_raw = -1) with `empty_reason` saying why; the pipeline skips it.
// A bad configuration (leaf <= 0, ...) throws ConfigError from the constructor.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "signature_slam/common/config.hpp"
#include "signature_slam/common/types.hpp"

namespace signature_slam {

/// Number of colour bins V (black, grey, white, 6 hue sectors; see the header comment).
constexpr int kColourBins = 9;

/// The colour bin (0..kColourBins-1) of one colour, as defined in the header comment.
int colour_bin(std::uint8_t r, std::uint8_t g, std::uint8_t b);

struct FeaturesConfig {
  static constexpr const char* kSection = "features";
  double min_depth = 0.3;        // m, points with sensor z below are dropped
  double max_depth = 8.0;        // m, points with sensor z above are dropped
  double leaf = 0.03;            // m, voxel grid edge
  bool outlier_removal = false;  // switch, statistical outlier removal after the voxel grid
  int outlier_mean_k = 20;       // points, neighbours of the mean-distance statistic (MeanK)
  double outlier_stddev = 1.0;   // standard deviations, mean-distance rejection threshold
  bool plane_removal = true;     // switch, remove dominant planes with RANSAC
  int plane_count = 8;           // planes, at most this many removed, largest first (floor, walls)
  double plane_distance = 0.02;  // m, RANSAC inlier distance to the plane
  // 1/m, sensor depth noise sigma(z) = plane_depth_noise z^2 (Kinect: 1.425e-3, Khoshelham
  // 2012); the inlier band widens to 3 sigma(z) where that exceeds plane_distance. 0: off.
  double plane_depth_noise = 0.0;
  int plane_iterations = 200;  // iterations, RANSAC per plane
  // leaf x leaf squares, a plane whose inliers projected onto it cover fewer is kept (and stops
  // the removal): its area, which depth noise spreading a face over voxel layers does not inflate
  int plane_min_points = 500;
  // m, plane inliers farther than this from their plane that touch an object point stay: the
  // bases of objects standing on the table (>= plane_distance: off).
  double plane_contact_height = 0.005;
  double normal_radius = 0.075;  // m, neighbourhood of the normal PCA
  double fpfh_radius = 0.10;     // m, neighbourhood of SPFH and of the FPFH weighting
  int colour_k = 10;             // points, k_c: neighbours per colour signature (self included)
  int threads = 2;               // threads, OpenMP threads of the neighbour and FPFH stages

  template <class V>
  void visit(V&& v) {
    v("min_depth", min_depth, non_negative());
    v("max_depth", max_depth);
    v("leaf", leaf, positive());
    v("outlier_removal", outlier_removal);
    v("outlier_neighbours", outlier_mean_k, at_least(1), renamed_from("outlier_mean_k"));
    v("outlier_stddev", outlier_stddev, positive());
    v("plane_removal", plane_removal);
    v("plane_count", plane_count, non_negative());
    v("plane_distance", plane_distance, positive());
    v("plane_depth_noise", plane_depth_noise, non_negative());
    v("plane_iterations", plane_iterations, at_least(1));
    v("plane_min_points", plane_min_points, at_least(3));
    v("plane_contact_height", plane_contact_height, non_negative());
    v("normal_radius", normal_radius, positive());
    v("fpfh_radius", fpfh_radius);
    v("colour_neighbours", colour_k, at_least(1), renamed_from("colour_k"));
    v("threads", threads, at_least(1));
  }

  void validate_relations(const RelationCheck& check) const {
    check(max_depth > min_depth, "max_depth", max_depth, "> " + check.ref("min_depth", min_depth));
    check(fpfh_radius >= normal_radius, "fpfh_radius", fpfh_radius,
          ">= " + check.ref("normal_radius", normal_radius) + " (one search serves both)");
    check(fpfh_radius <= 1000.0 * leaf, "fpfh_radius", fpfh_radius,
          "<= 1000 leaves, " + check.ref("leaf", leaf));
  }
};

/// How many points each stage kept.
struct FeatureCounts {
  std::size_t input_points = 0;          // points of the raw cloud (NaN included)
  std::size_t finite_points = 0;         // points with three finite coordinates
  std::size_t in_range_points = 0;       // finite points within [min_depth, max_depth]
  std::size_t voxels = 0;                // points after the voxel grid
  std::size_t outliers_removed = 0;      // voxel points removed as statistical outliers
  std::size_t plane_points_removed = 0;  // voxel points removed as plane inliers
  std::size_t planes_removed = 0;        // planes removed
  std::size_t plane_contacts_kept = 0;   // plane inliers kept as object bases (not in the above)
  std::size_t isolated_removed = 0;      // voxel points without a normal or an FPFH
  std::size_t output_points = 0;         // rows of the observations
};

/// Milliseconds spent per stage (steady clock).
struct StageTimes {
  double voxel = 0.0;       // ms, range crop, non-finite removal and voxel grid (one pass)
  double outliers = 0.0;    // ms, statistical outlier removal
  double planes = 0.0;      // ms, RANSAC plane removal
  double neighbours = 0.0;  // ms, the shared radius search
  double normals = 0.0;     // ms, normal PCA
  double fpfh = 0.0;        // ms, SPFH, FPFH and the angular scalar
  double colour = 0.0;      // ms, colour signatures
  double total = 0.0;       // ms, the whole extract() call
};

struct FeatureResult {
  Observations obs;  // the frame's observations (map frame)
  std::vector<std::int32_t>
      point_of_raw;               // per input point: row of obs it went into, -1 if dropped
  std::vector<std::uint8_t> rgb;  // 0-255, mean colour of each row's voxel, 3 per row
  FeatureCounts counts;           // points kept by each stage
  StageTimes ms;                  // ms per stage and total
  bool colour = false;            // the cloud had colour and c was computed
  std::string empty_reason;       // why obs is empty ("" when it is not)
};

class FeatureExtractor {
 public:
  /// A plain config is checked here (ConfigError naming the key).
  explicit FeatureExtractor(Validated<FeaturesConfig> config);

  /// Runs the stages on one sensor-frame cloud; output positions are T_map_sensor * p.
  FeatureResult extract(const RawCloud& cloud, const Eigen::Isometry3d& T_map_sensor) const;

  const FeaturesConfig& config() const { return config_; }

 private:
  FeaturesConfig config_;
};

}  // namespace signature_slam
