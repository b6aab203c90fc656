// Links the installed-style package and calls real library code: a config section parsed from
// YAML, a default kept, and a bad value refused with the field named.
#include <cstdio>
#include <signature_slam/common/config.hpp>
#include <signature_slam/common/yaml_params.hpp>
#include <string>

namespace {

struct ConsumerConfig {
  static constexpr const char* kSection = "consumer";
  double leaf = 0.03;  // m
  int k = 10;          // neighbours
  template <class V>
  void visit(V&& v) {
    v("leaf", leaf, signature_slam::positive());
    v("k", k, signature_slam::at_least(1));
  }
};

}  // namespace

int main() {
  using signature_slam::YamlParamSource;
  const ConsumerConfig cfg = signature_slam::load_config<ConsumerConfig>(
      YamlParamSource::from_string("consumer: {leaf: 0.05}"));
  if (cfg.leaf != 0.05 || cfg.k != 10) {
    std::fprintf(stderr, "consumer: wrong values leaf=%g k=%d\n", cfg.leaf, cfg.k);
    return 1;
  }
  try {
    (void)signature_slam::load_config<ConsumerConfig>(
        YamlParamSource::from_string("consumer: {leaf: -1}"));
    std::fprintf(stderr, "consumer: a negative leaf was accepted\n");
    return 1;
  } catch (const signature_slam::ConfigError& e) {
    if (std::string(e.what()).find("consumer/leaf") == std::string::npos) return 1;
  }
  std::printf("consumer: OK\n");
  return 0;
}
