// The configuration mechanism: YAML sections fill a config struct through its visit() list,
// unknown keys and wrong types are refused with the key's name, validate() runs once.
#include <gtest/gtest.h>

#include "signature_slam/common/config.hpp"
#include "signature_slam/common/yaml_params.hpp"

namespace signature_slam {
namespace {

struct ExampleConfig {
  static constexpr const char* kSection = "example";
  double leaf = 0.03;                                // m
  int count = 10;                                    // points
  bool enabled = true;                               // switch
  std::string mode = "fast";                         // name
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // m

  void validate() const { require(leaf > 0.0, "example/leaf", "must be > 0"); }
  template <class V>
  void visit(V&& v) {
    v("leaf", leaf);
    v("count", count);
    v("enabled", enabled);
    v("mode", mode);
    v("offset", offset);
  }
};

std::string error_of(const std::string& yaml) {
  ExampleConfig cfg;
  try {
    load_config(YamlParamSource::from_string(yaml, "test.yaml"), cfg);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, AbsentSectionKeepsDefaults) {
  ExampleConfig cfg;
  load_config(YamlParamSource::from_string("other: {x: 1}"), cfg);
  EXPECT_EQ(cfg.leaf, 0.03);
  EXPECT_EQ(cfg.count, 10);
  EXPECT_EQ(cfg.mode, "fast");
}

TEST(Config, ReadsEveryType) {
  ExampleConfig cfg;
  load_config(
      YamlParamSource::from_string("example: {leaf: 0.05, count: 4, enabled: false, mode: slow, "
                                   "offset: [1, 2.5, -3]}"),
      cfg);
  EXPECT_EQ(cfg.leaf, 0.05);
  EXPECT_EQ(cfg.count, 4);
  EXPECT_FALSE(cfg.enabled);
  EXPECT_EQ(cfg.mode, "slow");
  EXPECT_EQ(cfg.offset, Eigen::Vector3d(1.0, 2.5, -3.0));
}

TEST(Config, ErrorsNameTheKey) {
  EXPECT_NE(error_of("example: {leaff: 1}").find("example/leaff: unknown parameter"),
            std::string::npos);
  EXPECT_NE(error_of("example: {count: many}").find("example/count"), std::string::npos);
  EXPECT_NE(error_of("example: {offset: [1, 2]}").find("expected 3 numbers"), std::string::npos);
  EXPECT_NE(error_of("example: {leaf: -1}").find("example/leaf: must be > 0"), std::string::npos);
  EXPECT_NE(error_of("example: [1, 2").find("cannot parse"), std::string::npos);
  EXPECT_EQ(error_of("example: {leaf: 1}"), "");
}

TEST(Config, FieldNamesInDeclarationOrder) {
  const auto names = field_names(ExampleConfig{});
  ASSERT_EQ(names.size(), 5u);
  EXPECT_EQ(names.front(), "leaf");
  EXPECT_EQ(names.back(), "offset");
}

TEST(Config, MissingFileIsNamed) {
  try {
    YamlParamSource::from_file("/nonexistent/dir/x.yaml");
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/x.yaml"), std::string::npos);
  }
}

}  // namespace
}  // namespace signature_slam
