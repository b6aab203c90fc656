// The --config option of the tools: a YAML parameter file (config/*.yaml), or none for the
// defaults of every section.
#pragma once

#include <string>

#include "signature_slam/common/yaml_params.hpp"

namespace signature_slam::cli {

/// The file `path` names, or an empty document (every key at its default) when `path` is "".
inline YamlParamSource config_source(const std::string& path) {
  if (!path.empty()) return YamlParamSource::from_file(path);
  return YamlParamSource::from_string("", "the defaults");
}

}  // namespace signature_slam::cli
