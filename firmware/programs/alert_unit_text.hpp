// The unit of an alert as an operator reads it: "thruster 3", "gyro 2", and for
// frame_auth_rejected the frame it names ("OperatorCommand 0x100"), for sensor_address_conflict
// the sensor ("gnss 1", "wind"). Used by dpfw's log and by
// dpctl, so both say the same. No heap. O(messages) for a frame name, else O(1).
#pragma once

#include <cstddef>
#include <cstdio>
#include <cstring>

#include "firmware/app/alarms.hpp"
#include "firmware/app/alert_manager.hpp"
#include "firmware/app/sensor_registry.hpp"
#include "firmware/protocol/message_spec.hpp"

namespace dp::programs {

using app::Alarm;
using app::alarm_unit_kind;
using app::kNoAlertUnit;

/// A sensor unit of the built-in registry as an operator reads it: "gnss 2", "mru" (a device of
/// one unit has no number); "sensor N" beyond the registry. O(1).
inline bool format_sensor_unit(std::size_t device, std::size_t unit, char* out,
                               std::size_t cap) noexcept {
  const app::SensorRegistry& r = app::builtin_sensor_registry();
  if (device >= r.devices.size() || r.devices[device].unit_name == nullptr) {
    (void)std::snprintf(out, cap, "sensor %zu", app::sensor_unit_bit(device, unit) + 1U);
    return true;
  }
  const app::SensorDevice& d = r.devices[device];
  if (d.units == 1U) {
    (void)std::snprintf(out, cap, "%s", d.unit_name);
  } else {
    (void)std::snprintf(out, cap, "%s %zu", d.unit_name, unit + 1U);
  }
  return true;
}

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
    if (id == protocol::kIdDpRedundancyBase) {
      (void)std::snprintf(out, cap, "DpRedundancyA/B 0x%03X-0x%03X, DpDatum 0x%03X",
                          static_cast<unsigned>(id), static_cast<unsigned>(id + 1U),
                          static_cast<unsigned>(protocol::kIdDpDatum));
      return true;
    }
    const protocol::MessageSpec* m = protocol::match_frame(id, false);
    (void)std::snprintf(out, cap, "%s 0x%03X", m != nullptr ? m->name : "frame",
                        static_cast<unsigned>(id));
    return true;
  }
  if (std::strcmp(kind, "controller") == 0) {
    (void)std::snprintf(out, cap, "controller %c", unit == 0U ? 'A' : 'B');
    return true;
  }
  if (a == Alarm::kBusBabbler) {
    (void)std::snprintf(out, cap, "%s", unit == 0U ? "sensor bus" : "control bus");
    return true;
  }
  if (a == Alarm::kSensorAddressConflict) {
    return format_sensor_unit(unit / app::kMaxSensorUnits, unit % app::kMaxSensorUnits, out, cap);
  }
  (void)std::snprintf(out, cap, "%s %u", kind, static_cast<unsigned>(unit) + 1U);
  return true;
}

}  // namespace dp::programs
