// TUM-format trajectory files (`t x y z qx qy qz qw`), read with errors naming file and line.
#include "signature_slam/io/trajectory_io.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace signature_slam {
namespace {

constexpr StampNs kNsPerS = 1000000000;
constexpr double kMaxCoordinate = 1e9;  // m, the largest |x|, |y|, |z| read

[[noreturn]] void fail(const std::string& origin, std::size_t line, const std::string& what) {
  throw TrajectoryFormatError(origin + ":" + std::to_string(line) + ": " + what);
}

bool all_digits(const std::string& s) {
  for (const char ch : s)
    if (ch < '0' || ch > '9') return false;
  return true;
}

// The largest |stamp| in whole seconds that nanoseconds in int64 hold (2^63 ns is 292 years).
constexpr StampNs kMaxWholeSeconds = 9223372035;

// Decimal seconds "[-]S[.F]" to nanoseconds, exactly; throws naming the problem.
StampNs parse_stamp(const std::string& token, const std::string& origin, std::size_t line) {
  const bool negative = !token.empty() && token[0] == '-';
  const std::string body = negative ? token.substr(1) : token;
  const auto dot = body.find('.');
  const std::string whole = body.substr(0, dot);
  std::string frac = dot == std::string::npos ? "" : body.substr(dot + 1);
  const std::string quoted = "time stamp '" + token.substr(0, 40) + "'";
  if (whole.empty() || !all_digits(whole) || !all_digits(frac))
    fail(origin, line, quoted + " is not decimal seconds ([-]S[.F])");
  const auto digits = whole.find_first_not_of('0');
  if (digits != std::string::npos &&
      (whole.size() - digits > 10 || std::stoll(whole.substr(digits)) > kMaxWholeSeconds)) {
    fail(origin, line,
         quoted + " is out of range (more than " + std::to_string(kMaxWholeSeconds) +
             " s; nanoseconds? TUM stamps are seconds)");
  }
  while (frac.size() > 9 && frac.back() == '0') frac.pop_back();
  if (frac.size() > 9) fail(origin, line, quoted + " is finer than 1 ns");
  frac.resize(9, '0');
  const StampNs ns =
      (digits == std::string::npos ? 0 : std::stoll(whole.substr(digits))) * kNsPerS +
      std::stoll(frac);
  return negative ? -ns : ns;
}

bool parse_number(const std::string& token, double& value) {
  char* end = nullptr;
  value = std::strtod(token.c_str(), &end);
  return end != token.c_str() && *end == '\0';
}

StampedPose parse_line(const std::string& text, const std::string& origin, std::size_t line) {
  std::istringstream fields(text);
  std::vector<std::string> tokens;
  for (std::string token; fields >> token;) tokens.push_back(token);
  if (tokens.size() != 8)
    fail(origin, line,
         "expected 8 fields 't x y z qx qy qz qw', got " + std::to_string(tokens.size()));
  StampedPose out;
  out.stamp_ns = parse_stamp(tokens[0], origin, line);
  double v[7];
  for (int i = 0; i < 7; ++i) {
    if (!parse_number(tokens[static_cast<std::size_t>(i) + 1], v[i]))
      fail(origin, line,
           "field " + std::to_string(i + 2) + " '" + tokens[static_cast<std::size_t>(i) + 1] +
               "' is not a number");
    if (!std::isfinite(v[i]))
      fail(origin, line, "field " + std::to_string(i + 2) + " is not finite");
    if (i < 3 && std::abs(v[i]) > kMaxCoordinate) {
      char value[32];
      std::snprintf(value, sizeof value, "%g", v[i]);
      fail(origin, line,
           "field " + std::to_string(i + 2) + " (" + value + ") is beyond 1e+09 m: not a position");
    }
  }
  Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
  const double norm = q.norm();
  if (std::abs(norm - 1.0) > 1e-2)
    fail(origin, line, "quaternion norm " + std::to_string(norm) + " is not 1");
  q.normalize();
  out.pose.linear() = q.toRotationMatrix();
  out.pose.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return out;
}

}  // namespace

std::string format_stamp(StampNs ns) {
  const bool negative = ns < 0;
  const StampNs a = negative ? -ns : ns;
  char buf[40];
  std::snprintf(buf, sizeof buf, "%s%lld.%09lld", negative ? "-" : "",
                static_cast<long long>(a / kNsPerS), static_cast<long long>(a % kNsPerS));
  return buf;
}

Trajectory read_tum(std::istream& in, const std::string& origin) {
  Trajectory out;
  std::string text;
  for (std::size_t line = 1; std::getline(in, text); ++line) {
    const auto first = text.find_first_not_of(" \t\r");
    if (first == std::string::npos || text[first] == '#') continue;
    StampedPose pose = parse_line(text, origin, line);
    if (!out.empty() && pose.stamp_ns < out.back().stamp_ns)
      fail(origin, line,
           "time stamp " + format_stamp(pose.stamp_ns) + " is before the previous one");
    out.push_back(pose);
  }
  return out;
}

Trajectory read_tum(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw TrajectoryFormatError(path + ": cannot open trajectory file");
  return read_tum(in, path);
}

void write_tum(std::ostream& out, const Trajectory& trajectory) {
  out << "# timestamp tx ty tz qx qy qz qw\n";
  char buf[256];
  for (const auto& entry : trajectory) {
    const Eigen::Vector3d t = entry.pose.translation();
    const Eigen::Quaterniond q(entry.pose.rotation());
    std::snprintf(buf, sizeof buf, " %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", t.x(), t.y(),
                  t.z(), q.x(), q.y(), q.z(), q.w());
    out << format_stamp(entry.stamp_ns) << buf;
  }
}

void write_tum(const std::string& path, const Trajectory& trajectory) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("write_tum: cannot open " + path + " for writing");
  write_tum(out, trajectory);
  out.flush();
  if (!out) throw std::runtime_error("write_tum: write failed on " + path);
}

}  // namespace signature_slam
