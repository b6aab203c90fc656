// The configuration mechanism: YAML sections fill a config struct through its visit() list,
// unknown, renamed and mistyped keys are refused with the key's name, each rule kind refuses a bad
// value naming the key, what was expected and what was given, and a config is checked once.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "signature_slam/common/config.hpp"
#include "signature_slam/common/yaml_params.hpp"

namespace signature_slam {
namespace {

struct ExampleConfig {
  static constexpr const char* kSection = "example";
  double leaf = 0.03;                                   // m
  int count = 10;                                       // points
  bool enabled = true;                                  // switch
  std::string mode = "fast";                            // name
  std::string frame = "map";                            // name
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();     // m
  Eigen::Vector3d colour{10.0, 20.0, 30.0};             // 0-255
  Eigen::Matrix2d scale = Eigen::Matrix2d::Identity();  // m^2
  std::vector<double> points;                           // m
  double share = 0.5;                                   // fraction
  double lower = 1.0;                                   // m
  double upper = 2.0;                                   // m

  template <class V>
  void visit(V&& v) {
    v("leaf", leaf, positive());
    v("count", count, between(1, 100), renamed_from("n"));
    v("enabled", enabled);
    v("mode", mode, one_of({"fast", "slow"}));
    v("frame", frame, non_empty());
    v("offset", offset);
    v("colour", colour, each(between(0.0, 255.0)));
    v("scale", scale, positive_definite());
    v("points", points,
      satisfies([](const std::vector<double>& p) { return p.size() % 2 == 0; }, "x y pairs"));
    v("share", share, greater_than(0.0) && at_most(1.0));
    v("lower", lower);
    v("upper", upper, renamed_from("top"));
  }
  void validate_relations(const RelationCheck& check) const {
    check(upper > lower, "upper", upper, "> " + check.ref("lower", lower));
  }
};

std::string error_of(const std::string& yaml) {
  try {
    (void)load_config<ExampleConfig>(YamlParamSource::from_string(yaml, "test.yaml"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, AbsentSectionKeepsDefaults) {
  const ExampleConfig cfg = load_config<ExampleConfig>(YamlParamSource::from_string("other: {}"));
  EXPECT_EQ(cfg.leaf, 0.03);
  EXPECT_EQ(cfg.count, 10);
  EXPECT_EQ(cfg.mode, "fast");
}

TEST(Config, ReadsEveryType) {
  const Validated<ExampleConfig> cfg = load_config<ExampleConfig>(YamlParamSource::from_string(
      "example: {leaf: 0.05, count: 4, enabled: false, mode: slow, offset: [1, 2.5, -3], "
      "scale: [2, 1, 1, 2], points: [0, 1]}"));
  EXPECT_EQ(cfg->leaf, 0.05);
  EXPECT_EQ(cfg->count, 4);
  EXPECT_FALSE(cfg->enabled);
  EXPECT_EQ(cfg->mode, "slow");
  EXPECT_EQ(cfg->offset, Eigen::Vector3d(1.0, 2.5, -3.0));
  EXPECT_EQ(cfg->scale(0, 1), 1.0);
  EXPECT_EQ(cfg->points, std::vector<double>({0.0, 1.0}));
}

TEST(Config, ErrorsNameTheKey) {
  EXPECT_EQ(error_of("example: {leaff: 1}"), "example/leaff: unknown parameter");
  EXPECT_NE(error_of("example: {count: many}").find("example/count"), std::string::npos);
  EXPECT_NE(error_of("example: {offset: [1, 2]}").find("example/offset: expected 3 numbers"),
            std::string::npos);
  EXPECT_NE(error_of("example: [1, 2").find("cannot parse"), std::string::npos);
  EXPECT_EQ(error_of("example: {leaf: 1}"), "");
}

TEST(Config, RenamedKeysNameTheNewOne) {
  EXPECT_EQ(error_of("example: {n: 3}"), "example/n: renamed to example/count");
  EXPECT_EQ(error_of("example: {top: 3}"), "example/top: renamed to example/upper");
  EXPECT_EQ(error_of("example: {count: 3, upper: 3}"), "");
}

// One bad value per rule kind: the message names the key, what was expected and what was given.
TEST(Config, EachRuleKindRefusesABadValue) {
  EXPECT_EQ(error_of("example: {leaf: 0}"), "example/leaf: expected > 0, got 0");
  EXPECT_EQ(error_of("example: {leaf: -0.25}"), "example/leaf: expected > 0, got -0.25");
  EXPECT_EQ(error_of("example: {count: 0}"), "example/count: expected in [1, 100], got 0");
  EXPECT_EQ(error_of("example: {count: 101}"), "example/count: expected in [1, 100], got 101");
  EXPECT_EQ(error_of("example: {count: 100}"), "");
  EXPECT_EQ(error_of("example: {mode: quick}"),
            "example/mode: expected one of \"fast\", \"slow\", got \"quick\"");
  EXPECT_EQ(error_of("example: {frame: ''}"),
            "example/frame: expected a non-empty string, got \"\"");
  EXPECT_EQ(error_of("example: {colour: [0, 256, 0]}"),
            "example/colour: expected each element in [0, 255], got [0, 256, 0]");
  EXPECT_EQ(error_of("example: {scale: [1, 0, 0, -1]}"),
            "example/scale: expected a symmetric positive-definite matrix, got [1, 0, 0, -1]");
  EXPECT_EQ(error_of("example: {scale: [1, 0.5, 0, 1]}"),
            "example/scale: expected a symmetric positive-definite matrix, got [1, 0.5, 0, 1]");
  EXPECT_EQ(error_of("example: {points: [1, 2, 3]}"),
            "example/points: expected x y pairs, got [1, 2, 3]");
  EXPECT_EQ(error_of("example: {share: 0}"), "example/share: expected in (0, 1], got 0");
  EXPECT_EQ(error_of("example: {share: 1.5}"), "example/share: expected in (0, 1], got 1.5");
  EXPECT_EQ(error_of("example: {share: 1}"), "");
  EXPECT_EQ(error_of("example: {upper: 0.5}"),
            "example/upper: expected > example/lower (1), got 0.5");
}

std::string error_of(const ExampleConfig& cfg) {
  try {
    (void)Validated<ExampleConfig>(cfg);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// Doubles are finite whatever their rule; ints and strings have no such default. A YAML file
// cannot even carry one (its reader refuses .inf and .nan); a struct filled in code can.
TEST(Config, DoublesMustBeFinite) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ExampleConfig cfg;
  cfg.leaf = inf;
  EXPECT_EQ(error_of(cfg), "example/leaf: expected a finite number > 0, got inf");
  cfg = ExampleConfig{};
  cfg.lower = nan;
  EXPECT_EQ(error_of(cfg), "example/lower: expected a finite number, got nan");
  cfg = ExampleConfig{};
  cfg.lower = -inf;
  EXPECT_EQ(error_of(cfg), "example/lower: expected a finite number, got -inf");
  cfg = ExampleConfig{};
  cfg.offset.y() = inf;
  EXPECT_EQ(error_of(cfg), "example/offset: expected finite numbers, got [0, inf, 0]");
  cfg = ExampleConfig{};
  cfg.points = {0.0, nan};
  EXPECT_EQ(error_of(cfg), "example/points: expected finite numbers, x y pairs, got [0, nan]");

  EXPECT_EQ(error_of("example: {leaf: .inf}"),
            "example/leaf: '.inf' is not a finite number in test.yaml");
  EXPECT_EQ(error_of("example: {points: [0, .nan]}"),
            "example/points: '.nan' is not a finite number in test.yaml");
}

TEST(Config, ValuesPrintInTheFewestDigitsThatReadBack) {
  EXPECT_EQ(config_text(0.1), "0.1");
  EXPECT_EQ(config_text(1.425e-3), "0.001425");
  EXPECT_EQ(config_text(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(config_text(-7), "-7");
  EXPECT_EQ(config_text(100.0), "100");
  EXPECT_EQ(config_text(1e-8), "1e-08");
  EXPECT_EQ(config_text(2.5e20), "2.5e+20");
  EXPECT_EQ(config_text(std::string("a")), "\"a\"");
}

TEST(Config, IntervalsIntersect) {
  EXPECT_EQ((at_least(0.0) && less_than(1.0)).expected(), "in [0, 1)");
  EXPECT_EQ((positive() && at_least(0.0)).expected(), "> 0");
  EXPECT_EQ((between(0.0, 2.0) && between(1.0, 3.0)).expected(), "in [1, 2]");
  EXPECT_TRUE((greater_than(0.0) && at_most(1.0)).contains(1.0));
  EXPECT_FALSE((greater_than(0.0) && at_most(1.0)).contains(0.0));
}

TEST(Config, FieldNamesInDeclarationOrder) {
  const auto names = field_names(ExampleConfig{});
  ASSERT_EQ(names.size(), 12u);
  EXPECT_EQ(names.front(), "leaf");
  EXPECT_EQ(names.back(), "upper");
}

TEST(Config, ValidatedChecksAPlainStruct) {
  ExampleConfig bad;
  bad.leaf = -1.0;
  EXPECT_THROW(Validated<ExampleConfig>{bad}, ConfigError);
  EXPECT_NO_THROW(Validated<ExampleConfig>{ExampleConfig{}});
}

// ---- Validation runs once per construction ----------------------------------------------------

int g_checks = 0;

struct CountedConfig {
  static constexpr const char* kSection = "counted";
  double value = 1.0;  // m
  template <class V>
  void visit(V&& v) {
    v("value", value, positive());
  }
  void validate_relations(const RelationCheck&) const { ++g_checks; }
};

struct OtherCounted : CountedConfig {
  static constexpr const char* kSection = "other";
};

struct CountedSections {
  CountedConfig first;
  OtherCounted second;
  template <class F>
  void visit_sections(F&& f) {
    f(first);
    f(second);
  }
};

// A module as the library's: its constructor takes a validated config.
class CountedModule {
 public:
  explicit CountedModule(Validated<CountedConfig> config) : config_(*config) {}
  double value() const { return config_.value; }

 private:
  CountedConfig config_;
};

// A facade as the Pipeline: validates the whole once, hands each section on.
class CountedFacade {
 public:
  explicit CountedFacade(const Validated<CountedSections>& config)
      : first_(config.section(&CountedSections::first)),
        second_(config.section(&CountedSections::second)) {}

 private:
  CountedModule first_;
  Validated<OtherCounted> second_;
};

TEST(Config, LoadingChecksOnce) {
  g_checks = 0;
  const Validated<CountedConfig> loaded =
      load_config<CountedConfig>(YamlParamSource::from_string("counted: {value: 2}"));
  EXPECT_EQ(g_checks, 1);
  const CountedModule module(loaded);  // a validated config is not checked again
  const Validated<CountedConfig> copy = loaded;
  EXPECT_EQ(g_checks, 1);
  EXPECT_EQ(module.value(), 2.0);
  EXPECT_EQ(copy->value, 2.0);
}

TEST(Config, APlainStructIsCheckedOnceByTheConstructor) {
  g_checks = 0;
  const CountedModule module(CountedConfig{});
  EXPECT_EQ(g_checks, 1);
  CountedConfig bad;
  bad.value = 0.0;
  EXPECT_THROW(CountedModule{bad}, ConfigError);
}

TEST(Config, SectionsAreCheckedOnceEach) {
  g_checks = 0;
  const Validated<CountedSections> loaded = load_config<CountedSections>(
      YamlParamSource::from_string("counted: {value: 2}\nother: {value: 3}"));
  EXPECT_EQ(g_checks, 2);
  const CountedFacade facade(loaded);
  EXPECT_EQ(g_checks, 2);
  EXPECT_EQ(loaded->second.value, 3.0);
  EXPECT_EQ(section_names<CountedSections>(), std::vector<std::string>({"counted", "other"}));
  try {
    (void)load_config<CountedSections>(YamlParamSource::from_string("other: {value: -1}"));
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "other/value: expected > 0, got -1");
  }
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
