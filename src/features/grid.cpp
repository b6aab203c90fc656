// A uniform grid over the voxel centroids: one radius search per point serves normals, FPFH and
// colour, and exact k-nearest queries.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "features/sort.hpp"
#include "features/stages.hpp"

namespace signature_slam::features {

PointGrid::PointGrid(const PointsF& points, float cell)
    : points_(points), inv_cell_(1.0f / cell), cell_(cell) {
  if (!(cell > 0.0f)) throw std::invalid_argument("features: grid cell must be > 0");
  const auto n = static_cast<std::uint32_t>(points.rows());
  if (n == 0) return;
  std::array<std::int64_t, 3> hi{};
  for (int d = 0; d < 3; ++d) {
    min_[d] = std::numeric_limits<std::int64_t>::max();
    hi[d] = std::numeric_limits<std::int64_t>::min();
  }
  for (std::uint32_t p = 0; p < n; ++p) {
    for (int d = 0; d < 3; ++d) {
      const std::int64_t c = detail::floor_to_int(points(p, d) * inv_cell_);
      min_[d] = std::min(min_[d], c);
      hi[d] = std::max(hi[d], c);
    }
  }
  for (int d = 0; d < 3; ++d) dims_[d] = hi[d] - min_[d] + 1;
  if (static_cast<double>(dims_[0]) * static_cast<double>(dims_[1]) *
          static_cast<double>(dims_[2]) >
      4.0e18) {
    throw std::invalid_argument("features: the points span more than 4e18 grid cells of " +
                                std::to_string(cell) + " m");
  }
  std::vector<std::uint64_t> keys(n);
  for (std::uint32_t p = 0; p < n; ++p) keys[p] = key(cell_of(p));
  order_ = detail::sort_by_key(keys);
  keys_.resize(n);
  sorted_.resize(n, 3);
  for (std::uint32_t i = 0; i < n; ++i) {
    keys_[i] = keys[order_[i]];
    sorted_.row(i) = points.row(order_[i]);
  }
}

std::array<std::int64_t, 3> PointGrid::cell_of(const float* xyz) const {
  std::array<std::int64_t, 3> c{};
  for (int d = 0; d < 3; ++d) c[d] = detail::floor_to_int(xyz[d] * inv_cell_) - min_[d];
  return c;
}

std::uint64_t PointGrid::key(const std::array<std::int64_t, 3>& c) const {
  return static_cast<std::uint64_t>(c[0] + dims_[0] * (c[1] + dims_[1] * c[2]));
}

PointGrid::Range PointGrid::row(std::int64_t c0, std::int64_t span, std::int64_t c1,
                                std::int64_t c2) const {
  if (c1 < 0 || c1 >= dims_[1] || c2 < 0 || c2 >= dims_[2]) return {0, 0};
  const std::int64_t a = std::max<std::int64_t>(c0, 0);
  const std::int64_t b = std::min<std::int64_t>(c0 + span, dims_[0] - 1);
  if (a > b) return {0, 0};
  const auto first = std::lower_bound(keys_.begin(), keys_.end(), key({a, c1, c2}));
  const auto last = std::upper_bound(first, keys_.end(), key({b, c1, c2}));
  return {static_cast<std::size_t>(first - keys_.begin()),
          static_cast<std::size_t>(last - keys_.begin())};
}

std::array<PointGrid::Range, 9> PointGrid::rows_around(
    const std::array<std::int64_t, 3>& home) const {
  std::array<Range, 9> ranges{};
  for (int dz = -1, r = 0; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy) ranges[r++] = row(home[0] - 1, 2, home[1] + dy, home[2] + dz);
  return ranges;
}

Neighbourhoods PointGrid::radius_neighbours(float radius, int threads) const {
  if (radius > cell_) throw std::invalid_argument("features: search radius exceeds grid cell");
  const std::size_t n = order_.size();
  Neighbourhoods nb;
  nb.begin.assign(n, 0);
  nb.end.assign(n, 0);
  // Runs of equal key in order_ are the occupied cells; chunks of cells are the parallel work.
  std::vector<std::size_t> cell_start;
  for (std::size_t i = 0; i < n; ++i) {
    if (i == 0 || keys_[i] != keys_[i - 1]) cell_start.push_back(i);
  }
  cell_start.push_back(n);
  const std::size_t cells = cell_start.size() - 1;
  constexpr std::size_t kChunks = 64;
  std::vector<std::vector<std::uint32_t>> chunk_index(kChunks);
  std::vector<std::vector<float>> chunk_dist(kChunks);
  const float r2 = radius * radius;
#pragma omp parallel for schedule(dynamic) num_threads(threads) if (n > 1000)
  for (std::size_t chunk = 0; chunk < kChunks; ++chunk) {
    auto& out_index = chunk_index[chunk];
    auto& out_dist = chunk_dist[chunk];
    for (std::size_t c = chunk * cells / kChunks; c < (chunk + 1) * cells / kChunks; ++c) {
      const std::array<Range, 9> ranges = rows_around(cell_of(order_[cell_start[c]]));
      for (std::size_t i = cell_start[c]; i < cell_start[c + 1]; ++i) {
        const std::uint32_t p = order_[i];
        const float px = sorted_(i, 0), py = sorted_(i, 1), pz = sorted_(i, 2);
        nb.begin[p] = static_cast<std::uint32_t>(out_index.size());
        for (const auto& range : ranges) {
          for (std::size_t j = range.first; j < range.second; ++j) {
            const float dx = sorted_(j, 0) - px, dy = sorted_(j, 1) - py, dz = sorted_(j, 2) - pz;
            const float d2 = dx * dx + dy * dy + dz * dz;
            if (d2 <= r2) {
              out_index.push_back(order_[j]);
              out_dist.push_back(d2);
            }
          }
        }
        nb.end[p] = static_cast<std::uint32_t>(out_index.size());
      }
    }
  }
  std::vector<std::uint32_t> shift(kChunks + 1, 0);
  for (std::size_t chunk = 0; chunk < kChunks; ++chunk) {
    shift[chunk + 1] = shift[chunk] + static_cast<std::uint32_t>(chunk_index[chunk].size());
  }
  nb.index.reserve(shift[kChunks]);
  nb.sq_dist.reserve(shift[kChunks]);
  for (std::size_t chunk = 0; chunk < kChunks; ++chunk) {
    nb.index.insert(nb.index.end(), chunk_index[chunk].begin(), chunk_index[chunk].end());
    nb.sq_dist.insert(nb.sq_dist.end(), chunk_dist[chunk].begin(), chunk_dist[chunk].end());
    for (std::size_t c = chunk * cells / kChunks; c < (chunk + 1) * cells / kChunks; ++c) {
      for (std::size_t i = cell_start[c]; i < cell_start[c + 1]; ++i) {
        nb.begin[order_[i]] += shift[chunk];
        nb.end[order_[i]] += shift[chunk];
      }
    }
  }
  return nb;
}

std::vector<std::uint32_t> PointGrid::within(const Eigen::Vector3f& q, float radius) const {
  if (radius > cell_) throw std::invalid_argument("features: search radius exceeds grid cell");
  std::vector<std::uint32_t> found;
  if (order_.empty()) return found;
  const float r2 = radius * radius;
  for (const Range& range : rows_around(cell_of(q.data()))) {
    for (std::size_t j = range.first; j < range.second; ++j) {
      const float dx = sorted_(j, 0) - q[0], dy = sorted_(j, 1) - q[1], dz = sorted_(j, 2) - q[2];
      if (dx * dx + dy * dy + dz * dz <= r2) found.push_back(order_[j]);
    }
  }
  return found;
}

std::vector<std::uint32_t> PointGrid::k_nearest(std::uint32_t p, int k,
                                                const std::vector<std::uint8_t>& usable) const {
  const auto home = cell_of(p);
  const std::int64_t reach = std::max({dims_[0], dims_[1], dims_[2]});
  const auto want = static_cast<std::size_t>(k);
  std::vector<std::pair<float, std::uint32_t>> found;
  for (std::int64_t r = 1;; ++r) {
    found.clear();
    for (std::int64_t dz = -r; dz <= r; ++dz) {
      for (std::int64_t dy = -r; dy <= r; ++dy) {
        const auto range = row(home[0] - r, 2 * r, home[1] + dy, home[2] + dz);
        for (std::size_t j = range.first; j < range.second; ++j) {
          const std::uint32_t q = order_[j];
          if (usable[q] == 0) continue;
          found.emplace_back((points_.row(q) - points_.row(p)).squaredNorm(), q);
        }
      }
    }
    const std::size_t take = std::min(want, found.size());
    std::partial_sort(found.begin(), found.begin() + static_cast<std::ptrdiff_t>(take),
                      found.end());
    // Every point outside the searched cube is farther than r cells from p.
    const float bound = static_cast<float>(r) * cell_;
    if (r >= reach || (take == want && (take == 0 || found[take - 1].first <= bound * bound))) {
      std::vector<std::uint32_t> out(take);
      for (std::size_t i = 0; i < take; ++i) out[i] = found[i].second;
      return out;
    }
  }
}

}  // namespace signature_slam::features
