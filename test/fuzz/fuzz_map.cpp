// libFuzzer: MapStore::load on arbitrary bytes written to a file (SQLite reads files). A map is
// loaded or refused with MapFileError; anything else is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "signature_slam/matching/map_store.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path =
      (std::filesystem::temp_directory_path() / ("fuzz_map_" + std::to_string(::getpid()) + ".db"))
          .string();
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) return 0;
  const bool written = std::fwrite(data, 1, size, file) == size;
  std::fclose(file);
  if (!written) return 0;
  try {
    const signature_slam::MapStore map = signature_slam::MapStore::load(path);
    for (const signature_slam::Landmark& lm : map.all()) map.query_box(lm.mean.cast<double>(), 0.1);
  } catch (const signature_slam::MapFileError&) {
  }
  std::remove(path.c_str());
  return 0;
}
