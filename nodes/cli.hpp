// Minimal command-line handling shared by the tools: `--name value` options, `--flag` switches,
// positional words, and `--help`. Errors throw std::invalid_argument naming the option.
#pragma once

#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace signature_slam::cli {

class Args {
 public:
  /// `flags` are the options that take no value; every other `--name` takes the next word.
  Args(int argc, char** argv, const std::vector<std::string>& flags) {
    for (int i = 1; i < argc; ++i) {
      const std::string word = argv[i];
      if (word == "--help" || word == "-h") {
        help_ = true;
      } else if (word.rfind("--", 0) == 0) {
        const std::string name = word.substr(2);
        if (is_flag(flags, name)) {
          options_[name] = "true";
        } else {
          if (i + 1 >= argc) throw std::invalid_argument("--" + name + " needs a value");
          options_[name] = argv[++i];
        }
      } else {
        positional_.push_back(word);
      }
    }
  }

  bool help() const { return help_; }
  bool has(const std::string& name) const { return options_.count(name) > 0; }
  std::string get(const std::string& name, const std::string& fallback = "") const {
    const auto it = options_.find(name);
    return it == options_.end() ? fallback : it->second;
  }
  std::string require(const std::string& name) const {
    if (!has(name)) throw std::invalid_argument("missing required option --" + name);
    return get(name);
  }
  const std::vector<std::string>& positional() const { return positional_; }

  /// Refuses options that the tool does not know.
  void allow_only(const std::vector<std::string>& known) const {
    for (const auto& entry : options_) {
      bool ok = false;
      for (const auto& name : known) ok = ok || name == entry.first;
      if (!ok) throw std::invalid_argument("unknown option --" + entry.first);
    }
  }

 private:
  static bool is_flag(const std::vector<std::string>& flags, const std::string& name) {
    for (const auto& flag : flags)
      if (flag == name) return true;
    return false;
  }

  bool help_ = false;
  std::map<std::string, std::string> options_;
  std::vector<std::string> positional_;
};

/// Runs `body` and turns any exception into "<tool>: error: <message>" on stderr and exit 1.
template <class Body>
int run_tool(const char* tool, Body&& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", tool, e.what());
    return 1;
  }
}

}  // namespace signature_slam::cli
