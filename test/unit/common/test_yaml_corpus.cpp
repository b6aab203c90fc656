// YamlParamSource on every parameter file of the hostile-input corpus (test/corpus/yaml), read
// into a config of this test's own (the loader, not any module's keys): malformed YAML, wrong
// shapes, wrong types, numbers out of range, NaN and infinity are refused with a ConfigError
// naming the file and the key.
#include <gtest/gtest.h>

#include "common/corpus.hpp"
#include "signature_slam/common/config.hpp"
#include "signature_slam/common/yaml_params.hpp"

namespace signature_slam {
namespace {

using test::CorpusEntry;

struct ExampleConfig {
  static constexpr const char* kSection = "example";
  double leaf = 0.03;                                // m
  int count = 10;                                    // points
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // m

  template <class V>
  void visit(V&& v) {
    v("leaf", leaf);
    v("count", count);
    v("offset", offset);
  }
};

class YamlCorpus : public ::testing::TestWithParam<CorpusEntry> {};

TEST_P(YamlCorpus, RefusedWithTheFileAndTheKeyOrRead) {
  test::expect_outcome<ConfigError>(GetParam(), true, [&] {
    static_cast<void>(load_config<ExampleConfig>(YamlParamSource::from_file(GetParam().path)));
  });
}

INSTANTIATE_TEST_SUITE_P(Corpus, YamlCorpus, ::testing::ValuesIn(test::corpus_entries("yaml")),
                         test::corpus_test_name);

}  // namespace
}  // namespace signature_slam
