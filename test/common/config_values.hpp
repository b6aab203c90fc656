// Test helpers of the config structs: every field as "name=value" text, in visit order (two
// configs hold the same values when their lists are equal), and the error of loading a YAML text.
#pragma once

#include <string>
#include <vector>

#include "signature_slam/common/config.hpp"
#include "signature_slam/common/yaml_params.hpp"

namespace signature_slam::test {

struct FieldTexts : detail::FieldVisitor<FieldTexts> {
  std::vector<std::string> texts;
  template <class T, class R>
  void field(const char* name, T& value, const R&, RenamedFrom) {
    texts.push_back(std::string(name) + "=" + config_text(value));
  }
};

template <class Config>
std::vector<std::string> field_values(Config config) {
  FieldTexts visitor;
  config.visit(visitor);
  return visitor.texts;
}

/// The ConfigError message of loading `yaml` into a Config, or "" when it loads.
template <class Config>
std::string config_error(const std::string& yaml) {
  try {
    (void)load_config<Config>(YamlParamSource::from_string(yaml));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace signature_slam::test
