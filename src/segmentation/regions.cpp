// Segments of a frame's cells (segmentation.hpp): smooth regions, joined across their boundaries
// by LCCP's convexity criterion on planes fitted inside each region, then each raw point of a
// boundary or of a fragment given to the nearest plane.
#include "segmentation/regions.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace signature_slam::segmentation {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
// cells: a region smaller than this has no plane of its own (3 cell centroids span one); its
// points go to the nearest plane of a neighbouring region.
constexpr std::size_t kMinRegion = 3;

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * kRadToDeg;
}

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  // The smaller root becomes the parent: the result does not depend on the order of unions.
  void join(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<std::uint32_t> parent_;
};

// LCCP's smoothness test (no step between the planes beyond |n_a x n_b| `reach` plus the slack)
// and, unless `smooth_only`, its convexity and sanity criteria; joined when convex or when the
// normals differ by less than the concavity tolerance (cos_tolerance its cosine).
bool connects(const Plane& a, const Plane& b, double reach, double slack, double cos_tolerance,
              const SegmentationConfig& config, bool smooth_only) {
  const Eigen::Vector3d offset = a.centroid - b.centroid;
  const Eigen::Vector3d cross = a.normal.cross(b.normal);
  const double step = std::min(std::fabs(offset.dot(a.normal)), std::fabs(offset.dot(b.normal)));
  if (step > cross.norm() * reach + slack) return false;
  if (a.normal.dot(b.normal) > cos_tolerance) return true;
  if (smooth_only) return false;
  if (config.sanity_check) {
    // Not defined when the offset runs along the planes' intersection line (LCCP).
    const double normal_angle = angle_deg(a.normal, b.normal);
    const double intersection = angle_deg(cross, offset);
    const double from_line = std::min(intersection, 180.0 - intersection);
    if (from_line < 60.0 / (1.0 + std::exp(-0.25 * (normal_angle - 25.0)))) return false;
  }
  // Convex: each patch lies behind the other's plane. (LCCP asks only for the sum,
  // (n_a - n_b) . (x_a - x_b) > 0, which one patch in front of the other can still pass.)
  return a.normal.dot(offset) > 0.0 && b.normal.dot(offset) < 0.0;
}

}  // namespace

std::vector<std::uint32_t> segment_cells(const RawCloud& cloud, const RowPoints& points,
                                         const Cells& cells, const SegmentationConfig& config,
                                         RegionStats& stats) {
  const std::size_t n = cells.count();
  const double cos_tolerance = std::cos(config.concavity_tolerance / kRadToDeg);
  // Each cell's plane over the cells around it, and that normal at the cell's own centroid.
  std::vector<Plane> window(n), at_cell(n);
  for (std::size_t c = 0; c < n; ++c) {
    Moments m = cells.moments[c];
    for (std::uint32_t e = cells.begin[c]; e < cells.begin[c + 1]; ++e)
      m.add(cells.moments[cells.index[e]]);
    window[c] = fit_plane(m, cells.reference);
    at_cell[c] = window[c];
    at_cell[c].centroid = cells.reference + cells.moments[c].mean();
  }
  // Stage 1: smooth regions, of cells whose window is a plane: its points within three times
  // the depth noise of it (a window across a crease blends both faces and does not join).
  std::vector<std::uint8_t> planar(n, 0);
  for (std::size_t c = 0; c < n; ++c) {
    const double z = window[c].centroid.z();
    const double sigma = config.depth_noise * z * z;
    planar[c] = window[c].valid && window[c].residual <= 9.0 * sigma * sigma ? 1 : 0;
  }
  UnionFind smooth(n);
  for (std::uint32_t a = 0; a < n; ++a) {
    if (planar[a] == 0) continue;
    for (std::uint32_t e = cells.begin[a]; e < cells.begin[a + 1]; ++e) {
      const std::uint32_t b = cells.index[e];
      if (b < a || planar[b] == 0) continue;
      const double size = std::max(cells.size[a], cells.size[b]);
      if (connects(at_cell[a], at_cell[b], size, config.smoothness * size, cos_tolerance, config,
                   true))
        smooth.join(a, b);
    }
  }
  std::vector<std::uint32_t> region(n);
  std::vector<std::size_t> region_size(n, 0);
  for (std::uint32_t c = 0; c < n; ++c) ++region_size[region[c] = smooth.find(c)];
  // Each region cell's plane over the cells of its own region around it: no blending across a
  // region boundary (inside a region it is the window's plane). A cell whose region is too small,
  // or whose region's cells around it lie along a line (a strip along an edge: no plane, only an
  // axis), is a fragment.
  std::vector<Plane> own(n);
  std::vector<std::uint8_t> fragment(n, 1);
  for (std::size_t c = 0; c < n; ++c) {
    if (region_size[region[c]] >= kMinRegion) {
      Moments m = cells.moments[c];
      bool inside = true;
      for (std::uint32_t e = cells.begin[c]; e < cells.begin[c + 1]; ++e) {
        if (region[cells.index[e]] == region[c]) {
          m.add(cells.moments[cells.index[e]]);
        } else {
          inside = false;
        }
      }
      own[c] = inside ? window[c] : fit_plane(m, cells.reference);
      const double half = 0.5 * cells.size[c];
      fragment[c] = own[c].valid && own[c].spread >= half * half ? 0 : 1;
    }
    stats.fragment_cells += fragment[c];
  }
  // Stage 2: regions joined across their boundaries, between neighbouring cells and between the
  // cells on either side of a fragment.
  UnionFind joined(n);
  for (std::uint32_t c = 0; c < n; ++c) joined.join(c, region[c]);
  const auto test = [&](std::uint32_t a, std::uint32_t b) {
    ++stats.boundary_pairs;
    const double reach = (own[a].centroid - own[b].centroid).norm();
    const double slack = config.smoothness * std::max(cells.size[a], cells.size[b]);
    if (!connects(own[a], own[b], reach, slack, cos_tolerance, config, false)) return;
    ++stats.joined_pairs;
    joined.join(a, b);
  };
  std::vector<std::uint32_t> sides;  // per fragment: one neighbouring cell per region
  for (std::uint32_t a = 0; a < n; ++a) {
    if (fragment[a] == 0) {
      for (std::uint32_t e = cells.begin[a]; e < cells.begin[a + 1]; ++e) {
        const std::uint32_t b = cells.index[e];
        if (b > a && region[b] != region[a] && fragment[b] == 0) test(a, b);
      }
      continue;
    }
    sides.clear();
    for (std::uint32_t e = cells.begin[a]; e < cells.begin[a + 1]; ++e) {
      const std::uint32_t b = cells.index[e];
      if (fragment[b] != 0) continue;
      if (std::none_of(sides.begin(), sides.end(),
                       [&](std::uint32_t s) { return region[s] == region[b]; }))
        sides.push_back(b);
    }
    for (std::size_t i = 0; i < sides.size(); ++i)
      for (std::size_t j = i + 1; j < sides.size(); ++j) test(sides[i], sides[j]);
  }
  // Each raw point: its cell's segment, or, in a fragment or a cell on a segment boundary, the
  // segment of the nearest plane among the cell (when not a fragment) and its region neighbours.
  std::vector<std::uint8_t> boundary(n, 0);
  for (std::uint32_t a = 0; a < n; ++a) {
    for (std::uint32_t e = cells.begin[a]; e < cells.begin[a + 1] && fragment[a] == 0; ++e) {
      const std::uint32_t b = cells.index[e];
      if (fragment[b] == 0 && joined.find(b) != joined.find(a)) boundary[a] = 1;
    }
  }
  std::vector<std::uint32_t> segment(n);
  for (std::uint32_t c = 0; c < n; ++c) segment[c] = joined.find(c);
  std::vector<std::uint32_t> label(points.raw.size());
  for (std::size_t k = 0; k < points.raw.size(); ++k) {
    const std::uint32_t c = cells.of_point[k];
    label[k] = segment[c];
    if (fragment[c] == 0 && boundary[c] == 0) continue;
    const float* q = &cloud.xyz[3 * static_cast<std::size_t>(points.raw[k])];
    const Eigen::Vector3d p(q[0], q[1], q[2]);
    double best = fragment[c] == 0 && own[c].valid
                      ? std::fabs(own[c].normal.dot(p - own[c].centroid))
                      : std::numeric_limits<double>::infinity();
    for (std::uint32_t e = cells.begin[c]; e < cells.begin[c + 1]; ++e) {
      const std::uint32_t b = cells.index[e];
      if (fragment[b] != 0) continue;
      const double distance = std::fabs(own[b].normal.dot(p - own[b].centroid));
      if (distance < best) {
        best = distance;
        label[k] = segment[b];
      }
    }
  }
  return label;
}

}  // namespace signature_slam::segmentation
