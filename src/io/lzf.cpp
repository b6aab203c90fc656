// LZF: a stream of instructions, each a control byte c and its operands.
//   c < 32: a literal run, the next c + 1 input bytes are copied;
//   else:   a back reference of length L = c >> 5 (7 means 7 + the next byte) plus 2, from
//           distance ((c & 31) << 8) + next byte + 1 behind the output position (it may overlap
//           the bytes it writes).
#include "io/lzf.hpp"

namespace signature_slam::io_detail {

bool lzf_decompress(const std::uint8_t* in, std::size_t in_size, std::uint8_t* out,
                    std::size_t out_size) {
  std::size_t ip = 0, op = 0;
  while (ip < in_size) {
    const std::size_t control = in[ip++];
    if (control < 32) {
      const std::size_t run = control + 1;
      if (run > in_size - ip || run > out_size - op) return false;
      for (std::size_t i = 0; i < run; ++i) out[op + i] = in[ip + i];
      ip += run;
      op += run;
      continue;
    }
    std::size_t length = control >> 5;
    if (length == 7) {
      if (ip >= in_size) return false;
      length += in[ip++];
    }
    if (ip >= in_size) return false;
    const std::size_t distance = ((control & 31) << 8) + in[ip++] + 1;
    length += 2;
    if (distance > op || length > out_size - op) return false;
    for (std::size_t i = 0; i < length; ++i, ++op) out[op] = out[op - distance];
  }
  return op == out_size;
}

}  // namespace signature_slam::io_detail
