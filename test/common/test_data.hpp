// Where the tests find ../shared/data: the SIGNATURE_SLAM_DATA environment variable, else the
// folder beside the repository (compiled in as SIGNATURE_SLAM_DEFAULT_DATA_DIR). The data is read
// in place and never copied into the repository.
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

}  // namespace signature_slam::test
