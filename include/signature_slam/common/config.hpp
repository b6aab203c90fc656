// The configuration mechanism shared by every module.
//
// Each module has one config struct with its defaults in the member initialisers (and nowhere
// else), a unit in a comment on every field, a `validate()` that throws ConfigError naming the
// field, a `visit(v)` that lists its fields by name, and the name of its section:
//
//   struct FooConfig {
//     static constexpr const char* kSection = "foo";
//     double leaf = 0.03;  // m, voxel edge
//     void validate() const { require(leaf > 0.0, "foo/leaf", "must be > 0"); }
//     template <class V> void visit(V&& v) { v("leaf", leaf); }
//   };
//
// `load_config()` fills such a struct from any ParamSource (a YAML file, the ROS parameter
// server), refuses unknown keys, then validates once. The parameter names are therefore written
// exactly once, in `visit`.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace signature_slam {

/// A configuration value is missing, unknown, of the wrong type or out of range.
class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Throws ConfigError("<field>: <what>") unless `ok`.
inline void require(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw ConfigError(field + ": " + what);
}

/// Where parameter values come from. Keys are "section/name" (e.g. "features/leaf_size").
/// Each `read` returns false when the key is absent and throws ConfigError when it is present
/// but has the wrong type.
class ParamSource {
 public:
  virtual ~ParamSource() = default;
  /// Names (without the section prefix) present under `section`.
  virtual std::vector<std::string> keys(const std::string& section) const = 0;
  virtual bool read(const std::string& key, double& value) const = 0;
  virtual bool read(const std::string& key, int& value) const = 0;
  virtual bool read(const std::string& key, bool& value) const = 0;
  virtual bool read(const std::string& key, std::string& value) const = 0;
  virtual bool read(const std::string& key, std::vector<double>& value) const = 0;
};

namespace detail {

struct NameCollector {
  std::vector<std::string> names;
  template <class T>
  void operator()(const char* name, T&) {
    names.emplace_back(name);
  }
};

struct SourceReader {
  const ParamSource& source;
  std::string section;

  template <class T>
  void operator()(const char* name, T& value) {
    source.read(section + "/" + name, value);
  }

  // Fixed-size Eigen vectors and matrices are read as flat lists, row by row.
  template <class Scalar, int R, int C, int O, int MR, int MC>
  void operator()(const char* name, Eigen::Matrix<Scalar, R, C, O, MR, MC>& value) {
    static_assert(R > 0 && C > 0, "only fixed-size Eigen types are configurable");
    const std::string key = section + "/" + name;
    std::vector<double> flat;
    if (!source.read(key, flat)) return;
    require(flat.size() == static_cast<std::size_t>(R * C), key,
            "expected " + std::to_string(R * C) + " numbers, got " + std::to_string(flat.size()));
    for (int r = 0; r < R; ++r)
      for (int c = 0; c < C; ++c) value(r, c) = static_cast<Scalar>(flat[r * C + c]);
  }
};

}  // namespace detail

/// The parameter names of a config struct, in declaration order.
template <class Config>
std::vector<std::string> field_names(Config cfg) {
  detail::NameCollector collector;
  cfg.visit(collector);
  return collector.names;
}

/// Fills `cfg` from `source` under `Config::kSection`, keeping the struct's defaults for absent
/// keys. Throws ConfigError for an unknown key, a wrong type, or a value that fails `validate()`.
template <class Config>
void load_config(const ParamSource& source, Config& cfg) {
  const std::string section = Config::kSection;
  const std::vector<std::string> known = field_names(cfg);
  for (const std::string& key : source.keys(section)) {
    require(std::find(known.begin(), known.end(), key) != known.end(), section + "/" + key,
            "unknown parameter");
  }
  detail::SourceReader reader{source, section};
  cfg.visit(reader);
  cfg.validate();
}

}  // namespace signature_slam
