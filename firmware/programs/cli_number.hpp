// Command-line number parsing shared by dpfw and dpctl (no exceptions, no heap).
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace dp::programs {

/// Parses the whole of s as a finite double into out; false (out untouched) for nullptr, an empty
/// or partly numeric string, overflow, inf or nan. O(strlen(s)).
[[nodiscard]] inline bool parse_double(const char* s, double& out) noexcept {
  if (s == nullptr) {
    return false;
  }
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s, &end);
  if (errno != 0 || end == s || *end != '\0' || !std::isfinite(v)) {
    return false;
  }
  out = v;
  return true;
}

}  // namespace dp::programs
