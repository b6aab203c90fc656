// The tools' command lines: CLI11 (`--name value`, `--name=value`, flags, positionals, `--help`)
// with the project's conventions: every numeric option checks its text and an error names the
// option and the type it expects ("--rate: expected a number, got 'abc'"); any error ends the
// tool with "<tool>: error: <message>" on stderr and exit code 1.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace signature_slam::cli {

/// A validator that accepts only text reading as a T, saying which type it expected.
template <class T>
CLI::Validator expects() {
  static_assert(std::is_arithmetic_v<T>, "numeric options only");
  const std::string what = std::is_floating_point_v<T> ? "a number"
                           : std::is_unsigned_v<T>     ? "a non-negative integer"
                                                       : "an integer";
  return CLI::Validator(
      [what](std::string& text) {
        T value{};
        const bool negative = !text.empty() && text[0] == '-';
        if ((std::is_unsigned_v<T> && negative) || !CLI::detail::lexical_cast(text, value)) {
          return "expected " + what + ", got '" + text + "'";
        }
        return std::string();
      },
      std::is_floating_point_v<T> ? "NUMBER" : "INTEGER");
}

/// `app.add_option` for a number, with the type check above and the default shown in --help.
template <class T>
CLI::Option* number(CLI::App& app, const std::string& name, T& value, const std::string& help) {
  return app.add_option(name, value, help)->check(expects<T>())->capture_default_str();
}

/// Parses the command line into `app`'s options, then runs `body`. `--help` prints the usage
/// (exit 0); a command-line error or an exception from `body` prints "<tool>: error: ..." and
/// returns 1.
inline int run_tool(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  const std::string tool = app.get_name();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    return 0;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: error: %s (see --help)\n", tool.c_str(), e.what());
    return 1;
  }
  try {
    return body();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", tool.c_str(), e.what());
    return 1;
  }
}

}  // namespace signature_slam::cli
