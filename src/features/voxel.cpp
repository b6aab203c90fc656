// Range crop, non-finite removal and the voxel grid (thesis 4.1, Figure 10 "Downsampling";
// MODEL.md section 1), and the colour bins of the colour signature.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "features/sort.hpp"
#include "features/stages.hpp"
#include "signature_slam/features/features.hpp"

namespace signature_slam {

int colour_bin(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  const int hi = std::max({r, g, b});
  const int lo = std::min({r, g, b});
  if (hi < 51) return 0;                            // v = hi / 255 < 0.2: black
  if (5 * (hi - lo) < hi) return hi < 192 ? 1 : 2;  // s < 0.2: grey below v = 0.75, else white
  const double chroma = hi - lo;
  double hue = 0.0;  // degrees
  if (hi == r) {
    hue = 60.0 * std::fmod((g - b) / chroma + 6.0, 6.0);
  } else if (hi == g) {
    hue = 60.0 * ((b - r) / chroma + 2.0);
  } else {
    hue = 60.0 * ((r - g) / chroma + 4.0);
  }
  const int sector = static_cast<int>(std::fmod(hue + 30.0, 360.0) / 60.0);
  return 3 + std::min(sector, 5);
}

namespace features {

std::vector<std::uint32_t> crop(const RawCloud& cloud, double min_depth, double max_depth,
                                std::size_t& finite) {
  std::vector<std::uint32_t> kept;
  kept.reserve(cloud.size());
  finite = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const float* p = &cloud.xyz[3 * i];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) continue;
    ++finite;
    if (p[2] < min_depth || p[2] > max_depth) continue;
    kept.push_back(static_cast<std::uint32_t>(i));
  }
  return kept;
}

namespace {

// Integer voxel coordinates exactly as pcl::VoxelGrid computes them (float arithmetic).
std::array<std::int64_t, 3> voxel_of(const float* p, float inv_leaf) {
  return {detail::floor_to_int(p[0] * inv_leaf), detail::floor_to_int(p[1] * inv_leaf),
          detail::floor_to_int(p[2] * inv_leaf)};
}

// Centroid and mean colour of each voxel (its raw points are order[start[v] .. start[v + 1]) of
// `indices`), summed in sorted order by one thread, so the result does not depend on `threads`.
void accumulate_voxels(const RawCloud& cloud, const std::vector<std::uint32_t>& indices,
                       const std::vector<std::uint32_t>& order,
                       const std::vector<std::size_t>& start, VoxelGrid& grid, int threads) {
  const auto voxels = static_cast<std::ptrdiff_t>(start.size() - 1);
  const bool colour = cloud.has_colour();
  grid.points.resize(voxels, 3);
  if (colour) grid.rgb.resize(3 * static_cast<std::size_t>(voxels));
#pragma omp parallel for schedule(dynamic, 256) num_threads(threads) if (voxels > 2000)
  for (std::ptrdiff_t v = 0; v < voxels; ++v) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::array<std::uint32_t, 3> rgb{};
    const auto u = static_cast<std::size_t>(v);
    for (std::size_t s = start[u]; s < start[u + 1]; ++s) {
      const std::uint32_t raw = indices[order[s]];
      sum += Eigen::Vector3d(cloud.xyz[3 * raw], cloud.xyz[3 * raw + 1], cloud.xyz[3 * raw + 2]);
      for (std::size_t d = 0; colour && d < 3; ++d) rgb[d] += cloud.rgb[3 * raw + d];
      grid.of_raw[raw] = static_cast<std::int32_t>(v);
    }
    const auto count = static_cast<std::uint32_t>(start[u + 1] - start[u]);
    grid.points.row(v) = (sum / count).cast<float>().transpose();
    for (std::size_t d = 0; colour && d < 3; ++d) {
      grid.rgb[3 * u + d] = static_cast<std::uint8_t>((rgb[d] + count / 2) / count);
    }
  }
}

}  // namespace

VoxelGrid voxel_downsample(const RawCloud& cloud, const std::vector<std::uint32_t>& indices,
                           double leaf, int threads) {
  VoxelGrid grid;
  grid.of_raw.assign(cloud.size(), -1);
  if (indices.empty()) return grid;
  const float inv_leaf = 1.0f / static_cast<float>(leaf);
  const auto n = static_cast<std::ptrdiff_t>(indices.size());
  std::vector<std::array<std::int64_t, 3>> ijk(indices.size());
#pragma omp parallel for schedule(static) num_threads(threads) if (n > 20000)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    ijk[static_cast<std::size_t>(i)] =
        voxel_of(&cloud.xyz[3 * indices[static_cast<std::size_t>(i)]], inv_leaf);
  }
  std::array<std::int64_t, 3> lo = ijk[0], hi = ijk[0];
  for (const auto& v : ijk) {
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], v[d]);
      hi[d] = std::max(hi[d], v[d]);
    }
  }
  const double cells = static_cast<double>(hi[0] - lo[0] + 1) *
                       static_cast<double>(hi[1] - lo[1] + 1) *
                       static_cast<double>(hi[2] - lo[2] + 1);
  if (cells > 4.0e18) {
    double largest = 0.0;  // m, the largest coordinate (as voxel index times leaf)
    for (int d = 0; d < 3; ++d) {
      largest = std::max({largest, std::abs(static_cast<double>(lo[d]) * leaf),
                          std::abs(static_cast<double>(hi[d]) * leaf)});
    }
    throw std::invalid_argument("features: the cloud spans more than 4e18 voxels of leaf " +
                                std::to_string(leaf) + " m (a coordinate reaches " +
                                std::to_string(largest) + " m)");
  }
  const auto nx = static_cast<std::uint64_t>(hi[0] - lo[0] + 1);
  const auto nxy = nx * static_cast<std::uint64_t>(hi[1] - lo[1] + 1);
  std::vector<std::uint64_t> keys(indices.size());
  for (std::size_t i = 0; i < indices.size(); ++i) {
    keys[i] = static_cast<std::uint64_t>(ijk[i][0] - lo[0]) +
              nx * static_cast<std::uint64_t>(ijk[i][1] - lo[1]) +
              nxy * static_cast<std::uint64_t>(ijk[i][2] - lo[2]);
  }
  const std::vector<std::uint32_t> order = detail::sort_by_key(keys);
  std::vector<std::size_t> start;  // first position in `order` of each voxel, then the end
  for (std::size_t s = 0; s < order.size(); ++s) {
    if (s == 0 || keys[order[s]] != keys[order[s - 1]]) start.push_back(s);
  }
  start.push_back(order.size());
  accumulate_voxels(cloud, indices, order, start, grid, threads);
  return grid;
}

}  // namespace features
}  // namespace signature_slam
