// getopt_long(3) helpers shared by dpfw and dpctl (no exceptions, no heap): every bad argument
// is reported as "PROGRAM: what: why" on stderr, naming the option and the reason.
//
// Conventions of the callers: opterr = 0 (the programs print the messages), the short-option
// string starts with ':' (a missing value returns ':'), and every long-only option has a val
// of kLongOnly or above so that it never collides with a short option's character.
#pragma once

#include <getopt.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <limits>

#include "firmware/programs/cli_number.hpp"

namespace dp::programs {

/// First val of the long-only options (above every character a short option can have).
inline constexpr int kLongOnly = 256;

/// The long option of opts (terminated by a null name) whose val is val, or nullptr.
[[nodiscard]] inline const option* find_long_option(const option* opts, int val) noexcept {
  for (const option* o = opts; o->name != nullptr; ++o) {
    if (o->flag == nullptr && o->val == val) {
      return o;
    }
  }
  return nullptr;
}

/// Number of long options of opts whose name starts with the name in arg ("--NAME[=VALUE]").
[[nodiscard]] inline int count_prefix_matches(const option* opts, const char* arg) noexcept {
  if (std::strncmp(arg, "--", 2) != 0) {
    return 0;
  }
  const char* name = arg + 2;
  const char* eq = std::strchr(name, '=');
  const std::size_t len = eq != nullptr ? static_cast<std::size_t>(eq - name) : std::strlen(name);
  int n = 0;
  for (const option* o = opts; o->name != nullptr; ++o) {
    if (std::strncmp(o->name, name, len) == 0) {
      ++n;
    }
  }
  return n;
}

/// Reports the error result c of getopt_long ('?' or ':'); arg is the argument it stopped at
/// (argv[optind - 1]), opts the long options passed to it. O(number of options).
inline void report_getopt_error(const char* prog, const option* opts, int c,
                                const char* arg) noexcept {
  const option* o = find_long_option(opts, optopt);
  if (c == ':') {
    if (o != nullptr) {
      std::fprintf(stderr, "%s: missing value for --%s\n", prog, o->name);
    } else {
      std::fprintf(stderr, "%s: missing value for -%c\n", prog, optopt);
    }
  } else if (o != nullptr && o->has_arg == no_argument) {
    std::fprintf(stderr, "%s: --%s takes no value ('%s')\n", prog, o->name, arg);
  } else if (optopt != 0) {
    std::fprintf(stderr, "%s: unknown option -%c\n", prog, optopt);
  } else if (count_prefix_matches(opts, arg) > 1) {
    std::fprintf(stderr, "%s: ambiguous option %s\n", prog, arg);
  } else {
    std::fprintf(stderr, "%s: unknown option %s\n", prog, arg);
  }
}

/// Parses the value text of option --name as a finite number (parse_double: the whole string);
/// otherwise prints "PROG: --NAME: "TEXT" is not a number" and returns false (out untouched).
[[nodiscard]] inline bool parse_number_option(const char* prog, const char* name, const char* text,
                                              double& out) noexcept {
  if (parse_double(text, out)) {
    return true;
  }
  std::fprintf(stderr, "%s: --%s: \"%s\" is not a number\n", prog, name,
               text != nullptr ? text : "");
  return false;
}

/// Prints "PROG: --NAME: "TEXT" is out of range (expected ...)" for a number outside its range.
inline void report_out_of_range(const char* prog, const char* name, const char* text,
                                const char* expected) noexcept {
  std::fprintf(stderr, "%s: --%s: \"%s\" is out of range (expected %s)\n", prog, name, text,
               expected);
}

/// Which end of a range is open: kAtLeast is [lo, hi], kAbove is (lo, hi].
enum class LowerBound { kAtLeast, kAbove };

/// parse_number_option, then the range check: lo..hi (hi = +inf: no upper bound). Reports
/// "expected a number >= LO" / "> LO" / "LO..HI" and returns false outside. O(length of text).
[[nodiscard]] inline bool parse_number_in_range(const char* prog, const char* name,
                                                const char* text, double lo, double hi,
                                                LowerBound bound, double& out) noexcept {
  double v = 0.0;
  if (!parse_number_option(prog, name, text, v)) {
    return false;
  }
  const bool above_lo = bound == LowerBound::kAbove ? v > lo : v >= lo;
  if (above_lo && v <= hi) {
    out = v;
    return true;
  }
  std::array<char, 48> expected{};
  if (hi == std::numeric_limits<double>::infinity()) {
    (void)std::snprintf(expected.data(), expected.size(), "a number %s %g",
                        bound == LowerBound::kAbove ? ">" : ">=", lo);
  } else {
    (void)std::snprintf(expected.data(), expected.size(), "%g..%g", lo, hi);
  }
  report_out_of_range(prog, name, text, expected.data());
  return false;
}

}  // namespace dp::programs
