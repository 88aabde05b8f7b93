#include "firmware/app/mode_logic.hpp"

namespace dp::app {

void ModeLogic::init(TimeNs no_thruster_grace_ns) noexcept {
  mode_ = DpMode::kStandby;
  no_thruster_grace_ns_ = no_thruster_grace_ns > 0 ? no_thruster_grace_ns : 0;
  no_thruster_since_ns_ = -1;
  just_engaged_ = false;
}

bool ModeLogic::degraded(const Health& h) noexcept {
  return h.dead_reckoning || h.heading_dead_reckoning ||
         h.thrusters_available < h.thrusters_configured || !h.sensor_bus_up || !h.control_bus_up ||
         !h.controller_ok;
}

bool ModeLogic::request(ModeRequest r, const Health& h, TimeNs now_ns) noexcept {
  (void)now_ns;
  switch (r) {
    case ModeRequest::kNoChange:
    case ModeRequest::kResetThrusters:  // not a mode: DpNode resets the thruster monitor
      return true;
    case ModeRequest::kStandby:
      counters_.standby_requests.increment();
      mode_ = DpMode::kStandby;
      just_engaged_ = false;
      return true;
    case ModeRequest::kDynamicPositioning:
      if (mode_ != DpMode::kStandby) {
        return true;
      }
      if (!h.estimate_valid || !h.control_bus_up || h.thrusters_available == 0U) {
        counters_.engage_refused.increment();
        return false;
      }
      counters_.engage_accepted.increment();
      mode_ = degraded(h) ? DpMode::kDpDegraded : DpMode::kDynamicPositioning;
      just_engaged_ = true;
      no_thruster_since_ns_ = -1;
      return true;
  }
  return false;
}

void ModeLogic::update(const Health& h, TimeNs now_ns) noexcept {
  if (mode_ == DpMode::kStandby) {
    no_thruster_since_ns_ = -1;
    return;
  }
  if (!h.estimate_valid) {
    counters_.auto_standby.increment();
    mode_ = DpMode::kStandby;
    return;
  }
  if (h.thrusters_available == 0U && h.control_bus_up) {
    if (no_thruster_since_ns_ < 0) {
      no_thruster_since_ns_ = now_ns;
    }
    if (now_ns - no_thruster_since_ns_ >= no_thruster_grace_ns_) {
      counters_.auto_standby.increment();
      mode_ = DpMode::kStandby;
      no_thruster_since_ns_ = -1;
      return;
    }
  } else {
    no_thruster_since_ns_ = -1;
  }
  const DpMode next = degraded(h) ? DpMode::kDpDegraded : DpMode::kDynamicPositioning;
  if (mode_ == DpMode::kDynamicPositioning && next == DpMode::kDpDegraded) {
    counters_.degraded_entries.increment();
  } else if (mode_ == DpMode::kDpDegraded && next == DpMode::kDynamicPositioning) {
    counters_.recoveries.increment();
  }
  mode_ = next;
}

}  // namespace dp::app
