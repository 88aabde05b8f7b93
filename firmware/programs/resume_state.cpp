#include "firmware/programs/resume_state.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace dp::programs {
namespace {

constexpr const char* kMagic = "dpfw-resume-state 2";  // 2: the datum (issue 14)

template <std::size_t N>
void say(std::array<char, N>& out, const char* text) noexcept {
  (void)std::snprintf(out.data(), out.size(), "%s", text);
}

// The value after "key " on its own line in text, or nullptr.
const char* value_of(const char* text, const char* key) noexcept {
  const std::size_t n = std::strlen(key);
  for (const char* p = text; p != nullptr && *p != '\0';) {
    if (std::strncmp(p, key, n) == 0 && p[n] == ' ') {
      return p + n + 1;
    }
    p = std::strchr(p, '\n');
    if (p != nullptr) {
      ++p;
    }
  }
  return nullptr;
}

bool number_of(const char* text, const char* key, double& out) noexcept {
  const char* v = value_of(text, key);
  if (v == nullptr) {
    return false;
  }
  char* end = nullptr;
  out = std::strtod(v, &end);
  return end != v && (*end == '\n' || *end == '\0') && std::isfinite(out);
}

}  // namespace

Status read_boot_id(BootId& out) noexcept {
  out = BootId{};
  const int fd = ::open("/proc/sys/kernel/random/boot_id", O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    return Status::kIoError;
  }
  const ssize_t n = ::read(fd, out.data(), out.size() - 1U);
  (void)::close(fd);
  if (n <= 0) {
    out = BootId{};
    return Status::kIoError;
  }
  out[static_cast<std::size_t>(n)] = '\0';
  if (char* nl = std::strchr(out.data(), '\n'); nl != nullptr) {
    *nl = '\0';
  }
  return Status::kOk;
}

Status write_resume_state(const char* path, const ResumeState& s) noexcept {
  std::array<char, 512> tmp{};
  if (std::snprintf(tmp.data(), tmp.size(), "%s.tmp", path) >= static_cast<int>(tmp.size())) {
    return Status::kInvalidArgument;
  }
  std::array<char, 512> text{};
  const int len = std::snprintf(
      text.data(), text.size(),
      "%s\nboot_id %s\nwritten_mono_ns %lld\nengaged %d\nnorth_m %.4f\neast_m %.4f\n"
      "heading_rad %.6f\nlatched_thrusters %u\ndatum_lat_deg %.9f\ndatum_lon_deg %.9f\n",
      kMagic, s.boot_id.data(), static_cast<long long>(s.written_mono_ns), s.engaged ? 1 : 0,
      s.setpoint.x(), s.setpoint.y(), s.setpoint.z(), static_cast<unsigned>(s.latched_thrusters),
      s.datum_lat_deg, s.datum_lon_deg);
  if (len <= 0 || len >= static_cast<int>(text.size())) {
    return Status::kInvalidArgument;
  }
  const int fd = ::open(tmp.data(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    return Status::kIoError;
  }
  const ssize_t w = ::write(fd, text.data(), static_cast<std::size_t>(len));
  const int closed = ::close(fd);
  if (w != len || closed != 0 || ::rename(tmp.data(), path) != 0) {
    return Status::kIoError;
  }
  return Status::kOk;
}

Status read_resume_state(const char* path, ResumeState& out, StateText& why) noexcept {
  out = ResumeState{};
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    (void)std::snprintf(why.data(), why.size(), "cannot open: %s", std::strerror(errno));
    return Status::kIoError;
  }
  std::array<char, 1024> text{};
  const ssize_t n = ::read(fd, text.data(), text.size() - 1U);
  (void)::close(fd);
  if (n <= 0) {
    say(why, "empty or unreadable");
    return Status::kInvalidArgument;
  }
  text[static_cast<std::size_t>(n)] = '\0';
  if (std::strncmp(text.data(), kMagic, std::strlen(kMagic)) != 0) {
    say(why, "not a dpfw resume state (first line)");
    return Status::kInvalidArgument;
  }
  const char* boot = value_of(text.data(), "boot_id");
  double stamp = 0.0;
  double engaged = 0.0;
  double north = 0.0;
  double east = 0.0;
  double heading = 0.0;
  double latched = 0.0;
  double datum_lat = 0.0;
  double datum_lon = 0.0;
  if (boot == nullptr) {
    say(why, "boot_id missing");
    return Status::kInvalidArgument;
  }
  std::size_t k = 0U;
  while (boot[k] != '\0' && boot[k] != '\n' && k + 1U < out.boot_id.size()) {
    out.boot_id[k] = boot[k];
    ++k;
  }
  if (!number_of(text.data(), "written_mono_ns", stamp) ||
      !number_of(text.data(), "engaged", engaged) || !number_of(text.data(), "north_m", north) ||
      !number_of(text.data(), "east_m", east) || !number_of(text.data(), "heading_rad", heading) ||
      !number_of(text.data(), "latched_thrusters", latched) ||
      !number_of(text.data(), "datum_lat_deg", datum_lat) ||
      !number_of(text.data(), "datum_lon_deg", datum_lon) || (engaged != 0.0 && engaged != 1.0) ||
      latched < 0.0 || latched > 4294967295.0 || latched != std::floor(latched) ||
      !(std::fabs(datum_lat) <= 90.0) || !(std::fabs(datum_lon) <= 180.0)) {
    say(why,
        "a line is missing or malformed (written_mono_ns, engaged, north_m, east_m, "
        "heading_rad, latched_thrusters, datum_lat_deg, datum_lon_deg)");
    return Status::kInvalidArgument;
  }
  out.written_mono_ns = static_cast<TimeNs>(stamp);
  out.engaged = engaged == 1.0;
  out.latched_thrusters = static_cast<std::uint32_t>(latched);
  out.setpoint = dp::Vector3{north, east, heading};
  out.datum_lat_deg = datum_lat;
  out.datum_lon_deg = datum_lon;
  return Status::kOk;
}

bool should_resume(const ResumeState& s, const BootId& boot, TimeNs mono_now_ns, double time_scale,
                   TimeNs window_ns, StateText& why) noexcept {
  if (!s.engaged) {
    say(why, "DP was not engaged");
    return false;
  }
  if (window_ns <= 0) {
    say(why, "resume_window_s is 0");
    return false;
  }
  if (boot[0] == '\0' || std::strcmp(boot.data(), s.boot_id.data()) != 0) {
    say(why, "written before a reboot");
    return false;
  }
  const double age_s = static_cast<double>(mono_now_ns - s.written_mono_ns) * 1e-9 * time_scale;
  if (age_s < 0.0) {
    say(why, "written in the future");
    return false;
  }
  if (age_s * 1e9 > static_cast<double>(window_ns)) {
    (void)std::snprintf(why.data(), why.size(), "%.1f s old, resume_window_s is %.1f", age_s,
                        static_cast<double>(window_ns) * 1e-9);
    return false;
  }
  (void)std::snprintf(why.data(), why.size(), "%.1f s old", age_s);
  return true;
}

}  // namespace dp::programs
