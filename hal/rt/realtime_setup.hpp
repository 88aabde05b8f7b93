// Real-time process set-up for the DP control loop: lock memory (no page faults in the loop)
// and run under SCHED_FIFO where permitted. Where not permitted (no CAP_SYS_NICE, container,
// RLIMIT_MEMLOCK too small) the process keeps normal scheduling and the report says why, so the
// operator sees a clear warning instead of a silent timing degradation.
#pragma once

#include <cstdint>

#include "hal/base/status.hpp"

namespace dp::hal {

struct RealtimeRequest {
  bool lock_memory{true};
  bool fifo_scheduling{true};
  int fifo_priority{50};  ///< 1..99; 50 leaves room above for IRQ threads.
};

struct RealtimeReport {
  bool memory_locked{false};
  bool fifo_active{false};
  int memory_errno{0};  ///< errno of mlockall, 0 if it succeeded or was not requested
  int sched_errno{0};   ///< errno of sched_setscheduler, 0 if it succeeded or was not requested
};

/// Applies what it can. kOk if everything requested took effect, kWouldBlock ("degraded") if
/// the process runs but without some of it (see report), kInvalidArgument for a bad priority.
/// Initialisation phase only. O(1) plus the kernel's cost of locking the address space.
Status apply_realtime(const RealtimeRequest& request, RealtimeReport& report) noexcept;

}  // namespace dp::hal
