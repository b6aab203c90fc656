// The header of a PCD file (PCL's format, versions 0.5 to 0.7), parsed and checked before any
// point is read: every count, size and type is consistent, WIDTH x HEIGHT = POINTS, and the
// layout of a point is known. Internal to load_pcd.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace signature_slam::io_detail {

/// A malformed PCD file; the message is the problem only (load_pcd adds the file's name).
class PcdError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PcdField {
  std::string name;
  char type = 'F';           // F float, U unsigned, I signed integer
  std::uint32_t size = 4;    // bytes per element: 1, 2, 4 or 8 (F: 4 or 8)
  std::uint32_t count = 1;   // elements, >= 1
  std::uint32_t offset = 0;  // bytes from the start of a point (DATA binary and ascii layout)

  std::uint32_t bytes() const { return size * count; }
  /// PCL's padding fields, which binary_compressed does not store.
  bool padding() const { return name == "_"; }
};

enum class PcdEncoding { kAscii, kBinary, kBinaryCompressed };

struct PcdHeader {
  std::vector<PcdField> fields;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::uint64_t points = 0;      // width * height
  std::uint32_t point_step = 0;  // bytes per point, the sum of the fields' bytes
  PcdEncoding encoding = PcdEncoding::kAscii;
  std::size_t data_offset = 0;  // bytes before the data: the header through DATA's newline
  std::size_t data_line = 0;    // line number (from 1) of the first data line

  /// The field called `name`, or null.
  const PcdField* find(const std::string& name) const;
};

/// The most bytes a header may take (hundreds of fields fit in a few kilobytes).
constexpr std::size_t kMaxPcdHeaderBytes = 1 << 16;
/// The most bytes one point may take.
constexpr std::uint32_t kMaxPcdPointBytes = 1 << 20;

/// The whitespace-separated words of a header or ascii data line.
std::vector<std::string> pcd_tokens(const std::string& line);
/// A word of the file as shown in a message: at most 40 characters, others than printable ASCII
/// as '?'.
std::string printable(const std::string& token);

/// Parses the header at the start of `text`: the file's first bytes, at most kMaxPcdHeaderBytes
/// of them, or all of it (`whole_file`). Throws PcdError naming the line and the problem.
PcdHeader parse_pcd_header(const std::string& text, bool whole_file);

}  // namespace signature_slam::io_detail
