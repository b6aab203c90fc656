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

// An open-addressing table from voxels to rows (linear probing, at most half full).
class VoxelTable {
 public:
  explicit VoxelTable(const std::vector<Cell3>& voxels) : voxels_(voxels) {
    std::size_t size = 16;
    while (size < 2 * voxels.size()) size *= 2;
    mask_ = size - 1;
    slots_.assign(size, kNone);
    for (std::size_t r = 0; r < voxels.size(); ++r) {
      std::size_t s = hash(voxels[r]) & mask_;
      while (slots_[s] != kNone) s = (s + 1) & mask_;
      slots_[s] = static_cast<std::int32_t>(r);
    }
  }
  std::int32_t find(const Cell3& v) const {
    for (std::size_t s = hash(v) & mask_;; s = (s + 1) & mask_) {
      const std::int32_t r = slots_[s];
      if (r == kNone || voxels_[static_cast<std::size_t>(r)] == v) return r;
    }
  }

 private:
  static std::size_t hash(const Cell3& c) {
    const auto h = static_cast<std::uint64_t>(c[0]) * 0x9E3779B97F4A7C15ull ^
                   static_cast<std::uint64_t>(c[1]) * 0xC2B2AE3D27D4EB4Full ^
                   static_cast<std::uint64_t>(c[2]) * 0x165667B19E3779F9ull;
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
  const std::vector<Cell3>& voxels_;
  std::size_t mask_ = 0;
  std::vector<std::int32_t> slots_;
};

int direction(std::int64_t dx, std::int64_t dy, std::int64_t dz) {
  return static_cast<int>((dx + 1) + 3 * (dy + 1) + 9 * (dz + 1));
}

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
  // The rows around each row, by direction.
  const VoxelTable table(voxel);
  std::vector<std::int32_t> around(rows * kDirections, kNone);
  for (std::size_t r = 0; r < rows; ++r) {
    if (count[r] == 0) continue;
    for (std::int64_t dz = -1; dz <= 1; ++dz)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dx = -1; dx <= 1; ++dx)
          around[r * kDirections + static_cast<std::size_t>(direction(dx, dy, dz))] =
              table.find({voxel[r][0] + dx, voxel[r][1] + dy, voxel[r][2] + dz});
  }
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
  // Pass 2: cells, numbered in the order of their first raw points; slot[r][sub] with
  // sub = x + level (y + level z) inside the voxel.
  const auto max_level = static_cast<std::size_t>(subdivision);
  const std::size_t slots = max_level * max_level * max_level;
  std::vector<std::int32_t> slot(rows * slots, kNone);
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
    std::int32_t& c = slot[r * slots + (level[r] > 1 ? sub_of(p, r) : 0)];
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
  // Boxes on a common grid of `units` per voxel edge (a multiple of every level), closed, so that
  // two cells touch when their boxes intersect.
  std::int64_t units = 1;
  for (std::int64_t l = 2; l <= subdivision; ++l) units = std::lcm(units, l);
  std::vector<std::array<std::int64_t, 3>> low(cells.count());
  for (std::size_t r = 0; r < rows; ++r) {
    const std::int64_t l = level[r];
    const std::int64_t unit = units / l;
    for (std::size_t sub = 0; sub < static_cast<std::size_t>(l * l * l); ++sub) {
      const std::int32_t c = slot[r * slots + sub];
      if (c == kNone) continue;
      const auto u = static_cast<std::int64_t>(sub);
      const std::array<std::int64_t, 3> o = {u % l, (u / l) % l, u / (l * l)};
      for (int d = 0; d < 3; ++d)
        low[static_cast<std::size_t>(c)][d] = units * voxel[r][d] + unit * o[d];
    }
  }
  cells.begin.assign(cells.count() + 1, 0);
  for (std::size_t c = 0; c < cells.count(); ++c) {
    cells.begin[c] = static_cast<std::uint32_t>(cells.index.size());
    const std::uint32_t r = cells.row[c];
    const std::int64_t edge = units / level[r];
    const auto& a = low[c];
    for (int dir = 0; dir < kDirections; ++dir) {
      const std::array<std::int64_t, 3> step = {dir % 3 - 1, (dir / 3) % 3 - 1, dir / 9 - 1};
      // Only the voxels whose side the cell's box reaches.
      bool reaches = true;
      for (int d = 0; d < 3; ++d) {
        if (step[d] == 1) reaches = reaches && a[d] + edge == units * (voxel[r][d] + 1);
        if (step[d] == -1) reaches = reaches && a[d] == units * voxel[r][d];
      }
      const std::int32_t q = around[r * kDirections + static_cast<std::size_t>(dir)];
      if (!reaches || q == kNone) continue;
      const auto qr = static_cast<std::size_t>(q);
      const std::int64_t l = level[qr];
      const std::int64_t unit = units / l;
      // The cells of voxel q whose closed boxes meet [a, a + edge] on every axis.
      std::array<std::int64_t, 3> lo{}, hi{};
      for (int d = 0; d < 3; ++d) {
        const std::int64_t base = units * voxel[qr][d];
        lo[d] = std::max<std::int64_t>(0, (a[d] - base + unit - 1) / unit - 1);
        hi[d] = std::min<std::int64_t>(l - 1, (a[d] + edge - base) / unit);
      }
      for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
        for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
          for (std::int64_t x = lo[0]; x <= hi[0]; ++x) {
            const std::int32_t b = slot[qr * slots + static_cast<std::size_t>(x + l * (y + l * z))];
            if (b != kNone && static_cast<std::size_t>(b) != c)
              cells.index.push_back(static_cast<std::uint32_t>(b));
          }
    }
  }
  cells.begin[cells.count()] = static_cast<std::uint32_t>(cells.index.size());
  return cells;
}

}  // namespace signature_slam::segmentation
