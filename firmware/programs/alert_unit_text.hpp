// The unit of an alert as an operator reads it: "thruster 3", "gyro 2", and for
// frame_auth_rejected the frame it names ("OperatorCommand 0x100"). Used by dpfw's log and by
// dpctl, so both say the same. No heap. O(messages) for a frame name, else O(1).
#pragma once

#include <cstddef>
#include <cstdio>

#include "firmware/app/alarms.hpp"
#include "firmware/app/alert_manager.hpp"
#include "firmware/protocol/message_spec.hpp"

namespace dp::programs {

using app::Alarm;
using app::alarm_unit_kind;
using app::kNoAlertUnit;

/// Writes the unit text into out (capacity cap, NUL-terminated); false (out = "-") for an
/// alarm of no unit or kNoAlertUnit.
inline bool format_alert_unit(Alarm a, std::uint8_t unit, char* out, std::size_t cap) noexcept {
  const char* kind = alarm_unit_kind(a);
  if (cap == 0U) {
    return false;
  }
  if (kind == nullptr || unit == kNoAlertUnit) {
    (void)std::snprintf(out, cap, "-");
    return false;
  }
  if (a == Alarm::kFrameAuthRejected && unit < protocol::kSecuredStreams) {
    const std::uint32_t id = protocol::secured_identifier(unit);
    if (id == protocol::kIdThrusterCommandBase) {
      (void)std::snprintf(out, cap, "ThrusterCommand 0x%03X-0x%03X", static_cast<unsigned>(id),
                          static_cast<unsigned>(id + dp::kMaxThrusters - 1U));
      return true;
    }
    const protocol::MessageSpec* m = protocol::match_frame(id, false);
    (void)std::snprintf(out, cap, "%s 0x%03X", m != nullptr ? m->name : "frame",
                        static_cast<unsigned>(id));
    return true;
  }
  (void)std::snprintf(out, cap, "%s %u", kind, static_cast<unsigned>(unit) + 1U);
  return true;
}

}  // namespace dp::programs
