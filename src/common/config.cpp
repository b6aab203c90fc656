#include "signature_slam/common/config.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace signature_slam {

std::string config_text(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0.0 ? "inf" : "-inf";
  char text[32];
  if (value == std::floor(value) && std::abs(value) < 1e15) {
    std::snprintf(text, sizeof text, "%.0f", value);  // integers in full: 100, not 1e+02
    return text;
  }
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, value);
    if (std::strtod(text, nullptr) == value) break;
  }
  return text;
}

std::string config_text(int value) {
  return std::to_string(value);
}

std::string config_text(bool value) {
  return value ? "true" : "false";
}

std::string config_text(const std::string& value) {
  return "\"" + value + "\"";
}

std::string config_text(const char* value) {
  return config_text(std::string(value));
}

std::string config_text(const std::vector<double>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out += ", ";
    out += config_text(values[i]);
  }
  return out + "]";
}

std::string Interval::expected() const {
  const bool has_lo = std::isfinite(lo_), has_hi = std::isfinite(hi_);
  if (has_lo && has_hi) {
    return std::string("in ") + (lo_open_ ? "(" : "[") + config_text(lo_) + ", " +
           config_text(hi_) + (hi_open_ ? ")" : "]");
  }
  if (has_lo) return (lo_open_ ? "> " : ">= ") + config_text(lo_);
  if (has_hi) return (hi_open_ ? "< " : "<= ") + config_text(hi_);
  return "any number";
}

Interval operator&&(const Interval& a, const Interval& b) {
  const Interval& lo = a.lo_ > b.lo_ ? a : b;
  const Interval& hi = a.hi_ < b.hi_ ? a : b;
  const bool lo_open = a.lo_ == b.lo_ ? a.lo_open_ || b.lo_open_ : lo.lo_open_;
  const bool hi_open = a.hi_ == b.hi_ ? a.hi_open_ || b.hi_open_ : hi.hi_open_;
  return Interval(lo.lo_, lo_open, hi.hi_, hi_open);
}

std::string OneOf::expected() const {
  std::string out = "one of ";
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (i > 0) out += ", ";
    out += config_text(names_[i]);
  }
  return out;
}

}  // namespace signature_slam
