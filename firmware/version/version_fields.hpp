// The build version as numbers, for the bus (DBC DpVersion, 0x185): the project version and the
// first 7 hex digits of the git commit (git's default short form), parsed from
// dp::build_version()'s text "MAJOR.MINOR.PATCH+gHEX[.dirty]" (or "+unknown"). Header-only so
// that the firmware core carries the fields without linking the generated version library.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string_view>

namespace dp {

struct VersionFields {
  std::uint8_t major{0U};    ///< 0..63 on the bus
  std::uint8_t minor{0U};    ///< 0..63 on the bus
  std::uint8_t patch{0U};    ///< 0..255
  std::uint32_t commit{0U};  ///< first 7 hex digits of the commit (28 bits)
  bool commit_known{false};  ///< built from a git checkout
  bool dirty{false};         ///< with uncommitted changes
  bool valid{false};         ///< the text parsed
};

/// Fields of "MAJOR.MINOR.PATCH+gHEX[.dirty]" or "MAJOR.MINOR.PATCH+unknown"; valid false for
/// any other text, a number beyond the bus fields (major/minor > 63, patch > 255) or fewer than
/// 7 hex digits. O(length).
[[nodiscard]] constexpr VersionFields parse_version(std::string_view text) noexcept {
  VersionFields v{};
  std::size_t i = 0U;
  std::array<std::uint32_t, 3> parts{};
  for (std::size_t k = 0U; k < 3U; ++k) {
    const std::size_t from = i;
    while (i < text.size() && text[i] >= '0' && text[i] <= '9' && i - from < 4U) {
      parts[k] = parts[k] * 10U + static_cast<std::uint32_t>(text[i] - '0');
      ++i;
    }
    if (i == from || i >= text.size() || text[i] != (k < 2U ? '.' : '+')) {
      return VersionFields{};
    }
    ++i;
  }
  if (parts[0] > 63U || parts[1] > 63U || parts[2] > 255U) {
    return VersionFields{};
  }
  v.major = static_cast<std::uint8_t>(parts[0]);
  v.minor = static_cast<std::uint8_t>(parts[1]);
  v.patch = static_cast<std::uint8_t>(parts[2]);
  const std::string_view rest = text.substr(i);
  if (rest == "unknown") {
    v.valid = true;
    return v;
  }
  if (rest.empty() || rest[0] != 'g') {
    return VersionFields{};
  }
  std::size_t j = 1U;
  std::size_t digits = 0U;
  for (; j < rest.size(); ++j) {
    const char c = rest[j];
    const int d = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
    if (d < 0) {
      break;
    }
    if (digits < 7U) {
      v.commit = (v.commit << 4U) | static_cast<std::uint32_t>(d);
    }
    ++digits;
  }
  const std::string_view suffix = rest.substr(j);
  if (digits < 7U || !(suffix.empty() || suffix == ".dirty")) {
    return VersionFields{};
  }
  v.dirty = !suffix.empty();
  v.commit_known = true;
  v.valid = true;
  return v;
}

/// "0.1.0+g0123456", "0.1.0+g0123456.dirty" or "0.1.0+unknown" into `out` (NUL-terminated,
/// truncated to its size; no printf in the firmware core). O(out.size()).
constexpr void format_version(const VersionFields& v, std::span<char> out) noexcept {
  if (out.empty()) {
    return;
  }
  std::size_t n = 0U;
  auto put = [&](char c) noexcept {
    if (n + 1U < out.size()) {
      out[n++] = c;
    }
  };
  auto put_text = [&](std::string_view t) noexcept {
    for (const char c : t) {
      put(c);
    }
  };
  auto put_decimal = [&](unsigned x) noexcept {
    std::array<char, 3> d{};  // at most 255
    std::size_t k = 0U;
    do {
      d[k++] = static_cast<char>('0' + x % 10U);
      x /= 10U;
    } while (x != 0U && k < d.size());
    while (k > 0U) {
      put(d[--k]);
    }
  };
  put_decimal(v.major);
  put('.');
  put_decimal(v.minor);
  put('.');
  put_decimal(v.patch);
  if (v.commit_known) {
    put_text("+g");
    for (int shift = 24; shift >= 0; shift -= 4) {
      put("0123456789abcdef"[(v.commit >> static_cast<unsigned>(shift)) & 0xFU]);
    }
    if (v.dirty) {
      put_text(".dirty");
    }
  } else {
    put_text("+unknown");
  }
  out[n] = '\0';
}

}  // namespace dp
