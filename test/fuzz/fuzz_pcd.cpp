// libFuzzer: load_pcd's reader on arbitrary bytes. A PCD is accepted or refused with
// std::runtime_error; anything else (a crash, a sanitizer report, another exception, an
// allocation beyond the fuzzer's limit) is a finding.
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>

#include "signature_slam/io/pcd_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    signature_slam::read_pcd(in, "fuzz.pcd");
  } catch (const std::runtime_error&) {
  }
  return 0;
}
