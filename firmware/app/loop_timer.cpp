#include "firmware/app/loop_timer.hpp"

namespace dp::app {

Status LoopTimer::init(TimeNs period_ns, TimeNs start_ns) noexcept {
  if (period_ns <= 0) {
    return Status::kInvalidArgument;
  }
  period_ns_ = period_ns;
  origin_ns_ = start_ns;
  next_ns_ = start_ns;
  wake_ns_ = -1;
  last_wake_ns_ = -1;
  return Status::kOk;
}

void LoopTimer::on_wake(TimeNs now_ns) noexcept {
  lateness_.add(now_ns - next_ns_);
  if (last_wake_ns_ >= 0) {
    interval_.add(now_ns - last_wake_ns_);
  }
  last_wake_ns_ = now_ns;
  wake_ns_ = now_ns;
}

void LoopTimer::on_cycle_end(TimeNs now_ns) noexcept {
  ++cycles_;
  if (wake_ns_ >= 0) {
    cycle_time_.add(now_ns - wake_ns_);
  }
  const TimeNs planned = next_ns_ + period_ns_;
  if (now_ns < planned) {
    next_ns_ = planned;
    return;
  }
  // Overrun: the cycle ran into (or past) the next slot. Re-phase onto the original grid.
  overruns_.increment();
  const TimeNs slots_since_origin = (now_ns - origin_ns_) / period_ns_ + 1;
  const TimeNs next = origin_ns_ + slots_since_origin * period_ns_;
  slips_.add(static_cast<std::uint32_t>((next - planned) / period_ns_));
  next_ns_ = next;
}

}  // namespace dp::app
