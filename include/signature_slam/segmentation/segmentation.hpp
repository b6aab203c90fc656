// Segmentation: a label-free over-segmentation of one frame's observations into surfaces that do
// not cross object boundaries (docs/model.md section 1b), computed from the frame alone, ahead of
// the sampler, which moves each segment's rows together. No labels, no ROS, no PCL here.
//
// Cells. Each voxel of the feature stage (a row of the observations) is split into
// subdivision^3 cells of edge leaf / subdivision (7.5 mm at the defaults, the voxel of PCL's
// supervoxels) where the depth noise sigma(z) = depth_noise z^2 lets a plane through 3 x 3 x 3
// such cells keep its tilt error sqrt(12) sigma / (w sqrt(N)) below tolerance / (3 sqrt 2);
// farther away the voxel is one cell. Every cell has the plane of the raw points of its own
// neighbourhood (the cells whose boxes touch it), placed at its own centroid.
// Stage 1, smooth regions: neighbouring cells join when their normals differ by less than
// `concavity_tolerance` and the planes pass within |n_a x n_b| e + `smoothness` e of each other
// (e the cell edge; LCCP's smoothness test: no step).
// Stage 2, objects: each region cell gets the plane of the cells of its own region around it, so
// no normal is blended across a crease; two neighbouring cells of different regions join by
// LCCP's criteria (Stein et al., CVPR 2014): convex, (n_a - n_b) . (x_a - x_b) > 0 and not along
// the planes' intersection line (the sanity criterion), or within the concavity tolerance, and
// without a step. Cells without a plane of their own (fragments: along a crease every window
// blends both faces) are crossed: each fragment compares the nearest cell of every region within
// two steps of it through fragments, since a crease leaves up to two fragment cells across it.
// Points. A region of fewer than 3 cells has no plane: its raw points go to the nearest plane
// of a neighbouring cell or of those two-step cells; so do those of a cell on a segment boundary
// (its own plane competing).
// A row takes the segment of most of its raw points (ties: the segment found first).
#pragma once

#include <cstdint>
#include <vector>

#include "signature_slam/common/config.hpp"
#include "signature_slam/common/types.hpp"
#include "signature_slam/features/features.hpp"

namespace signature_slam {

struct SegmentationConfig {
  static constexpr const char* kSection = "segmentation";
  bool enabled = true;  // switch, segments as the sampler's units (false: every row alone)
  // deg, neighbouring planes whose normals differ by less join even when concave (LCCP's 10).
  double concavity_tolerance = 10.0;
  bool sanity_check = true;  // switch, LCCP's sanity criterion on singular connections
  double smoothness = 0.1;   // cell edges, slack of the step test between planes (LCCP's 0.1)
  int subdivision = 4;       // cells per voxel edge where the noise allows (leaf / 4 = 7.5 mm)
  // 1/m, Kinect depth noise sigma(z) = depth_noise z^2 (Khoshelham and Oude Elberink 2012).
  double depth_noise = 1.425e-3;

  template <class V>
  void visit(V&& v) {
    v("enabled", enabled);
    v("concavity_tolerance", concavity_tolerance, greater_than(0.0) && less_than(90.0));
    v("sanity_check", sanity_check);
    v("smoothness", smoothness, non_negative());
    v("subdivision", subdivision, between(1, 8));
    v("depth_noise", depth_noise, non_negative());
  }
};

/// What the segmentation of one frame found.
struct SegmentationStats {
  std::size_t segments = 0;        // segments (0 when disabled or without observations)
  std::size_t cells = 0;           // cells (voxels or their subdivisions)
  std::size_t fine_voxels = 0;     // voxels subdivided
  std::size_t fragment_cells = 0;  // cells of regions too small for a plane of their own
  std::size_t boundary_pairs = 0;  // cells of two smooth regions not yet joined, examined
  std::size_t joined_pairs = 0;    // of those, connected (stage 2)
  double ms = 0.0;                 // ms, the whole segment() call
};

class Segmenter {
 public:
  /// `leaf` (m, > 0, the feature stage's features/leaf) is the edge of its voxels; a bad leaf
  /// throws ConfigError naming it.
  Segmenter(Validated<SegmentationConfig> config, double leaf);

  /// Writes features.obs.segment (0 .. segments - 1 per row) for the observations that `features`
  /// holds of `cloud` (the cloud it was extracted from), or clears it when disabled. A frame
  /// without observations gets no segments and no error. Throws std::invalid_argument when
  /// `features` does not belong to `cloud` (point_of_raw of another size or rows beyond obs).
  SegmentationStats segment(const RawCloud& cloud, FeatureResult& features) const;

  const SegmentationConfig& config() const { return *config_; }

 private:
  Validated<SegmentationConfig> config_;
  double leaf_;
};

}  // namespace signature_slam
