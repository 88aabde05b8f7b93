// dpfw's resume state (firmware/programs/resume_state.hpp): written and read back, refused when
// malformed, and the resume decision (engaged, same boot, within the window on dpfw's clock).
#include "firmware/programs/resume_state.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

namespace dp::programs {
namespace {

std::string temp_path(const char* name) {
  return (std::filesystem::temp_directory_path() / name).string();
}

TEST(ResumeState, WritesAndReadsBack) {
  BootId boot{};
  ASSERT_EQ(read_boot_id(boot), Status::kOk);
  EXPECT_EQ(std::strlen(boot.data()), 36U);
  ResumeState s{};
  s.engaged = true;
  s.setpoint = dp::Vector3{12.3456, -7.8, 0.523599};
  s.written_mono_ns = 123456789012LL;
  s.latched_thrusters = 0x24U;
  s.datum_lat_deg = -45.12345;
  s.datum_lon_deg = -179.99999;
  s.boot_id = boot;
  const std::string path = temp_path("dp_resume_state_test.state");
  ASSERT_EQ(write_resume_state(path.c_str(), s), Status::kOk);
  ResumeState r{};
  StateText why{};
  ASSERT_EQ(read_resume_state(path.c_str(), r, why), Status::kOk) << why.data();
  EXPECT_TRUE(r.engaged);
  EXPECT_NEAR(r.setpoint.x(), 12.3456, 1e-9);
  EXPECT_NEAR(r.setpoint.y(), -7.8, 1e-9);
  EXPECT_NEAR(r.setpoint.z(), 0.523599, 1e-9);
  EXPECT_EQ(r.written_mono_ns, 123456789012LL);
  EXPECT_EQ(r.latched_thrusters, 0x24U);
  EXPECT_NEAR(r.datum_lat_deg, -45.12345, 1e-9);
  EXPECT_NEAR(r.datum_lon_deg, -179.99999, 1e-9);
  EXPECT_STREQ(r.boot_id.data(), boot.data());
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));  // renamed over the file
  std::filesystem::remove(path);
}

TEST(ResumeState, RefusesMissingAndMalformedFiles) {
  ResumeState r{};
  StateText why{};
  EXPECT_EQ(read_resume_state("/nonexistent/dpfw.state", r, why), Status::kIoError);
  EXPECT_NE(std::string(why.data()).find("cannot open"), std::string::npos);
  const std::string path = temp_path("dp_resume_state_bad.state");
  auto write = [&](const char* text) {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs(text, f);
    std::fclose(f);
  };
  write("something else\n");
  EXPECT_EQ(read_resume_state(path.c_str(), r, why), Status::kInvalidArgument);
  EXPECT_NE(std::string(why.data()).find("first line"), std::string::npos);
  write(
      "dpfw-resume-state 2\nboot_id x\nwritten_mono_ns 5\nengaged 1\nnorth_m 1x\neast_m 0\n"
      "heading_rad 0\nlatched_thrusters 0\n");
  EXPECT_EQ(read_resume_state(path.c_str(), r, why), Status::kInvalidArgument);
  write(
      "dpfw-resume-state 2\nboot_id x\nwritten_mono_ns 5\nengaged 2\nnorth_m 1\neast_m 0\n"
      "heading_rad 0\nlatched_thrusters 0\n");
  EXPECT_EQ(read_resume_state(path.c_str(), r, why), Status::kInvalidArgument);
  write(
      "dpfw-resume-state 2\nboot_id x\nwritten_mono_ns 5\nengaged 1\nnorth_m 1\neast_m 0\n"
      "heading_rad 0\n");  // no latched_thrusters line
  EXPECT_EQ(read_resume_state(path.c_str(), r, why), Status::kInvalidArgument);
  write(
      "dpfw-resume-state 2\nboot_id x\nwritten_mono_ns 5\nengaged 1\nnorth_m 1\neast_m 0\n"
      "heading_rad 0\nlatched_thrusters 1.5\n");
  EXPECT_EQ(read_resume_state(path.c_str(), r, why), Status::kInvalidArgument);
  write(
      "dpfw-resume-state 2\nboot_id x\nwritten_mono_ns 5\nengaged 1\nnorth_m 1\neast_m 0\n"
      "heading_rad 0\nlatched_thrusters 4\n");  // no datum lines (issue 14): which datum?
  EXPECT_EQ(read_resume_state(path.c_str(), r, why), Status::kInvalidArgument);
  EXPECT_NE(std::string(why.data()).find("datum_lat_deg"), std::string::npos);
  write(
      "dpfw-resume-state 2\nboot_id x\nwritten_mono_ns 5\nengaged 1\nnorth_m 1\neast_m 0\n"
      "heading_rad 0\nlatched_thrusters 4\ndatum_lat_deg 95\ndatum_lon_deg 0\n");
  EXPECT_EQ(read_resume_state(path.c_str(), r, why), Status::kInvalidArgument);
  write(
      "dpfw-resume-state 1\nboot_id x\nwritten_mono_ns 5\nengaged 1\nnorth_m 1\neast_m 0\n"
      "heading_rad 0\nlatched_thrusters 4\ndatum_lat_deg -33.86\ndatum_lon_deg 151.21\n");
  EXPECT_EQ(read_resume_state(path.c_str(), r, why), Status::kInvalidArgument);  // format 1
  write(
      "dpfw-resume-state 2\nboot_id x\nwritten_mono_ns 5\nengaged 1\nnorth_m 1\neast_m 0\n"
      "heading_rad 0\nlatched_thrusters 4\ndatum_lat_deg -33.86\ndatum_lon_deg 179.99999\n");
  EXPECT_EQ(read_resume_state(path.c_str(), r, why), Status::kOk) << why.data();
  EXPECT_EQ(r.latched_thrusters, 4U);
  EXPECT_DOUBLE_EQ(r.datum_lat_deg, -33.86);
  EXPECT_DOUBLE_EQ(r.datum_lon_deg, 179.99999);
  std::filesystem::remove(path);
}

TEST(ResumeState, ResumesOnlyWhenEngagedOnThisBootAndWithinTheWindow) {
  BootId boot{};
  std::snprintf(boot.data(), boot.size(), "%s", "11111111-2222-3333-4444-555555555555");
  ResumeState s{};
  s.engaged = true;
  s.boot_id = boot;
  s.written_mono_ns = 100 * kNsPerS;
  StateText why{};
  const TimeNs window = 30 * kNsPerS;
  EXPECT_TRUE(should_resume(s, boot, 120 * kNsPerS, 1.0, window, why)) << why.data();
  EXPECT_FALSE(should_resume(s, boot, 131 * kNsPerS, 1.0, window, why));
  EXPECT_NE(std::string(why.data()).find("31.0 s old"), std::string::npos) << why.data();
  // On a 10x clock (HIL) 2 s of CLOCK_MONOTONIC are 20 s of dpfw's time.
  EXPECT_TRUE(should_resume(s, boot, 102 * kNsPerS, 10.0, window, why));
  EXPECT_FALSE(should_resume(s, boot, 104 * kNsPerS, 10.0, window, why));
  EXPECT_FALSE(should_resume(s, boot, 120 * kNsPerS, 1.0, 0, why));      // window 0: never
  EXPECT_FALSE(should_resume(s, boot, 90 * kNsPerS, 1.0, window, why));  // from the future
  BootId other = boot;
  other[0] = '9';
  EXPECT_FALSE(should_resume(s, other, 120 * kNsPerS, 1.0, window, why));
  EXPECT_NE(std::string(why.data()).find("reboot"), std::string::npos);
  s.engaged = false;
  EXPECT_FALSE(should_resume(s, boot, 120 * kNsPerS, 1.0, window, why));
}

}  // namespace
}  // namespace dp::programs
