// PCD header lines: `KEY value...`, one per line, '#' comments, ending at the DATA line.
#include "io/pcd_header.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <map>

namespace signature_slam::io_detail {

std::vector<std::string> pcd_tokens(const std::string& line) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

std::string printable(const std::string& token) {
  std::string out = token.substr(0, 40);
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
  return token.size() > 40 ? out + "..." : out;
}

namespace {

// Lines of the header by keyword, each with its line number and values.
struct Line {
  std::size_t number = 0;
  std::vector<std::string> values;
};

[[noreturn]] void fail(std::size_t line, const std::string& problem) {
  throw PcdError("line " + std::to_string(line) + ": " + problem);
}

std::int64_t integer(const Line& line, const std::string& key, const std::string& token) {
  std::int64_t value = 0;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (ec != std::errc() || ptr != end) {
    fail(line.number, key + " value '" + printable(token) + "' is not an integer");
  }
  return value;
}

std::uint32_t unsigned32(const Line& line, const std::string& key) {
  if (line.values.size() != 1) fail(line.number, key + " needs one value");
  const std::int64_t value = integer(line, key, line.values[0]);
  if (value < 0 || value > std::int64_t{UINT32_MAX}) {
    fail(line.number, key + " " + std::to_string(value) + " is outside [0, 4294967295]");
  }
  return static_cast<std::uint32_t>(value);
}

const char* const kKeys[] = {"VERSION", "FIELDS", "SIZE",      "TYPE",  "COUNT",
                             "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS"};

// Reads the lines up to DATA; returns DATA's line and sets the data offset and line. The last
// line of a whole file needs no newline.
Line read_lines(const std::string& text, bool whole_file, std::map<std::string, Line>& lines,
                PcdHeader& header) {
  std::size_t start = 0;
  for (std::size_t number = 1;; ++number) {
    std::size_t newline = text.find('\n', start);
    if (newline == std::string::npos && whole_file && start < text.size()) newline = text.size();
    if (newline == std::string::npos) {
      throw PcdError(text.size() >= kMaxPcdHeaderBytes
                         ? "no DATA line in the first " + std::to_string(kMaxPcdHeaderBytes) +
                               " bytes"
                         : "no DATA line: the header must end with 'DATA ascii', 'DATA binary' "
                           "or 'DATA binary_compressed'");
    }
    std::vector<std::string> tokens = pcd_tokens(text.substr(start, newline - start));
    start = newline + 1;
    if (tokens.empty() || tokens[0][0] == '#') continue;
    std::string key = tokens[0] == "COLUMNS" ? "FIELDS" : tokens[0];
    tokens.erase(tokens.begin());
    if (key == "DATA") {
      header.data_offset = std::min(start, text.size());
      header.data_line = number + 1;
      return Line{number, tokens};
    }
    bool known = false;
    for (const char* k : kKeys) known = known || key == k;
    if (!known)
      fail(number, "unknown header line '" + printable(key) + "' (no DATA line before it?)");
    if (!lines.emplace(key, Line{number, tokens}).second) fail(number, key + " given twice");
  }
}

// SIZE, TYPE and COUNT: one value per field.
const std::vector<std::string>& per_field(const std::map<std::string, Line>& lines,
                                          const std::string& key, std::size_t fields) {
  const auto it = lines.find(key);
  if (it == lines.end()) throw PcdError("no " + key + " line");
  if (it->second.values.size() != fields) {
    fail(it->second.number, key + " has " + std::to_string(it->second.values.size()) +
                                " values for " + std::to_string(fields) + " FIELDS");
  }
  return it->second.values;
}

void read_fields(const std::map<std::string, Line>& lines, PcdHeader& header) {
  const auto fields_line = lines.find("FIELDS");
  if (fields_line == lines.end() || fields_line->second.values.empty()) {
    throw PcdError("no FIELDS line");
  }
  const Line& names = fields_line->second;
  const std::size_t n = names.values.size();
  const auto& sizes = per_field(lines, "SIZE", n);
  const auto& types = per_field(lines, "TYPE", n);
  const std::vector<std::string> ones(n, "1");
  const auto& counts = lines.count("COUNT") ? per_field(lines, "COUNT", n) : ones;
  const Line& size_line = lines.at("SIZE");
  const Line& type_line = lines.at("TYPE");
  const Line& count_line = lines.count("COUNT") ? lines.at("COUNT") : size_line;
  std::uint64_t offset = 0;
  for (std::size_t i = 0; i < n; ++i) {
    PcdField f;
    f.name = names.values[i];
    const std::string what = "field '" + printable(f.name) + "'";
    const std::int64_t size = integer(size_line, "SIZE", sizes[i]);
    if (size != 1 && size != 2 && size != 4 && size != 8) {
      fail(size_line.number, what + ": SIZE " + std::to_string(size) + " is not 1, 2, 4 or 8");
    }
    if (types[i] != "F" && types[i] != "U" && types[i] != "I") {
      fail(type_line.number, what + ": TYPE '" + printable(types[i]) + "' is not F, U or I");
    }
    f.type = types[i][0];
    f.size = static_cast<std::uint32_t>(size);
    if (f.type == 'F' && f.size != 4 && f.size != 8) {
      fail(size_line.number,
           what + ": a float (TYPE F) has SIZE 4 or 8, not " + std::to_string(size));
    }
    const std::int64_t count = integer(count_line, "COUNT", counts[i]);
    if (count < 1 || count > std::int64_t{kMaxPcdPointBytes}) {
      fail(count_line.number, what + ": COUNT " + std::to_string(count) + " is outside [1, " +
                                  std::to_string(kMaxPcdPointBytes) + "]");
    }
    f.count = static_cast<std::uint32_t>(count);
    f.offset = static_cast<std::uint32_t>(offset);
    offset += std::uint64_t{f.size} * f.count;
    if (offset > kMaxPcdPointBytes) {
      fail(count_line.number, "a point takes more than " + std::to_string(kMaxPcdPointBytes) +
                                  " bytes (SIZE x COUNT summed over the fields)");
    }
    header.fields.push_back(f);
  }
  header.point_step = static_cast<std::uint32_t>(offset);
}

void read_shape(const std::map<std::string, Line>& lines, PcdHeader& header) {
  const auto points_line = lines.find("POINTS");
  if (points_line == lines.end()) throw PcdError("no POINTS line");
  const std::uint32_t points = unsigned32(points_line->second, "POINTS");
  const bool has_width = lines.count("WIDTH") > 0, has_height = lines.count("HEIGHT") > 0;
  if (has_height && !has_width) throw PcdError("HEIGHT given without WIDTH");
  header.width = has_width ? unsigned32(lines.at("WIDTH"), "WIDTH") : points;
  header.height = has_height ? unsigned32(lines.at("HEIGHT"), "HEIGHT") : 1;
  header.points = std::uint64_t{header.width} * header.height;
  if (header.points != points) {
    fail(points_line->second.number, "WIDTH x HEIGHT = " + std::to_string(header.width) + " x " +
                                         std::to_string(header.height) + " = " +
                                         std::to_string(header.points) + " disagrees with POINTS " +
                                         std::to_string(points));
  }
}

void check_version_and_viewpoint(const std::map<std::string, Line>& lines) {
  if (const auto it = lines.find("VERSION"); it != lines.end()) {
    const auto& v = it->second.values;
    const bool ok = v.size() == 1 && (v[0] == "0.7" || v[0] == ".7" || v[0] == "0.6" ||
                                      v[0] == ".6" || v[0] == "0.5" || v[0] == ".5");
    if (!ok) fail(it->second.number, "unsupported VERSION (this reader knows 0.5 to 0.7)");
  }
  if (const auto it = lines.find("VIEWPOINT"); it != lines.end()) {
    bool ok = it->second.values.size() == 7;
    for (const std::string& value : it->second.values) {
      char* end = nullptr;
      const double v = std::strtod(value.c_str(), &end);
      ok = ok && end != value.c_str() && *end == '\0' && std::isfinite(v);
    }
    if (!ok) fail(it->second.number, "VIEWPOINT needs 7 finite numbers (tx ty tz qw qx qy qz)");
  }
}

}  // namespace

const PcdField* PcdHeader::find(const std::string& name) const {
  for (const PcdField& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

PcdHeader parse_pcd_header(const std::string& text, bool whole_file) {
  PcdHeader header;
  std::map<std::string, Line> lines;
  const Line data = read_lines(text, whole_file, lines, header);
  check_version_and_viewpoint(lines);
  read_fields(lines, header);
  read_shape(lines, header);
  const std::string kind = data.values.size() == 1 ? data.values[0] : "";
  if (kind == "ascii") {
    header.encoding = PcdEncoding::kAscii;
  } else if (kind == "binary") {
    header.encoding = PcdEncoding::kBinary;
  } else if (kind == "binary_compressed") {
    header.encoding = PcdEncoding::kBinaryCompressed;
  } else {
    fail(data.number, "DATA must be ascii, binary or binary_compressed");
  }
  return header;
}

}  // namespace signature_slam::io_detail
