#include "hal/rt/realtime_setup.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>

namespace dp::hal {

Status apply_realtime(const RealtimeRequest& request, RealtimeReport& report) noexcept {
  report = RealtimeReport{};
  if (request.fifo_scheduling && (request.fifo_priority < 1 || request.fifo_priority > 99)) {
    return Status::kInvalidArgument;
  }
  bool degraded = false;
  if (request.lock_memory) {
    if (::mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      report.memory_locked = true;
    } else {
      report.memory_errno = errno;
      degraded = true;
    }
  }
  if (request.fifo_scheduling) {
    sched_param param{};
    param.sched_priority = request.fifo_priority;
    if (::sched_setscheduler(0, SCHED_FIFO, &param) == 0) {
      report.fifo_active = true;
    } else {
      report.sched_errno = errno;
      degraded = true;
    }
  }
  return degraded ? Status::kWouldBlock : Status::kOk;
}

}  // namespace dp::hal
