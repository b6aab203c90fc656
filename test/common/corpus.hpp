// The hostile-input corpus of test/corpus/ (generate.py): its files by kind, with what the entry
// point must do with each (expected.tsv, and found.tsv for the inputs fuzzing found), and a check
// of that outcome for parameterised tests.
#pragma once

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace signature_slam::test {

struct CorpusEntry {
  std::string path;                // absolute
  std::string name;                // "<kind>/<file>"
  bool ok = false;                 // the entry point must accept it
  std::vector<std::string> words;  // which its error message must contain otherwise
};

inline std::string corpus_dir() {
  return SIGNATURE_SLAM_CORPUS_DIR;
}

/// The entries of one kind (the folder: "pcd", "map", ...), from both lists; none is an error.
inline std::vector<CorpusEntry> corpus_entries(const std::string& kind) {
  std::vector<CorpusEntry> out;
  for (const char* list : {"expected.tsv", "found.tsv"}) {
    std::ifstream in(corpus_dir() + "/" + list);
    for (std::string line; std::getline(in, line);) {
      const auto tab = line.find('\t');
      if (line.empty() || line[0] == '#' || tab == std::string::npos) continue;
      CorpusEntry e;
      e.name = line.substr(0, tab);
      if (e.name.rfind(kind + "/", 0) != 0) continue;
      e.path = corpus_dir() + "/" + e.name;
      const std::string expect = line.substr(tab + 1);
      e.ok = expect.rfind("ok", 0) == 0;
      const auto colon = expect.find(':');
      std::stringstream words(colon == std::string::npos ? "" : expect.substr(colon + 1));
      for (std::string w; std::getline(words, w, '|');) e.words.push_back(w);
      out.push_back(e);
    }
  }
  if (out.empty()) throw std::runtime_error("no corpus entries of kind " + kind);
  return out;
}

/// A gtest parameter name for an entry: its file name with every other character than a letter
/// or digit as '_'.
inline std::string corpus_test_name(const ::testing::TestParamInfo<CorpusEntry>& info) {
  std::string out = info.param.name.substr(info.param.name.find('/') + 1);
  for (char& c : out)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return out;
}

/// Runs `call` on an entry: an accepted one must not throw, a refused one must throw `Error`
/// whose message contains every expected word and, if `names_file`, the file's path.
template <class Error, class Call>
void expect_outcome(const CorpusEntry& e, bool names_file, Call&& call) {
  if (e.ok) {
    EXPECT_NO_THROW(call()) << e.name;
    return;
  }
  try {
    call();
    ADD_FAILURE() << e.name << ": accepted, expected an error";
  } catch (const Error& error) {
    const std::string message = error.what();
    if (names_file) {
      EXPECT_NE(message.find(e.path), std::string::npos) << message;
    }
    for (const std::string& w : e.words)
      EXPECT_NE(message.find(w), std::string::npos) << "'" << w << "' not in: " << message;
  }
}

}  // namespace signature_slam::test
