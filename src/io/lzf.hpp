// LZF decompression (the format of PCD's DATA binary_compressed), bounded on both sides.
#pragma once

#include <cstddef>
#include <cstdint>

namespace signature_slam::io_detail {

/// At most this many output bytes per input byte: a back reference of 3 bytes makes 264.
constexpr std::size_t kLzfMaxExpansion = 88;

/// Decompresses `in` (`in_size` bytes) into exactly `out_size` bytes at `out`. Returns false when
/// the input is malformed (a back reference before the start, a truncated instruction) or does
/// not decompress to exactly `out_size` bytes; never reads or writes outside the two buffers.
bool lzf_decompress(const std::uint8_t* in, std::size_t in_size, std::uint8_t* out,
                    std::size_t out_size);

}  // namespace signature_slam::io_detail
