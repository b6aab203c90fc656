// PCD input without PCL: the header is parsed and checked first (io/pcd_header.hpp), then the
// data is read with bounds known in advance (ascii, binary, binary_compressed as PCL writes
// them); nothing is allocated before its size is checked against the file's length.
// The writers are in pcd_write.cpp.
#include "signature_slam/io/pcd_io.hpp"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "io/lzf.hpp"
#include "io/pcd_header.hpp"

namespace signature_slam {
namespace {

using io_detail::PcdEncoding;
using io_detail::PcdError;
using io_detail::PcdField;
using io_detail::PcdHeader;
using io_detail::printable;

// The fields a RawCloud takes, checked: x y z 4-byte floats, a 4-byte colour, a 4-byte integer
// label.
struct Used {
  const PcdField* xyz[3] = {nullptr, nullptr, nullptr};
  const PcdField* colour = nullptr;
  const PcdField* label = nullptr;
};

Used used_fields(const PcdHeader& header) {
  Used used;
  const char* const axes[3] = {"x", "y", "z"};
  for (int d = 0; d < 3; ++d) {
    const PcdField* f = header.find(axes[d]);
    if (f == nullptr) throw PcdError(std::string("no float field '") + axes[d] + "'");
    if (f->type != 'F' || f->size != 4) {
      throw PcdError("field '" + f->name + "' must be a 4-byte float (SIZE 4 TYPE F), is SIZE " +
                     std::to_string(f->size) + " TYPE " + f->type);
    }
    used.xyz[d] = f;
  }
  used.colour = header.find("rgb");
  if (used.colour == nullptr) used.colour = header.find("rgba");
  if (used.colour != nullptr && used.colour->size != 4) {
    throw PcdError("field '" + used.colour->name + "' must have SIZE 4 (packed colour), has " +
                   std::to_string(used.colour->size));
  }
  used.label = header.find("label");
  if (used.label != nullptr && (used.label->type == 'F' || used.label->size != 4)) {
    throw PcdError("field 'label' must be a 4-byte integer (SIZE 4 TYPE U or I)");
  }
  return used;
}

// Where field f of point i is: data[start + i * stride].
struct Column {
  const std::uint8_t* data = nullptr;
  std::size_t start = 0;
  std::size_t stride = 0;
  template <class T>
  T at(std::size_t i) const {
    T value;
    std::memcpy(&value, data + start + i * stride, sizeof(T));
    return value;
  }
};

// The points as stored one after another (DATA binary, and ascii once parsed).
Column interleaved(const std::vector<std::uint8_t>& data, const PcdHeader& header,
                   const PcdField& f) {
  return {data.data(), f.offset, header.point_step};
}

// DATA binary_compressed stores each field's values for every point together, in field order,
// without PCL's padding fields.
Column separated(const std::vector<std::uint8_t>& data, const PcdHeader& header,
                 const PcdField& f) {
  std::size_t start = 0;
  for (const PcdField& g : header.fields) {
    if (&g == &f) break;
    if (!g.padding()) start += header.points * g.bytes();
  }
  return {data.data(), start, f.bytes()};
}

std::size_t bytes_left(std::istream& in, std::size_t size, std::size_t offset) {
  in.clear();
  in.seekg(static_cast<std::streamoff>(offset));
  return size - offset;
}

std::vector<std::uint8_t> read_bytes(std::istream& in, std::size_t n) {
  std::vector<std::uint8_t> out(n);
  in.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(n));
  if (static_cast<std::size_t>(in.gcount()) != n) throw PcdError("read error in the data");
  return out;
}

std::vector<std::uint8_t> read_binary(std::istream& in, const PcdHeader& header, std::size_t left) {
  const std::uint64_t need = header.points * header.point_step;
  if (need > left) {
    throw PcdError("DATA binary: POINTS x point size = " + std::to_string(header.points) + " x " +
                   std::to_string(header.point_step) + " = " + std::to_string(need) +
                   " bytes, the file has " + std::to_string(left) + " after the header");
  }
  return read_bytes(in, static_cast<std::size_t>(need));
}

std::vector<std::uint8_t> read_compressed(std::istream& in, const PcdHeader& header,
                                          std::size_t left) {
  std::uint64_t stored_step = 0;
  for (const PcdField& f : header.fields) stored_step += f.padding() ? 0 : f.bytes();
  const std::uint64_t need = header.points * stored_step;
  if (left < 8) throw PcdError("DATA binary_compressed: no compressed and uncompressed sizes");
  const std::vector<std::uint8_t> sizes = read_bytes(in, 8);
  std::uint32_t compressed = 0, uncompressed = 0;
  std::memcpy(&compressed, sizes.data(), 4);
  std::memcpy(&uncompressed, sizes.data() + 4, 4);
  const std::string what = "DATA binary_compressed: ";
  if (uncompressed != need) {
    throw PcdError(what + "uncompressed size " + std::to_string(uncompressed) +
                   " disagrees with POINTS x stored point size = " + std::to_string(header.points) +
                   " x " + std::to_string(stored_step) + " = " + std::to_string(need));
  }
  if (compressed > left - 8) {
    throw PcdError(what + "compressed size " + std::to_string(compressed) + ", the file has " +
                   std::to_string(left - 8) + " bytes after the sizes");
  }
  if (uncompressed / io_detail::kLzfMaxExpansion > compressed) {
    throw PcdError(what + std::to_string(compressed) + " compressed bytes cannot hold " +
                   std::to_string(uncompressed));
  }
  const std::vector<std::uint8_t> packed = read_bytes(in, compressed);
  std::vector<std::uint8_t> out(uncompressed);
  if (!io_detail::lzf_decompress(packed.data(), packed.size(), out.data(), out.size())) {
    throw PcdError(what + "the compressed data is corrupt (LZF)");
  }
  return out;
}

// One ascii value into the bytes of a point. A 4-byte float `rgb` may be written as its packed
// integer (PCL 1.13 writes it so) or as the float with those bits.
void parse_value(const std::string& token, const PcdField& f, std::uint8_t* out) {
  const char* end = token.data() + token.size();
  bool ok = false;
  if (f.type == 'F' && f.name == "rgb") {
    std::uint32_t packed = 0;
    const auto r = std::from_chars(token.data(), end, packed);
    ok = r.ec == std::errc() && r.ptr == end;
    if (ok) std::memcpy(out, &packed, 4);
  }
  if (!ok && f.type == 'F') {
    char* stop = nullptr;
    const float value = std::strtof(token.c_str(), &stop);
    ok = stop == end && !token.empty();
    std::memcpy(out, &value, 4);
  } else if (!ok && f.type == 'U') {
    std::uint32_t value = 0;
    const auto r = std::from_chars(token.data(), end, value);
    ok = r.ec == std::errc() && r.ptr == end;
    std::memcpy(out, &value, 4);
  } else if (!ok) {
    std::int32_t value = 0;
    const auto r = std::from_chars(token.data(), end, value);
    ok = r.ec == std::errc() && r.ptr == end;
    std::memcpy(out, &value, 4);
  }
  if (!ok) {
    throw PcdError("value '" + printable(token) + "' of field '" + f.name + "' is not a " +
                   (f.type == 'F' ? "float" : "4-byte integer"));
  }
}

// DATA ascii: one point per line, every element of every field; parsed into the interleaved
// layout (only the fields the cloud takes).
std::vector<std::uint8_t> read_ascii(std::istream& in, const PcdHeader& header, const Used& used,
                                     std::size_t left) {
  std::uint64_t elements = 0;
  for (const PcdField& f : header.fields) elements += f.count;
  if (header.points * 2 * elements > std::uint64_t{left} + 1) {
    throw PcdError("DATA ascii: POINTS " + std::to_string(header.points) + " of " +
                   std::to_string(elements) + " values need more than the " + std::to_string(left) +
                   " bytes after the header");
  }
  const std::vector<std::uint8_t> text = read_bytes(in, left);
  std::vector<std::uint8_t> data(static_cast<std::size_t>(header.points * header.point_step));
  const PcdField* wanted[5] = {used.xyz[0], used.xyz[1], used.xyz[2], used.colour, used.label};
  std::size_t first[5] = {};  // the word of each wanted field's first element on a line
  for (int w = 0; w < 5; ++w) {
    for (const PcdField& f : header.fields) {
      if (&f == wanted[w]) break;
      first[w] += f.count;
    }
  }
  std::size_t point = 0, line = header.data_line, start = 0;
  for (; start < text.size(); ++line) {
    std::size_t stop = start;
    while (stop < text.size() && text[stop] != '\n') ++stop;
    const std::vector<std::string> tokens = io_detail::pcd_tokens(
        std::string(reinterpret_cast<const char*>(text.data()) + start, stop - start));
    start = stop + 1;
    if (tokens.empty()) continue;
    const std::string where = "line " + std::to_string(line) + ": ";
    if (point == header.points) throw PcdError(where + "more points than POINTS");
    if (tokens.size() != elements) {
      throw PcdError(where + std::to_string(tokens.size()) + " values, the fields have " +
                     std::to_string(elements));
    }
    std::uint8_t* out = data.data() + point * header.point_step;
    try {
      for (int w = 0; w < 5; ++w) {
        if (wanted[w] != nullptr)
          parse_value(tokens[first[w]], *wanted[w], out + wanted[w]->offset);
      }
    } catch (const PcdError& e) {
      throw PcdError(where + e.what());
    }
    ++point;
  }
  if (point != header.points) {
    throw PcdError("DATA ascii: " + std::to_string(point) + " points, POINTS says " +
                   std::to_string(header.points));
  }
  return data;
}

RawCloud to_cloud(const PcdHeader& header, const Used& used,
                  const std::vector<std::uint8_t>& data) {
  const auto column = [&](const PcdField& f) {
    return header.encoding == PcdEncoding::kBinaryCompressed ? separated(data, header, f)
                                                             : interleaved(data, header, f);
  };
  RawCloud cloud;
  cloud.width = header.width;
  cloud.height = header.height;
  const auto n = static_cast<std::size_t>(header.points);
  cloud.xyz.resize(3 * n);
  for (int d = 0; d < 3; ++d) {
    const Column c = column(*used.xyz[d]);
    for (std::size_t i = 0; i < n; ++i) cloud.xyz[3 * i + d] = c.at<float>(i);
  }
  if (used.colour != nullptr) {
    const Column c = column(*used.colour);
    cloud.rgb.resize(3 * n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto packed = c.at<std::uint32_t>(i);
      cloud.rgb[3 * i] = static_cast<std::uint8_t>((packed >> 16) & 0xff);
      cloud.rgb[3 * i + 1] = static_cast<std::uint8_t>((packed >> 8) & 0xff);
      cloud.rgb[3 * i + 2] = static_cast<std::uint8_t>(packed & 0xff);
    }
  }
  if (used.label != nullptr) {
    const Column c = column(*used.label);
    cloud.labels.resize(n);
    for (std::size_t i = 0; i < n; ++i) cloud.labels[i] = c.at<std::uint32_t>(i);
  }
  return cloud;
}

RawCloud read(std::istream& in) {
  in.seekg(0, std::ios::end);
  const std::streamoff end = in.tellg();
  if (!in || end < 0) throw PcdError("cannot read it (not a regular file?)");
  const auto size = static_cast<std::size_t>(end);
  if (size == 0) throw PcdError("empty file");
  in.seekg(0);
  std::string head(std::min(size, io_detail::kMaxPcdHeaderBytes), '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  if (static_cast<std::size_t>(in.gcount()) != head.size()) throw PcdError("read error");
  const PcdHeader header = io_detail::parse_pcd_header(head, head.size() == size);
  const Used used = used_fields(header);
  const std::size_t left = bytes_left(in, size, header.data_offset);
  switch (header.encoding) {
    case PcdEncoding::kBinary:
      return to_cloud(header, used, read_binary(in, header, left));
    case PcdEncoding::kBinaryCompressed:
      return to_cloud(header, used, read_compressed(in, header, left));
    case PcdEncoding::kAscii:
      break;
  }
  return to_cloud(header, used, read_ascii(in, header, used, left));
}

}  // namespace

RawCloud read_pcd(std::istream& in, const std::string& origin) {
  try {
    return read(in);
  } catch (const PcdError& e) {
    throw std::runtime_error("load_pcd: " + origin + ": " + e.what());
  }
}

RawCloud load_pcd(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw std::runtime_error("load_pcd: " + path + ": is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("load_pcd: " + path + ": cannot open it");
  return read_pcd(in, path);
}

}  // namespace signature_slam
