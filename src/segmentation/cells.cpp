// Surface cells of a frame's voxels and their neighbourhood graph (cells.hpp).
#include "segmentation/cells.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>

namespace signature_slam::segmentation {
namespace {

constexpr std::int32_t kNone = -1;
constexpr int kDirections = 27;  // (dx + 1) + 3 (dy + 1) + 9 (dz + 1), 13 is the cell itself

using Cell3 = std::array<std::int64_t, 3>;

// floor(x) for a finite float, inline (std::floor is a library call here).
std::int64_t floor_to_int(float x) {
  const auto i = static_cast<std::int64_t>(x);
  return i - (static_cast<float>(i) > x ? 1 : 0);
}

// The voxel of a point exactly as the feature stage computes it: floor(p * (1 / leaf)) in float.
Cell3 voxel_of(const float* p, float inv) {
  return {floor_to_int(p[0] * inv), floor_to_int(p[1] * inv), floor_to_int(p[2] * inv)};
}

// Component-wise (std::array's == goes through memcmp).
bool same(const Cell3& a, const Cell3& b) {
  return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
}

// Lexicographic order of voxels by (z, y, x), which a translation keeps.
bool before(const Cell3& a, const Cell3& b) {
  if (a[2] != b[2]) return a[2] < b[2];
  if (a[1] != b[1]) return a[1] < b[1];
  return a[0] < b[0];
}

// The row of each row's voxel's 26 neighbours and its own, by direction (kNone: no row there;
// several rows in one voxel: the first). Rows sorted by voxel, then each direction is one merge
// of the shifted voxels, in the same order, with the unshifted ones.
std::vector<std::int32_t> rows_around(const std::vector<Cell3>& voxel,
                                      const std::vector<std::uint32_t>& count) {
  const std::size_t rows = voxel.size();
  std::vector<std::uint32_t> order(rows);
  std::iota(order.begin(), order.end(), 0u);
  const auto less = [&](std::uint32_t a, std::uint32_t b) {
    return before(voxel[a], voxel[b]) || (same(voxel[a], voxel[b]) && a < b);
  };
  if (!std::is_sorted(order.begin(), order.end(), less))
    std::sort(order.begin(), order.end(), less);
  std::array<Cell3, kDirections> step{};
  for (int dir = 0; dir < kDirections; ++dir)
    step[dir] = {dir % 3 - 1, (dir / 3) % 3 - 1, dir / 9 - 1};
  // Per direction: the position in `order` of the first voxel not before the shifted one.
  std::array<std::size_t, kDirections> j{};
  std::vector<std::int32_t> around(rows * kDirections, kNone);
  for (const std::uint32_t r : order) {
    if (count[r] == 0) continue;
    for (int dir = 0; dir < kDirections; ++dir) {
      const Cell3 target = {voxel[r][0] + step[dir][0], voxel[r][1] + step[dir][1],
                            voxel[r][2] + step[dir][2]};
      std::size_t& k = j[dir];
      while (k < rows && before(voxel[order[k]], target)) ++k;
      if (k < rows && same(voxel[order[k]], target)) {
        around[r * kDirections + static_cast<std::size_t>(dir)] =
            static_cast<std::int32_t>(order[k]);
      }
    }
  }
  return around;
}

// Two voxels side by side at `step` (-1, 0, 1) along an axis, split into l_r and l_q cells per
// edge: the range of the second's cells whose closed boxes meet the first's cell `o` along that
// axis. Boxes sit on a common grid of `units` = lcm(1 .. subdivision) per voxel edge; the range
// depends on nothing else, so it is tabulated once and the neighbour loop needs no division.
class Overlaps {
 public:
  struct Span {
    std::int32_t lo = 0, hi = -1;
  };

  explicit Overlaps(int subdivision) : n_(subdivision) {
    std::int32_t units = 1;
    for (std::int32_t l = 2; l <= n_; ++l) units = std::lcm(units, l);
    spans_.resize(static_cast<std::size_t>(n_ * n_ * n_ * 3));
    for (std::int32_t lr = 1; lr <= n_; ++lr)
      for (std::int32_t lq = 1; lq <= n_; ++lq)
        for (std::int32_t o = 0; o < lr; ++o)
          for (std::int32_t step = -1; step <= 1; ++step) {
            const std::int32_t edge = units / lr, unit = units / lq;
            const std::int32_t a = edge * o - units * step;  // the cell's low side, from q's
            Span& span = spans_[index(lr, lq, o, step)];
            span.lo = std::max(0, (a + unit - 1) / unit - 1);
            span.hi = std::min(lq - 1, (a + edge) / unit);
          }
  }

  const Span& at(std::int32_t lr, std::int32_t lq, std::int32_t o, std::int32_t step) const {
    return spans_[index(lr, lq, o, step)];
  }

 private:
  std::size_t index(std::int32_t lr, std::int32_t lq, std::int32_t o, std::int32_t step) const {
    return static_cast<std::size_t>(((((lr - 1) * n_ + (lq - 1)) * n_ + o) * 3) + step + 1);
  }

  std::int32_t n_;
  std::vector<Span> spans_;
};

}  // namespace

Plane fit_plane(const Moments& m, const Eigen::Vector3d& reference) {
  Plane plane;
  if (m.n < 3.0) return plane;
  const Eigen::Vector3d mean = m.mean();
  plane.centroid = reference + mean;
  Eigen::Matrix3d scatter;
  scatter << m.s[3], m.s[4], m.s[5], m.s[4], m.s[6], m.s[7], m.s[5], m.s[7], m.s[8];
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(scatter / m.n - mean * mean.transpose());
  plane.normal = eig.eigenvectors().col(0);
  plane.residual = std::max(0.0, eig.eigenvalues()[0]);
  plane.spread = std::max(0.0, eig.eigenvalues()[1]);
  if (!plane.normal.allFinite()) return plane;
  if (plane.normal.dot(-plane.centroid) < 0.0) plane.normal = -plane.normal;
  plane.valid = true;
  return plane;
}

Cells build_cells(const RawCloud& cloud, const RowPoints& points, std::size_t rows, double leaf,
                  int subdivision, double depth_noise, double max_tilt) {
  Cells cells;
  const std::size_t m = points.raw.size();
  cells.of_point.resize(m);
  const float inv_leaf = 1.0f / static_cast<float>(leaf);
  // Pass 1: each row's voxel, point count and mean depth.
  std::vector<Cell3> voxel(rows);
  std::vector<std::uint32_t> count(rows, 0);
  std::vector<double> depth(rows, 0.0);
  for (std::size_t k = 0; k < m; ++k) {
    const std::uint32_t r = points.row[k];
    const float* p = &cloud.xyz[3 * static_cast<std::size_t>(points.raw[k])];
    if (count[r]++ == 0) voxel[r] = voxel_of(p, inv_leaf);
    depth[r] += p[2];
  }
  if (m > 0) {
    const float* p = &cloud.xyz[3 * static_cast<std::size_t>(points.raw[0])];
    cells.reference = Eigen::Vector3d(p[0], p[1], p[2]);
  }
  const std::vector<std::int32_t> around = rows_around(voxel, count);
  // Each voxel's level: the most cells per edge, up to `subdivision`, for which a plane through a
  // window of 3 x 3 x 3 cells (width 3 leaf / level) keeps its tilt error below max_tilt. The
  // window holds (3 / level)^2 of a whole voxel's points; the densest voxel around stands for a
  // whole one (a voxel on an object's outline is only partly covered).
  std::vector<std::int64_t> level(rows, 1);
  for (std::size_t r = 0; r < rows; ++r) {
    if (count[r] == 0) continue;
    std::uint32_t whole = 0;
    for (int dir = 0; dir < kDirections; ++dir) {
      const std::int32_t q = around[r * kDirections + static_cast<std::size_t>(dir)];
      if (q != kNone) whole = std::max(whole, count[static_cast<std::size_t>(q)]);
    }
    const double z = depth[r] / count[r];
    for (int d = subdivision; d > 1; --d) {
      const double window = 3.0 * leaf / d;
      const double expected = whole * (3.0 / d) * (3.0 / d);
      if (std::sqrt(12.0) * depth_noise * z * z / (window * std::sqrt(expected)) <= max_tilt) {
        level[r] = d;
        break;
      }
    }
    cells.fine_rows += level[r] > 1 ? 1 : 0;
  }
  // Pass 2: cells, numbered in the order of their first raw points; row r's slots start at
  // first[r], sub = x + level (y + level z) inside the voxel.
  std::vector<std::size_t> first(rows + 1, 0);
  for (std::size_t r = 0; r < rows; ++r) {
    first[r + 1] = first[r] + static_cast<std::size_t>(level[r] * level[r] * level[r]);
  }
  std::vector<std::int32_t> slot(first[rows], kNone);
  const auto sub_of = [&](const float* p, std::size_t r) {
    const std::int64_t l = level[r];
    const float inv = inv_leaf * static_cast<float>(l);
    std::size_t sub = 0;
    for (int d = 2; d >= 0; --d) {
      const std::int64_t f = floor_to_int(p[d] * inv) - l * voxel[r][d];
      sub = sub * static_cast<std::size_t>(l) +
            static_cast<std::size_t>(std::clamp<std::int64_t>(f, 0, l - 1));
    }
    return sub;
  };
  for (std::size_t k = 0; k < m; ++k) {
    const std::uint32_t r = points.row[k];
    const float* p = &cloud.xyz[3 * static_cast<std::size_t>(points.raw[k])];
    std::int32_t& c = slot[first[r] + (level[r] > 1 ? sub_of(p, r) : 0)];
    if (c == kNone) {
      c = static_cast<std::int32_t>(cells.row.size());
      cells.row.push_back(r);
      cells.size.push_back(leaf / static_cast<double>(level[r]));
      cells.moments.emplace_back();
    }
    cells.moments[static_cast<std::size_t>(c)].add(
        p[0] - cells.reference[0], p[1] - cells.reference[1], p[2] - cells.reference[2]);
    cells.of_point[k] = static_cast<std::uint32_t>(c);
  }
  // Each cell's position inside its voxel, per axis 0 .. level - 1.
  std::vector<std::array<std::int32_t, 3>> offset(cells.count());
  for (std::size_t r = 0; r < rows; ++r) {
    const auto l = static_cast<std::int32_t>(level[r]);
    for (std::int32_t sub = 0; sub < l * l * l; ++sub) {
      const std::int32_t c = slot[first[r] + static_cast<std::size_t>(sub)];
      if (c != kNone) offset[static_cast<std::size_t>(c)] = {sub % l, (sub / l) % l, sub / (l * l)};
    }
  }
  const Overlaps overlaps(subdivision);
  cells.begin.assign(cells.count() + 1, 0);
  for (std::size_t c = 0; c < cells.count(); ++c) {
    cells.begin[c] = static_cast<std::uint32_t>(cells.index.size());
    const std::uint32_t r = cells.row[c];
    const auto lr = static_cast<std::int32_t>(level[r]);
    const auto& o = offset[c];
    for (int dir = 0; dir < kDirections; ++dir) {
      const std::array<std::int32_t, 3> step = {dir % 3 - 1, (dir / 3) % 3 - 1, dir / 9 - 1};
      // Only the voxels whose side the cell's box reaches.
      bool reaches = true;
      for (int d = 0; d < 3; ++d) {
        if (step[d] == 1) reaches = reaches && o[d] == lr - 1;
        if (step[d] == -1) reaches = reaches && o[d] == 0;
      }
      const std::int32_t q = around[r * kDirections + static_cast<std::size_t>(dir)];
      if (!reaches || q == kNone) continue;
      const auto qr = static_cast<std::size_t>(q);
      const auto l = static_cast<std::int32_t>(level[qr]);
      // The cells of voxel q whose closed boxes meet the cell's on every axis.
      std::array<Overlaps::Span, 3> span{};
      for (int d = 0; d < 3; ++d) span[d] = overlaps.at(lr, l, o[d], step[d]);
      for (std::int32_t z = span[2].lo; z <= span[2].hi; ++z)
        for (std::int32_t y = span[1].lo; y <= span[1].hi; ++y)
          for (std::int32_t x = span[0].lo; x <= span[0].hi; ++x) {
            const std::int32_t b = slot[first[qr] + static_cast<std::size_t>(x + l * (y + l * z))];
            if (b != kNone && static_cast<std::size_t>(b) != c)
              cells.index.push_back(static_cast<std::uint32_t>(b));
          }
    }
  }
  cells.begin[cells.count()] = static_cast<std::uint32_t>(cells.index.size());
  return cells;
}

}  // namespace signature_slam::segmentation
