// dpfw's persisted state for a supervised restart (issue 13): whether DP was engaged and the
// setpoint it held, stamped with CLOCK_MONOTONIC and the kernel's boot id (a monotonic stamp
// means nothing after a reboot). dpfw writes it from a low-priority thread, never from the
// control cycle (dpfw_main.cpp: the cycle publishes into atomics, the thread writes every
// 0.5 s); a restarted dpfw reads it once at start and resumes DP when the state is younger than
// resume_window_s (DpNode::request_resume).
//
// File format (text, one "key value" per line, written to PATH.tmp then renamed over PATH, so
// a crash mid-write leaves the previous state):
//   dpfw-resume-state 2
//   boot_id 6f1c...-...
//   written_mono_ns 123456789
//   engaged 1
//   north_m 12.3456
//   east_m -7.8
//   heading_rad 0.5236
//   latched_thrusters 4        (bit k: thruster k's mismatch latch, kept until the operator's
//   reset)
//   datum_lat_deg 60.000000000 (the datum the setpoint is measured from: it may have followed
//   datum_lon_deg 2.500000000   the ship away from the package's, issue 14)
// Program code: POSIX I/O, no heap, no exceptions.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/math/planar_frames.hpp"
#include "hal/base/status.hpp"
#include "hal/base/time.hpp"

namespace dp::programs {

using BootId = std::array<char, 40>;  ///< "xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx" + NUL

struct ResumeState {
  bool engaged{false};
  dp::Vector3 setpoint{dp::Vector3::Zero()};  ///< north_m, east_m (datum NED), heading_rad
  TimeNs written_mono_ns{0};                  ///< CLOCK_MONOTONIC at the write
  std::uint32_t latched_thrusters{0U};        ///< DpNode::thruster_latches()
  double datum_lat_deg{0.0};                  ///< the setpoint's datum (DpNode::telemetry())
  double datum_lon_deg{0.0};
  BootId boot_id{};
};

using StateText = std::array<char, 160>;  ///< a refusal's reason

/// This boot's id (/proc/sys/kernel/random/boot_id). kIoError if it cannot be read. O(1).
[[nodiscard]] Status read_boot_id(BootId& out) noexcept;

/// Writes `s` to path + ".tmp" and renames it over `path`. kIoError on any failed call. O(1).
[[nodiscard]] Status write_resume_state(const char* path, const ResumeState& s) noexcept;

/// Reads a state file: kIoError if it cannot be opened (`why` says so), kInvalidArgument if a
/// line is missing or malformed (`why` names it). O(file length), the file at most 1 KiB.
[[nodiscard]] Status read_resume_state(const char* path, ResumeState& out, StateText& why) noexcept;

/// Whether a read state resumes DP now: engaged, same boot, written at most window_ns ago on
/// the clock dpfw runs on (time_scale x CLOCK_MONOTONIC seconds; window 0: never). `why` says
/// why not. O(1).
[[nodiscard]] bool should_resume(const ResumeState& s, const BootId& boot, TimeNs mono_now_ns,
                                 double time_scale, TimeNs window_ns, StateText& why) noexcept;

}  // namespace dp::programs
