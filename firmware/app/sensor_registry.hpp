// The sensor registry: one table from which the decoder, the kernel filters and the dpfw config
// reader work (issue 19). A sensor kind is one device row (its config key and how many units
// of it the node takes) plus one message row per PGN it sends (PGN, the device whose source
// addresses are accepted, the decode function that fills its Inputs slot). Adding a sensor
// kind = its DBC message, its Inputs slot and one row here; tests/unit/app/sensor_registry_test
// adds a PGN through a table of its own and shows that nothing else needs to change.
//
// The plant's publishers (sim_host/can_node/plant_node.cpp) are keyed by the same PGNs; the
// plant node test fails if a registered PGN has no publisher.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "firmware/app/field_reader.hpp"
#include "firmware/app/inputs.hpp"
#include "firmware/protocol/message_spec.hpp"
#include "hal/base/status.hpp"
#include "hal/base/time.hpp"

namespace dp::app {

inline constexpr std::uint8_t kNoSource = 0xFFU;    ///< NMEA 2000 null/global address: slot unused
inline constexpr std::size_t kMaxSensorUnits = 3U;  ///< units (source addresses) per device
inline constexpr std::size_t kMaxSensorDevices = 8U;   ///< device kinds in one registry
inline constexpr std::size_t kMaxSensorMessages = 8U;  ///< PGNs in one registry
static_assert(kMaxSensorUnits >= kMaxPositionRefs && kMaxSensorUnits >= kMaxHeadingSensors);

/// Units in one mask: bit device * kMaxSensorUnits + unit (the alert's unit number).
inline constexpr std::size_t kMaxSensorUnitBits = kMaxSensorDevices * kMaxSensorUnits;
static_assert(kMaxSensorUnitBits <= 32U);
[[nodiscard]] constexpr std::size_t sensor_unit_bit(std::size_t device, std::size_t unit) noexcept {
  return device * kMaxSensorUnits + unit;
}

/// Source address per unit of one device kind; kNoSource: unit not fitted.
using SourceAddresses = std::array<std::uint8_t, kMaxSensorUnits>;

/// The first fitted address that two units of one device share (one address is one unit of a
/// device; the same address in two devices is allowed: a GNSS compass sends position and
/// heading, different PGNs). kNoSource if none; `first`, `second` the units. The one check of
/// the decoder, dpfw's config reader and the vessel package loader. O(units^2).
[[nodiscard]] constexpr std::uint8_t first_duplicate_source(const SourceAddresses& ids,
                                                            std::size_t& first,
                                                            std::size_t& second) noexcept {
  for (std::size_t i = 0U; i < ids.size(); ++i) {
    for (std::size_t j = i + 1U; j < ids.size(); ++j) {
      if (ids[i] != kNoSource && ids[i] == ids[j]) {
        first = i;
        second = j;
        return ids[i];
      }
    }
  }
  return kNoSource;
}

/// Fills the Inputs slot of `unit` from one frame; false: the sample is unusable (the reader
/// has counted why). Runs in the cycle: no allocation, bounded time.
using SensorDecodeFn = bool (*)(FieldReader& fields, std::size_t unit, TimeNs received_ns,
                                Inputs& inputs) noexcept;

struct SensorDevice {
  const char* config_key{nullptr};  ///< dpfw config field with the source address(es), unique
  std::size_t units{0U};            ///< 1: the field is one address; 2..kMaxSensorUnits: a list
  /// Vessel package field with the units' NAMEs (address_book.hpp); nullptr: none.
  const char* names_key{nullptr};
  /// What an operator calls one unit ("gnss" -> "gnss 2"); nullptr: "sensor".
  const char* unit_name{nullptr};
};

struct SensorMessage {
  std::uint32_t pgn{0U};
  std::size_t device{0U};  ///< index into SensorRegistry::devices: whose sources are accepted
  SensorDecodeFn decode{nullptr};
  /// Signal layout; nullptr: the message table's (DBC) entry for `pgn`.
  const protocol::MessageSpec* layout{nullptr};
};

struct SensorRegistry {
  std::span<const SensorDevice> devices;
  std::span<const SensorMessage> messages;
};

// Device rows of the built-in registry, by index.
inline constexpr std::size_t kGnssDevice = 0U;  ///< position references, PGN 129025
inline constexpr std::size_t kGyroDevice = 1U;  ///< gyros, PGN 127250 and 127251
inline constexpr std::size_t kMruDevice = 2U;   ///< motion reference unit, PGN 127257
inline constexpr std::size_t kWindDevice = 3U;  ///< anemometer, PGN 130306

/// The sensors this firmware uses (GNSS, gyros with rate of turn, MRU, anemometer). O(1).
[[nodiscard]] const SensorRegistry& builtin_sensor_registry() noexcept;

/// A registry the decoder can work from: sizes within the capacities above, device indices and
/// decode functions valid, unique PGNs and config and NAMEs keys, every layout found (extended,
/// sensor bus). kInvalidArgument otherwise. O(messages^2 + devices^2).
[[nodiscard]] Status validate_sensor_registry(const SensorRegistry& registry) noexcept;

/// The message's layout: its own, or the message table's entry for its PGN; nullptr if none.
/// O(messages in the table).
[[nodiscard]] const protocol::MessageSpec* sensor_layout(const SensorMessage& message) noexcept;

/// Kernel acceptance filter of one PGN (29-bit identifier, any priority and source): the
/// identifier bits that must match under `mask`. PDU1 PGNs (PF < 240) ignore the destination.
struct SensorFilter {
  std::uint32_t id{0U};
  std::uint32_t mask{0U};
};
[[nodiscard]] SensorFilter sensor_filter(std::uint32_t pgn) noexcept;

}  // namespace dp::app
