#include "signature_slam/common/yaml_params.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>
#include <type_traits>
#include <utility>

namespace signature_slam {
namespace {

bool is_plain_scalar(const YAML::Node& node) {
  return node.IsScalar() && node.Tag() == "?";
}

// Why a parameter's value cannot be a number of this file, or "": a plain scalar that YAML reads
// as a non-finite float (.nan, .inf) or a decimal number beyond the range of a double.
std::string number_problem(const YAML::Node& node) {
  if (!is_plain_scalar(node)) return "";
  const std::string& text = node.Scalar();
  double value = 0.0;
  if (YAML::convert<double>::decode(node, value) && !std::isfinite(value)) {
    return "'" + text + "' is not a finite number";
  }
  errno = 0;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  if (!text.empty() && *end == '\0' && errno == ERANGE && std::abs(value) == HUGE_VAL) {
    return "'" + text + "' is out of range";
  }
  return "";
}

std::string key_text(const YAML::Node& key) {
  return key.IsScalar() ? key.Scalar() : "";
}

// The document's shape, checked once on loading: a map of sections, each a map of parameters
// (or empty), names that are words and given once, and no number a parameter cannot hold.
void check_document(const YAML::Node& root, const std::string& origin) {
  const std::string in = " in " + origin;
  std::set<std::string> sections;
  for (const auto& section : root) {
    const std::string name = key_text(section.first);
    require(section.first.IsScalar(), origin, "a section name is not a word");
    require(sections.insert(name).second, name, "given twice" + in);
    const YAML::Node& body = section.second;
    require(body.IsNull() || body.IsMap(), name, "expected a map of parameters" + in);
    std::set<std::string> keys;
    for (const auto& entry : body) {
      require(entry.first.IsScalar(), name, "a parameter name is not a word" + in);
      const std::string key = name + "/" + entry.first.Scalar();
      require(keys.insert(entry.first.Scalar()).second, key, "given twice" + in);
      std::string problem = number_problem(entry.second);
      for (std::size_t i = 0;
           problem.empty() && entry.second.IsSequence() && i < entry.second.size(); ++i) {
        problem = number_problem(entry.second[i]);
      }
      require(problem.empty(), key, problem + in);
    }
  }
}

// "digits" (with a sign) that an int cannot hold, for a clearer message than "not an integer".
bool is_integer_text(const std::string& text) {
  const std::size_t start = !text.empty() && (text[0] == '-' || text[0] == '+') ? 1 : 0;
  if (start == text.size()) return false;
  for (std::size_t i = start; i < text.size(); ++i)
    if (text[i] < '0' || text[i] > '9') return false;
  return true;
}

}  // namespace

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
    require(node.IsScalar(), key, std::string("expected ") + type + " in " + origin);
    try {
      value = node.as<T>();
    } catch (const YAML::Exception&) {
      const bool range = std::is_same_v<T, int> && is_integer_text(node.Scalar());
      throw ConfigError(key + ": " +
                        (range
                             ? "'" + node.Scalar() + "' is out of range for an integer in " + origin
                             : std::string("expected ") + type + " in " + origin + ", got '" +
                                   node.Scalar() + "'"));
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
  check_document(impl->root, path);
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
  if (impl->root.IsMap()) check_document(impl->root, origin);
  return YamlParamSource(std::move(impl));
}

std::vector<std::string> YamlParamSource::sections() const {
  std::vector<std::string> out;
  if (!impl_->root.IsMap()) return out;
  for (const auto& entry : impl_->root) out.push_back(entry.first.Scalar());
  return out;
}

std::vector<std::string> YamlParamSource::keys(const std::string& section) const {
  std::vector<std::string> out;
  if (!impl_->root.IsMap()) return out;
  const YAML::Node node = impl_->root[section];
  if (!node || node.IsNull()) return out;
  for (const auto& entry : node) out.push_back(entry.first.Scalar());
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
