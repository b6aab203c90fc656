// Range crop, non-finite removal and the voxel grid in one pass over the raw cloud
// (docs/model.md section 1, stages 1-2), and the colour bins of the colour signature.
//
// The pass hashes each point's voxel; in an organised cloud neighbouring pixels mostly share a
// voxel, so the last voxel is checked first and the table is consulted about once per voxel and
// image row. Only the occupied voxels are sorted (into pcl::VoxelGrid's order), never the points.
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
namespace {

// Voxel indices p / leaf must stay within +-2^30 (int32, and extents that fit int64): beyond it
// the cloud is rejected before any float is cast to an integer.
constexpr float kMaxIndex = 1073741824.0f;

// The raw cloud is cut into this many contiguous parts, scanned in parallel and merged in order,
// so the result does not depend on the number of threads.
constexpr std::size_t kParts = 4;

using Ijk = std::array<std::int32_t, 3>;

// Component-wise (std::array's == goes through memcmp).
inline bool same(const Ijk& a, const Ijk& b) {
  return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
}

// std::floor of |x| < 2^30 (checked by the caller), without a libm call.
inline std::int32_t floor_index(float x) {
  const auto i = static_cast<std::int32_t>(x);
  return i - (static_cast<float>(i) > x ? 1 : 0);
}

// A voxel and its index in a table (-1: none).
struct Slot {
  Ijk ijk{};
  std::int32_t id = -1;
};

struct Voxel {
  Ijk ijk{};
  std::uint32_t count = 0;
  std::array<double, 3> sum{};         // m, raw coordinates summed in raw-index order
  std::array<std::uint32_t, 3> rgb{};  // 0-255 levels, summed
};

// Voxels in the order they were first met, and an open-addressing hash from voxel indices to
// their position in that order (each slot holds its key, so a probe reads one slot).
class VoxelTable {
 public:
  std::vector<Voxel> voxels;

  explicit VoxelTable(std::size_t expected) {
    voxels.reserve(expected);
    std::size_t slots = 1024;
    while (slots < 2 * expected) slots *= 2;
    slots_.resize(slots);
  }

  std::int32_t find_or_add(const Ijk& ijk) {
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t s = hash(ijk) & mask;; s = (s + 1) & mask) {
      Slot& slot = slots_[s];
      if (slot.id < 0) {
        slot = {ijk, static_cast<std::int32_t>(voxels.size())};
        voxels.push_back(Voxel{ijk, 0, {}, {}});
        if (2 * voxels.size() > slots_.size()) grow();
        return static_cast<std::int32_t>(voxels.size() - 1);
      }
      if (same(slot.ijk, ijk)) return slot.id;
    }
  }

 private:
  static std::size_t hash(const Ijk& c) {
    const std::uint64_t h = static_cast<std::uint32_t>(c[0]) * 0x9E3779B97F4A7C15ull ^
                            static_cast<std::uint32_t>(c[1]) * 0xC2B2AE3D27D4EB4Full ^
                            static_cast<std::uint32_t>(c[2]) * 0x165667B19E3779F9ull;
    return static_cast<std::size_t>(h >> 32);
  }

  void grow() {
    slots_.assign(2 * slots_.size(), Slot{});
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t v = 0; v < voxels.size(); ++v) {
      std::size_t s = hash(voxels[v].ijk) & mask;
      while (slots_[s].id >= 0) s = (s + 1) & mask;
      slots_[s] = {voxels[v].ijk, static_cast<std::int32_t>(v)};
    }
  }

  std::vector<Slot> slots_;
};

// Raw points per voxel that a part's table is sized for (a Kinect frame at 3 cm has about 8);
// the table grows past it when needed.
constexpr std::size_t kPointsPerVoxel = 6;

struct Part {
  std::size_t begin = 0, end = 0;  // raw indices
  VoxelTable table;
  std::size_t finite = 0, in_range = 0;
  bool overflow = false;  // a finite point beyond kMaxIndex leaves

  Part(std::size_t b, std::size_t e) : begin(b), end(e), table((e - b) / kPointsPerVoxel) {}
};

// The float bounds equivalent to comparing a float z with the double [min_depth, max_depth].
std::array<float, 2> depth_bounds(double min_depth, double max_depth) {
  float lo = static_cast<float>(min_depth), hi = static_cast<float>(max_depth);
  if (static_cast<double>(lo) < min_depth) lo = std::nextafter(lo, HUGE_VALF);
  if (static_cast<double>(hi) > max_depth) hi = std::nextafter(hi, -HUGE_VALF);
  return {lo, hi};
}

// Stages 1-2 over the raw points [part.begin, part.end): of_raw gets each kept point's voxel
// within the part's table. A run of consecutive points in one voxel is summed (in raw-index
// order) before it is added to the voxel. In an organised cloud a point whose voxel is not its
// left neighbour's is looked up first in the voxel of the pixel above it (of_raw one row up).
void scan(const RawCloud& cloud, const std::array<float, 2>& depth, float inv_leaf, Part& part,
          std::int32_t* of_raw) {
  const float* xyz = cloud.xyz.data();
  const std::uint8_t* rgb = cloud.has_colour() ? cloud.rgb.data() : nullptr;
  std::size_t out_of_range = 0, in_range = 0;
  std::int32_t id = -1;
  Ijk last{};
  // In an organised cloud the pixel above is looked up once this part has scanned a row.
  const std::size_t width = cloud.height > 1 ? cloud.width : 0;
  const std::size_t above_from = width > 0 ? part.begin + width : part.end;
  std::uint32_t count = 0, r = 0, g = 0, b = 0;
  double sx = 0.0, sy = 0.0, sz = 0.0;
  const auto flush = [&] {
    if (id < 0) return;
    Voxel& v = part.table.voxels[static_cast<std::size_t>(id)];
    v.count += count;
    v.sum[0] += sx;
    v.sum[1] += sy;
    v.sum[2] += sz;
    v.rgb[0] += r;
    v.rgb[1] += g;
    v.rgb[2] += b;
    count = r = g = b = 0;
    sx = sy = sz = 0.0;
  };
  for (std::size_t i = part.begin; i < part.end; ++i) {
    const float x = xyz[3 * i], y = xyz[3 * i + 1], z = xyz[3 * i + 2];
    const float ix = x * inv_leaf, iy = y * inv_leaf, iz = z * inv_leaf;
    // NaN fails every comparison; an infinite x or y fails the index range.
    if (!(z >= depth[0] && z <= depth[1])) {
      out_of_range += std::isfinite(x) && std::isfinite(y) && std::isfinite(z) ? 1 : 0;
      continue;
    }
    if (!(std::fabs(ix) < kMaxIndex && std::fabs(iy) < kMaxIndex && iz < kMaxIndex)) {
      part.overflow = part.overflow || (std::isfinite(x) && std::isfinite(y));
      continue;
    }
    ++in_range;
    const Ijk ijk = {floor_index(ix), floor_index(iy), floor_index(iz)};
    if (id < 0 || !same(ijk, last)) {
      flush();
      const std::int32_t up = i >= above_from ? of_raw[i - width] : -1;
      id = up >= 0 && same(part.table.voxels[static_cast<std::size_t>(up)].ijk, ijk)
               ? up
               : part.table.find_or_add(ijk);
      last = ijk;
    }
    ++count;
    sx += static_cast<double>(x);
    sy += static_cast<double>(y);
    sz += static_cast<double>(z);
    if (rgb != nullptr) {
      r += rgb[3 * i];
      g += rgb[3 * i + 1];
      b += rgb[3 * i + 2];
    }
    of_raw[i] = id;
  }
  flush();
  part.in_range = in_range;
  part.finite = in_range + out_of_range;
}

// The voxels of all parts in pcl::VoxelGrid's order, by (i - i_min) + nx ((j - j_min) +
// ny (k - k_min)); a voxel met by several parts appears once per part, those entries adjacent
// and in part order. Entry e is voxel e - first[q] of part q, first[q] <= e < first[q + 1].
std::vector<std::uint32_t> pcl_order(const std::vector<Part>& parts,
                                     const std::vector<std::size_t>& first,
                                     std::vector<std::uint64_t>& keys, double leaf) {
  Ijk lo{}, hi{};
  bool any = false;
  for (const Part& part : parts) {
    for (const Voxel& v : part.table.voxels) {
      for (int d = 0; d < 3; ++d) {
        lo[d] = any ? std::min(lo[d], v.ijk[d]) : v.ijk[d];
        hi[d] = any ? std::max(hi[d], v.ijk[d]) : v.ijk[d];
      }
      any = true;
    }
  }
  std::array<std::uint64_t, 3> n{};
  for (int d = 0; d < 3; ++d) {
    n[d] = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi[d]) - lo[d] + 1);
  }
  if (static_cast<double>(n[0]) * static_cast<double>(n[1]) * static_cast<double>(n[2]) > 4.0e18) {
    throw std::invalid_argument("features: leaf " + std::to_string(leaf) +
                                " m is too small for the cloud's extent (voxel index overflow)");
  }
  keys.resize(first.back());
  for (std::size_t q = 0; q < parts.size(); ++q) {
    for (std::size_t v = 0; v < parts[q].table.voxels.size(); ++v) {
      const Ijk& c = parts[q].table.voxels[v].ijk;
      keys[first[q] + v] = static_cast<std::uint64_t>(c[0] - lo[0]) +
                           n[0] * (static_cast<std::uint64_t>(c[1] - lo[1]) +
                                   n[1] * static_cast<std::uint64_t>(c[2] - lo[2]));
    }
  }
  return detail::sort_by_key(keys);
}

}  // namespace

VoxelGrid voxel_downsample(const RawCloud& cloud, double min_depth, double max_depth, double leaf,
                           int threads) {
  VoxelGrid grid;
  grid.of_raw.assign(cloud.size(), -1);
  const float inv_leaf = 1.0f / static_cast<float>(leaf);
  const std::array<float, 2> depth = depth_bounds(min_depth, max_depth);
  std::vector<Part> parts;
  for (std::size_t q = 0; q < kParts; ++q) {
    parts.emplace_back(q * cloud.size() / kParts, (q + 1) * cloud.size() / kParts);
  }
  const auto count = static_cast<std::ptrdiff_t>(kParts);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads) if (cloud.size() > 20000)
  for (std::ptrdiff_t q = 0; q < count; ++q) {
    scan(cloud, depth, inv_leaf, parts[static_cast<std::size_t>(q)], grid.of_raw.data());
  }
  std::vector<std::size_t> first{0};  // first entry of each part among all parts' voxels
  for (const Part& part : parts) {
    if (part.overflow) {
      throw std::invalid_argument("features: leaf " + std::to_string(leaf) +
                                  " m is too small for the cloud's extent (voxel index overflow)");
    }
    grid.finite += part.finite;
    grid.in_range += part.in_range;
    first.push_back(first.back() + part.table.voxels.size());
  }
  if (first.back() == 0) return grid;

  std::vector<std::uint64_t> keys;
  const std::vector<std::uint32_t> order = pcl_order(parts, first, keys, leaf);
  // The entries of one voxel are adjacent in `order`, in part order, and summed in that order.
  // Per part: a leading -1 (a point in no voxel), then the output voxel of each of its voxels.
  std::vector<std::vector<std::int32_t>> rank(kParts);
  for (std::size_t q = 0; q < kParts; ++q) rank[q].assign(parts[q].table.voxels.size() + 1, -1);
  std::vector<Voxel> merged;
  merged.reserve(order.size());
  for (std::size_t s = 0; s < order.size(); ++s) {
    const std::uint32_t e = order[s];
    const auto q = static_cast<std::size_t>(std::upper_bound(first.begin(), first.end(), e) -
                                            first.begin() - 1);
    const Voxel& v = parts[q].table.voxels[e - first[q]];
    if (s == 0 || keys[e] != keys[order[s - 1]]) merged.push_back(Voxel{v.ijk, 0, {}, {}});
    Voxel& into = merged.back();
    into.count += v.count;
    for (int d = 0; d < 3; ++d) {
      into.sum[d] += v.sum[d];
      into.rgb[d] += v.rgb[d];
    }
    rank[q][e - first[q] + 1] = static_cast<std::int32_t>(merged.size() - 1);
  }
  const bool colour = cloud.has_colour();
  grid.points.resize(static_cast<Eigen::Index>(merged.size()), 3);
  if (colour) grid.rgb.resize(3 * merged.size());
  for (std::size_t s = 0; s < merged.size(); ++s) {
    const Voxel& v = merged[s];
    for (int d = 0; d < 3; ++d) {
      grid.points(static_cast<Eigen::Index>(s), d) = static_cast<float>(v.sum[d] / v.count);
    }
    for (std::size_t d = 0; colour && d < 3; ++d) {
      grid.rgb[3 * s + d] = static_cast<std::uint8_t>((v.rgb[d] + v.count / 2) / v.count);
    }
  }
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads) if (cloud.size() > 20000)
  for (std::ptrdiff_t q = 0; q < count; ++q) {
    const auto u = static_cast<std::size_t>(q);
    const std::int32_t* to = rank[u].data() + 1;  // to[-1] = -1: not in a voxel
    std::int32_t* of = grid.of_raw.data();
    for (std::size_t i = parts[u].begin; i < parts[u].end; ++i) of[i] = to[of[i]];
  }
  return grid;
}

}  // namespace features
}  // namespace signature_slam
