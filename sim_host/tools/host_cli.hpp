// Command-line parsing of the host programs on CLI11 (Debian libcli11-dev, header-only): strict
// numbers and one error format. Every bad argument is reported on stderr as
//   PROGRAM: --option: "text" is not a number        (or: is out of range (expected ...))
//   PROGRAM: unknown option --foo | missing value for --T | unexpected argument x
// followed by the program's usage line, and the program exits with its usage status; --help
// prints the generated help on stdout and exits 0.
#pragma once

// GCC 12 at -O2 reports a false "potential null pointer dereference" in libstdc++'s string as
// inlined into CLI::detail::split (CLI11 2.1.2); the pragma covers CLI11's own functions only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>
#pragma GCC diagnostic pop

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace dp::cli {

/// The whole of text as a finite double (strtod: no "12abc", "", inf, nan, overflow).
[[nodiscard]] inline bool parse_number(const std::string& text, double& out) {
  if (text.empty()) {
    return false;
  }
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (errno != 0 || end != text.c_str() + text.size() || !std::isfinite(v)) {
    return false;
  }
  out = v;
  return true;
}

/// The whole of text as a decimal integer (strtol, base 10).
[[nodiscard]] inline bool parse_integer(const std::string& text, long& out) {
  if (text.empty()) {
    return false;
  }
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (errno != 0 || end != text.c_str() + text.size()) {
    return false;
  }
  out = v;
  return true;
}

inline std::string in_quotes(const std::string& text) {
  return "\"" + text + "\"";
}

inline std::string format_number(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

/// Validator: a finite number (the whole string); with in_range, also in_range(value), else
/// "out of range (expected <expected>)".
inline CLI::Validator number(std::function<bool(double)> in_range = {}, std::string expected = {}) {
  return CLI::Validator(
      [in_range = std::move(in_range),
       expected = std::move(expected)](std::string& s) -> std::string {
        double v = 0.0;
        if (!parse_number(s, v)) {
          return in_quotes(s) + " is not a number";
        }
        if (in_range && !in_range(v)) {
          return in_quotes(s) + " is out of range (expected " + expected + ")";
        }
        return {};
      },
      "");
}
inline CLI::Validator number_above(double lo) {
  return number([lo](double v) { return v > lo; }, "a number > " + format_number(lo));
}
inline CLI::Validator number_at_least(double lo) {
  return number([lo](double v) { return v >= lo; }, "a number >= " + format_number(lo));
}

/// Validator: a decimal integer in [lo, hi].
inline CLI::Validator integer_in(long lo, long hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) -> std::string {
        long v = 0;
        if (!parse_integer(s, v)) {
          return in_quotes(s) + " is not an integer";
        }
        if (v < lo || v > hi) {
          return in_quotes(s) + " is out of range (expected " + std::to_string(lo) + ".." +
                 std::to_string(hi) + ")";
        }
        return {};
      },
      "");
}

/// Validator: one of the words in choices.
inline CLI::Validator one_of(std::vector<std::string> choices) {
  std::string list;
  for (const auto& c : choices) {
    list += (list.empty() ? "" : ", ") + c;
  }
  return CLI::Validator(
      [choices = std::move(choices), list](std::string& s) -> std::string {
        for (const auto& c : choices) {
          if (s == c) {
            return {};
          }
        }
        return in_quotes(s) + " is not one of " + list;
      },
      "");
}

/// A CLI11 message in the programs' vocabulary: "missing value for --T" for CLI11's
/// "--T: 1 required FLOAT missing"; the others (validators, "--out is required") unchanged.
inline std::string reword(const CLI::Error& e) {
  std::string m = e.what();
  const auto colon = m.find(": ");
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e) != nullptr && colon != std::string::npos &&
      m.size() > 8 && m.compare(m.size() - 8, 8, " missing") == 0) {
    return "missing value for " + m.substr(0, colon);
  }
  return m;
}

/// Parses argv into app. Returns -1 when the program should go on; otherwise the status to exit
/// with: 0 after --help (help on stdout), usage_status after a bad argument (the message, named
/// by app's name, and usage on stderr). Arguments CLI11 does not recognise are reported as
/// "unknown option X" (starting with '-') or "unexpected argument X". A single-value option
/// given twice takes the last value, as the programs' hand-written parsers did.
inline int parse(CLI::App& app, int argc, const char* const* argv, int usage_status,
                 const std::string& usage) {
  app.allow_extras();
  for (CLI::Option* o : app.get_options()) {
    if (o->get_items_expected_max() <= 1) {
      o->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    }
  }
  const std::string name = app.get_name();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::ParseError& e) {
    std::cerr << name << ": " << reword(e) << "\n" << usage;
    return usage_status;
  }
  const std::vector<std::string> extra = app.remaining();
  if (!extra.empty()) {
    const std::string& a = extra.front();
    std::cerr << name << ": "
              << (a.size() > 1 && a[0] == '-' ? "unknown option " : "unexpected argument ") << a
              << "\n"
              << usage;
    return usage_status;
  }
  return -1;
}

}  // namespace dp::cli
