// A ParamSource over a YAML document: the `--config FILE` of every tool and the format of
// config/*.yaml. Top-level keys are sections, their members the parameters:
//
//   features:
//     leaf: 0.03
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "signature_slam/common/config.hpp"

namespace signature_slam {

class YamlParamSource final : public ParamSource {
 public:
  /// Parses a YAML file; throws ConfigError naming the file on a read or syntax error.
  static YamlParamSource from_file(const std::string& path);
  /// Parses YAML text; `origin` names it in error messages.
  static YamlParamSource from_string(const std::string& text, const std::string& origin = "yaml");

  YamlParamSource(YamlParamSource&&) noexcept;
  YamlParamSource& operator=(YamlParamSource&&) noexcept;
  ~YamlParamSource() override;

  /// Top-level section names present in the document.
  std::vector<std::string> sections() const;
  std::vector<std::string> keys(const std::string& section) const override;
  bool read(const std::string& key, double& value) const override;
  bool read(const std::string& key, int& value) const override;
  bool read(const std::string& key, bool& value) const override;
  bool read(const std::string& key, std::string& value) const override;
  bool read(const std::string& key, std::vector<double>& value) const override;

 private:
  struct Impl;
  explicit YamlParamSource(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace signature_slam
