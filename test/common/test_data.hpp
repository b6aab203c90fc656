// Where the tests find ../shared/data: the SIGNATURE_SLAM_DATA environment variable, else the
// folder beside the repository (compiled in as SIGNATURE_SLAM_DEFAULT_DATA_DIR). The data is read
// in place and never copied into the repository. Files of the repository itself (config/*.yaml)
// are found from SIGNATURE_SLAM_SOURCE_DIR, compiled in by CMake.
#pragma once

#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>

namespace signature_slam::test {

inline std::string data_dir() {
  const char* env = std::getenv("SIGNATURE_SLAM_DATA");
  return (env != nullptr && *env != '\0') ? std::string(env)
                                          : std::string(SIGNATURE_SLAM_DEFAULT_DATA_DIR);
}

/// Absolute path of a file under the data folder; throws (failing the test, never skipping it)
/// when the file is missing, so a misplaced data folder cannot pass silently.
inline std::string data_file(const std::string& relative) {
  const std::string path = data_dir() + "/" + relative;
  if (!std::ifstream(path).good()) {
    throw std::runtime_error("test data not found: " + path +
                             " (set SIGNATURE_SLAM_DATA to the shared data folder)");
  }
  return path;
}

/// Absolute path of a file of the repository (e.g. "config/default.yaml").
inline std::string repo_file(const std::string& relative) {
  return std::string(SIGNATURE_SLAM_SOURCE_DIR) + "/" + relative;
}

}  // namespace signature_slam::test
