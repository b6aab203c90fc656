// The tools' JSON output (nlohmann/json): keys in insertion order, doubles printed so that they
// read back exactly (a stamp of 1.7e9 s keeps its nanoseconds' digits), non-finite numbers as
// null, strings escaped per RFC 8259.
#pragma once

#include <cstdio>
#include <nlohmann/json.hpp>

namespace signature_slam::cli {

using Json = nlohmann::ordered_json;

/// Prints `value` as one line (the tools' last line of output).
inline void print_line(const Json& value) {
  std::printf("%s\n", value.dump().c_str());
  std::fflush(stdout);
}

}  // namespace signature_slam::cli
