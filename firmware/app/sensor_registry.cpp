#include "firmware/app/sensor_registry.hpp"

#include <cstring>

#include "firmware/math/angles.hpp"

namespace dp::app {

namespace {

// ---- decode functions: fields -> the Inputs slot of one unit ----

bool decode_position(FieldReader& f, std::size_t unit, TimeNs t, Inputs& in) noexcept {
  PositionSample fix{};
  if (!f.read("Latitude", fix.latitude_deg) || !f.read("Longitude", fix.longitude_deg)) {
    return false;
  }
  in.position[unit].set(fix, t);
  return true;
}

bool decode_heading(FieldReader& f, std::size_t unit, TimeNs t, Inputs& in) noexcept {
  HeadingSample h{};
  double ref = 0.0;
  // 2 pi and above are inside the field's raw range but not a heading.
  if (!f.read("Heading", h.heading_rad) || !f.read("Reference", ref) ||
      h.heading_rad >= dp::kTwoPi) {
    return false;
  }
  h.magnetic = ref > 0.5;
  in.heading[unit].set(h, t);
  return true;
}

bool decode_rate_of_turn(FieldReader& f, std::size_t unit, TimeNs t, Inputs& in) noexcept {
  RateOfTurnSample r{};
  if (!f.read("Rate", r.rate_rad_s)) {
    return false;
  }
  in.rate_of_turn[unit].set(r, t);
  return true;
}

bool decode_attitude(FieldReader& f, std::size_t /*unit*/, TimeNs t, Inputs& in) noexcept {
  AttitudeSample a{};
  if (!f.read("Roll", a.roll_rad) || !f.read("Pitch", a.pitch_rad)) {
    return false;
  }
  a.yaw_rad = f.optional("Yaw", 0.0);  // the firmware takes heading from the gyros
  in.attitude.set(a, t);
  return true;
}

bool decode_wind(FieldReader& f, std::size_t /*unit*/, TimeNs t, Inputs& in) noexcept {
  WindSample w{};
  double ref = 0.0;
  if (!f.read("WindSpeed", w.speed_m_s) || !f.read("WindAngle", w.angle_rad) ||
      !f.read("Reference", ref)) {
    return false;
  }
  w.reference = static_cast<WindReference>(static_cast<std::uint8_t>(ref));
  in.wind.set(w, t);
  return true;
}

// ---- the built-in table ----

constexpr std::array kDevices{
    SensorDevice{"gnss_sources", kMaxPositionRefs, "gnss_names", "gnss"},
    SensorDevice{"gyro_sources", kMaxHeadingSensors, "gyro_names", "gyro"},
    SensorDevice{"mru_source", 1U, "mru_name", "mru"},     // Inputs holds one attitude
    SensorDevice{"wind_source", 1U, "wind_name", "wind"},  // Inputs holds one wind sample
};

constexpr std::array kMessages{
    SensorMessage{protocol::kPgnPositionRapid, kGnssDevice, decode_position},
    SensorMessage{protocol::kPgnVesselHeading, kGyroDevice, decode_heading},
    SensorMessage{protocol::kPgnRateOfTurn, kGyroDevice, decode_rate_of_turn},
    SensorMessage{protocol::kPgnAttitude, kMruDevice, decode_attitude},
    SensorMessage{protocol::kPgnWindData, kWindDevice, decode_wind},
};

static_assert(kDevices.size() <= kMaxSensorDevices && kMessages.size() <= kMaxSensorMessages);
static_assert(kDevices.size() == kWindDevice + 1U, "the device indices name the rows above");

constexpr SensorRegistry kBuiltin{kDevices, kMessages};

}  // namespace

const SensorRegistry& builtin_sensor_registry() noexcept {
  return kBuiltin;
}

const protocol::MessageSpec* sensor_layout(const SensorMessage& message) noexcept {
  if (message.layout != nullptr) {
    return message.layout;
  }
  return protocol::match_frame(protocol::make_nmea2000_id(0U, message.pgn, 0U), true);
}

Status validate_sensor_registry(const SensorRegistry& r) noexcept {
  if (r.devices.empty() || r.devices.size() > kMaxSensorDevices ||
      r.messages.size() > kMaxSensorMessages) {
    return Status::kInvalidArgument;
  }
  for (std::size_t i = 0U; i < r.devices.size(); ++i) {
    const SensorDevice& d = r.devices[i];
    if (d.config_key == nullptr || d.config_key[0] == '\0' || d.units == 0U ||
        d.units > kMaxSensorUnits) {
      return Status::kInvalidArgument;
    }
    // Every config key and NAMEs key names one field of one device.
    auto same = [](const char* a, const char* b) noexcept {
      return a != nullptr && b != nullptr && std::strcmp(a, b) == 0;
    };
    if (same(d.config_key, d.names_key)) {
      return Status::kInvalidArgument;
    }
    for (std::size_t j = i + 1U; j < r.devices.size(); ++j) {
      const SensorDevice& o = r.devices[j];
      if (same(d.config_key, o.config_key) || same(d.names_key, o.names_key) ||
          same(d.config_key, o.names_key) || same(d.names_key, o.config_key)) {
        return Status::kInvalidArgument;
      }
    }
  }
  for (std::size_t i = 0U; i < r.messages.size(); ++i) {
    const SensorMessage& m = r.messages[i];
    const protocol::MessageSpec* layout = sensor_layout(m);
    if (m.device >= r.devices.size() || m.decode == nullptr || layout == nullptr ||
        !layout->extended || layout->bus != protocol::Bus::kSensor ||
        protocol::parse_nmea2000_id(layout->id).pgn != m.pgn) {
      return Status::kInvalidArgument;
    }
    for (std::size_t j = i + 1U; j < r.messages.size(); ++j) {
      if (r.messages[j].pgn == m.pgn) {
        return Status::kInvalidArgument;
      }
    }
  }
  return Status::kOk;
}

SensorFilter sensor_filter(std::uint32_t pgn) noexcept {
  // Identifier bits 8-25 are data page, PF and PS; PDU1 (PF < 240) puts the destination in PS.
  const std::uint32_t pf = (pgn >> 8U) & 0xFFU;
  const std::uint32_t mask = pf < 240U ? 0x03FF0000U : 0x03FFFF00U;
  return SensorFilter{(pgn << 8U) & mask, mask};
}

}  // namespace dp::app
