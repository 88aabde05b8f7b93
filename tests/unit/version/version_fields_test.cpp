// The version as numbers for DpVersion (issue 15): every text DpVersionWrite.cmake can write
// parses, this build's own included, and formats back to the short form dpctl prints.
#include "firmware/version/version_fields.hpp"

#include <gtest/gtest.h>

#include <array>
#include <string>

#include "firmware/version/version.hpp"

namespace dp {
namespace {

std::string formatted(const VersionFields& v) {
  std::array<char, 48> text{};
  format_version(v, text);
  return text.data();
}

TEST(VersionFields, ParsesCommitDirtyAndUnknown) {
  constexpr VersionFields v = parse_version("0.1.0+g0123456789ab");
  static_assert(v.valid && v.commit_known && !v.dirty);
  static_assert(v.major == 0U && v.minor == 1U && v.patch == 0U);
  static_assert(v.commit == 0x0123456U);  // the first 7 hex digits
  EXPECT_EQ(formatted(v), "0.1.0+g0123456");
  const VersionFields d = parse_version("12.3.255+gfedcba9.dirty");
  EXPECT_TRUE(d.valid);
  EXPECT_TRUE(d.dirty);
  EXPECT_EQ(d.commit, 0xfedcba9U);
  EXPECT_EQ(formatted(d), "12.3.255+gfedcba9.dirty");
  const VersionFields u = parse_version("1.2.3+unknown");
  EXPECT_TRUE(u.valid);
  EXPECT_FALSE(u.commit_known);
  EXPECT_EQ(formatted(u), "1.2.3+unknown");
}

TEST(VersionFields, RefusesWhatTheFrameCannotCarry) {
  for (const char* bad :
       {"", "0.1", "0.1.0", "0.1.0+", "0.1.0+g012345", "0.1.0+g0123456.wip", "64.0.0+unknown",
        "0.64.0+unknown", "0.0.256+unknown", "a.1.0+unknown", "0.1.0-g0123456", "0.1.0+G0123456"}) {
    EXPECT_FALSE(parse_version(bad).valid) << bad;
  }
}

TEST(VersionFields, ThisBuildsVersionFitsTheFrame) {
  const std::string text = build_version();
  const VersionFields v = parse_version(text);
  ASSERT_TRUE(v.valid) << text;
  // What dpctl prints is a prefix of what dpfw --version prints (up to the commit's 7 digits).
  const std::string shown = formatted(v);
  if (v.commit_known) {
    const std::size_t g = text.find("+g");
    EXPECT_EQ(shown.substr(0, g + 9U), text.substr(0, g + 9U));
    EXPECT_EQ(v.dirty, text.ends_with(".dirty"));
  } else {
    EXPECT_EQ(shown, text);
  }
}

}  // namespace
}  // namespace dp
