// Helpers shared by the voxel grid and the neighbour grid: a stable LSD radix sort of 64-bit
// keys (a comparison sort of the 240k points of a Kinect frame would cost more than the whole
// grid) and an inline floor.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace signature_slam::features::detail {

/// Beyond this (in cells) floor_to_int saturates; a grid that wide fails its own size check.
constexpr float kMaxCell = 1.0e18f;

/// std::floor without a libm call (floorf is not inlined without SSE4.1), saturated to
/// [-kMaxCell, kMaxCell] (NaN to kMaxCell) so that the conversion to int64 is always defined.
inline std::int64_t floor_to_int(float x) {
  x = std::max(-kMaxCell, std::min(kMaxCell, x));
  const auto i = static_cast<std::int64_t>(x);
  return i - (static_cast<float>(i) > x ? 1 : 0);
}

inline int bits_of(std::uint64_t value) {
  int bits = 0;
  while (bits < 64 && (value >> bits) != 0) ++bits;
  return bits;
}

// Sorts `values` ascending on their low `bits` bits, stably.
inline void radix_sort(std::vector<std::uint64_t>& values, int bits) {
  constexpr int kDigit = 11;
  constexpr std::size_t kRadix = std::size_t{1} << kDigit;
  std::vector<std::uint64_t> next(values.size());
  for (int shift = 0; shift < bits; shift += kDigit) {
    std::array<std::size_t, kRadix + 1> count{};
    for (const std::uint64_t v : values) ++count[((v >> shift) & (kRadix - 1)) + 1];
    for (std::size_t d = 1; d <= kRadix; ++d) count[d] += count[d - 1];
    for (const std::uint64_t v : values) next[count[(v >> shift) & (kRadix - 1)]++] = v;
    values.swap(next);
  }
}

/// The permutation that sorts `keys` ascending, ties kept in index order. Key and index are
/// packed into one word when they fit, so that every pass reads memory in order.
inline std::vector<std::uint32_t> sort_by_key(const std::vector<std::uint64_t>& keys) {
  const std::size_t n = keys.size();
  std::uint64_t max_key = 0;
  for (const std::uint64_t k : keys) max_key = k > max_key ? k : max_key;
  const int key_bits = bits_of(max_key);
  const int index_bits = bits_of(n);
  std::vector<std::uint32_t> order(n);
  if (max_key < 4 * static_cast<std::uint64_t>(n)) {  // few distinct keys: one counting sort
    std::vector<std::uint32_t> start(max_key + 2, 0);
    for (const std::uint64_t k : keys) ++start[k + 1];
    for (std::size_t k = 1; k < start.size(); ++k) start[k] += start[k - 1];
    for (std::size_t i = 0; i < n; ++i) order[start[keys[i]]++] = static_cast<std::uint32_t>(i);
    return order;
  }
  if (key_bits + index_bits <= 64) {
    std::vector<std::uint64_t> packed(n);
    for (std::size_t i = 0; i < n; ++i) packed[i] = (keys[i] << index_bits) | i;
    radix_sort(packed, key_bits + index_bits);
    const std::uint64_t mask = (std::uint64_t{1} << index_bits) - 1;
    for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(packed[i] & mask);
    return order;
  }
  // Too wide to pack (a huge grid): a stable comparison sort.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> items(n);
  for (std::size_t i = 0; i < n; ++i) items[i] = {keys[i], static_cast<std::uint32_t>(i)};
  std::stable_sort(items.begin(), items.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (std::size_t i = 0; i < n; ++i) order[i] = items[i].second;
  return order;
}

}  // namespace signature_slam::features::detail
