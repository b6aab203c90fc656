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

// Per fragment cell, the cells it is compared across and whose planes its points may take: for
// every region with a cell within two steps of it through fragments, the nearest such cell. A
// crease leaves up to two fragment cells across it (each window reaches one cell beyond its own).
struct FragmentSides {
  std::vector<std::uint32_t> begin;  // sides of fragment c: index[begin[c] .. begin[c + 1])
  std::vector<std::uint32_t> index;
};

FragmentSides fragment_sides(const Cells& cells, const std::vector<std::uint32_t>& region,
                             const std::vector<std::uint8_t>& fragment) {
  const std::size_t n = cells.count();
  std::vector<Eigen::Vector3d> centroid(n);
  for (std::size_t c = 0; c < n; ++c) centroid[c] = cells.moments[c].mean();
  // Each fragment's neighbours that are not fragments, in neighbour order.
  FragmentSides next;
  next.begin.assign(n + 1, 0);
  for (std::uint32_t a = 0; a < n; ++a) {
    for (std::uint32_t e = cells.begin[a]; e < cells.begin[a + 1] && fragment[a] != 0; ++e) {
      if (fragment[cells.index[e]] == 0) next.index.push_back(cells.index[e]);
    }
    next.begin[a + 1] = static_cast<std::uint32_t>(next.index.size());
  }
  std::vector<std::uint32_t> seen(n, 0);  // the fragment + 1 that last met the cell
  FragmentSides out;
  out.begin.assign(n + 1, 0);
  for (std::uint32_t a = 0; a < n; ++a) {
    const std::size_t first = out.index.size();
    const auto side = [&](std::uint32_t b) {
      if (seen[b] == a + 1) return;
      seen[b] = a + 1;
      const auto same =
          std::find_if(out.index.begin() + static_cast<std::ptrdiff_t>(first), out.index.end(),
                       [&](std::uint32_t s) { return region[s] == region[b]; });
      if (same == out.index.end()) {
        out.index.push_back(b);
      } else if ((centroid[b] - centroid[a]).squaredNorm() <
                 (centroid[*same] - centroid[a]).squaredNorm()) {
        *same = b;
      }
    };
    for (std::uint32_t e = cells.begin[a]; e < cells.begin[a + 1] && fragment[a] != 0; ++e) {
      const std::uint32_t b = cells.index[e];
      if (fragment[b] == 0) {
        side(b);
        continue;
      }
      for (std::uint32_t f = next.begin[b]; f < next.begin[b + 1]; ++f) side(next.index[f]);
    }
    out.begin[a + 1] = static_cast<std::uint32_t>(out.index.size());
  }
  return out;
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
  // Stage 2: regions joined across their boundaries, between neighbouring cells and across
  // fragments: a crease leaves up to two fragment cells across it (each window reaches one cell
  // beyond its own), so each fragment compares the nearest cell of every region within two
  // steps of it through fragments.
  UnionFind joined(n);
  for (std::uint32_t c = 0; c < n; ++c) joined.join(c, region[c]);
  const auto test = [&](std::uint32_t a, std::uint32_t b) {
    if (joined.find(a) == joined.find(b)) return;  // already one segment: nothing to learn
    ++stats.boundary_pairs;
    const double reach = (own[a].centroid - own[b].centroid).norm();
    const double slack = config.smoothness * std::max(cells.size[a], cells.size[b]);
    if (!connects(own[a], own[b], reach, slack, cos_tolerance, config, false)) return;
    ++stats.joined_pairs;
    joined.join(a, b);
  };
  const FragmentSides sides = fragment_sides(cells, region, fragment);
  for (std::uint32_t a = 0; a < n; ++a) {
    for (std::uint32_t e = cells.begin[a]; e < cells.begin[a + 1] && fragment[a] == 0; ++e) {
      const std::uint32_t b = cells.index[e];
      if (b > a && region[b] != region[a] && fragment[b] == 0) test(a, b);
    }
    for (std::uint32_t i = sides.begin[a]; i < sides.begin[a + 1]; ++i)
      for (std::uint32_t j = i + 1; j < sides.begin[a + 1]; ++j)
        test(sides.index[i], sides.index[j]);
  }
  // Each raw point: its cell's segment, or, in a fragment or a cell on a segment boundary, the
  // segment of the nearest plane among the cell (when not a fragment), its region neighbours and
  // a fragment's sides.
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
    const auto nearer = [&](std::uint32_t b) {
      const double distance = std::fabs(own[b].normal.dot(p - own[b].centroid));
      if (distance < best) {
        best = distance;
        label[k] = segment[b];
      }
    };
    for (std::uint32_t e = cells.begin[c]; e < cells.begin[c + 1]; ++e)
      if (fragment[cells.index[e]] == 0) nearer(cells.index[e]);
    for (std::uint32_t i = sides.begin[c]; i < sides.begin[c + 1]; ++i) nearer(sides.index[i]);
  }
  return label;
}

}  // namespace signature_slam::segmentation
