#include "signature_slam/common/yaml_params.hpp"

#include <yaml-cpp/yaml.h>

#include <utility>

namespace signature_slam {

struct YamlParamSource::Impl {
  YAML::Node root;
  std::string origin;

  // The node at "section/name", or an undefined node when absent.
  YAML::Node find(const std::string& key) const {
    const auto slash = key.find('/');
    if (slash == std::string::npos) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node section = root[key.substr(0, slash)];
    if (!section || !section.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    return section[key.substr(slash + 1)];
  }

  template <class T>
  bool read_scalar(const std::string& key, T& value, const char* type) const {
    const YAML::Node node = find(key);
    if (!node) return false;
    try {
      require(node.IsScalar(), key, std::string("expected ") + type);
      value = node.as<T>();
    } catch (const YAML::Exception&) {
      throw ConfigError(key + ": expected " + type + " in " + origin + ", got '" +
                        YAML::Dump(node) + "'");
    }
    return true;
  }
};

YamlParamSource::YamlParamSource(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
YamlParamSource::YamlParamSource(YamlParamSource&&) noexcept = default;
YamlParamSource& YamlParamSource::operator=(YamlParamSource&&) noexcept = default;
YamlParamSource::~YamlParamSource() = default;

YamlParamSource YamlParamSource::from_file(const std::string& path) {
  auto impl = std::make_unique<Impl>();
  impl->origin = path;
  try {
    impl->root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": cannot read YAML: " + e.what());
  }
  require(!impl->root || impl->root.IsMap(), path, "top level must be a map of sections");
  return YamlParamSource(std::move(impl));
}

YamlParamSource YamlParamSource::from_string(const std::string& text, const std::string& origin) {
  auto impl = std::make_unique<Impl>();
  impl->origin = origin;
  try {
    impl->root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ": cannot parse YAML: " + e.what());
  }
  require(!impl->root || impl->root.IsNull() || impl->root.IsMap(), origin,
          "top level must be a map of sections");
  return YamlParamSource(std::move(impl));
}

std::vector<std::string> YamlParamSource::sections() const {
  std::vector<std::string> out;
  if (!impl_->root.IsMap()) return out;
  for (const auto& entry : impl_->root) out.push_back(entry.first.as<std::string>());
  return out;
}

std::vector<std::string> YamlParamSource::keys(const std::string& section) const {
  std::vector<std::string> out;
  if (!impl_->root.IsMap()) return out;
  const YAML::Node node = impl_->root[section];
  if (!node) return out;
  require(node.IsMap(), section, "expected a map of parameters in " + impl_->origin);
  for (const auto& entry : node) out.push_back(entry.first.as<std::string>());
  return out;
}

bool YamlParamSource::read(const std::string& key, double& value) const {
  return impl_->read_scalar(key, value, "a number");
}

bool YamlParamSource::read(const std::string& key, int& value) const {
  return impl_->read_scalar(key, value, "an integer");
}

bool YamlParamSource::read(const std::string& key, bool& value) const {
  return impl_->read_scalar(key, value, "true or false");
}

bool YamlParamSource::read(const std::string& key, std::string& value) const {
  return impl_->read_scalar(key, value, "a string");
}

bool YamlParamSource::read(const std::string& key, std::vector<double>& value) const {
  const YAML::Node node = impl_->find(key);
  if (!node) return false;
  try {
    require(node.IsSequence(), key, "expected a list of numbers in " + impl_->origin);
    value = node.as<std::vector<double>>();
  } catch (const YAML::Exception&) {
    throw ConfigError(key + ": expected a list of numbers in " + impl_->origin);
  }
  return true;
}

}  // namespace signature_slam
