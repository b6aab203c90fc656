// The --config option of the tools: a YAML parameter file (config/*.yaml), or none for the
// defaults of every section.
#pragma once

#include "cli.hpp"
#include "signature_slam/common/yaml_params.hpp"

namespace signature_slam::cli {

/// The file of --config, or an empty document (every key at its default) without the option.
inline YamlParamSource config_source(const Args& args) {
  if (args.has("config")) return YamlParamSource::from_file(args.get("config"));
  return YamlParamSource::from_string("", "the defaults");
}

}  // namespace signature_slam::cli
