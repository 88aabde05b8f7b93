// The address book (issue 14): which source address each sensor unit sends from, kept from the
// devices' ISO address claims (PGN 60928). The vessel package binds a unit to its device's
// 64-bit NAME (sensors.json *_names) and gives the address it is expected at; from then on the
// claims decide:
//   - a claim of a bound NAME at another address moves every unit of that NAME there (one
//     physical device, e.g. a GNSS compass, may be a GNSS unit and a gyro unit): the unit
//     keeps its role, no alert; the move is counted and kept for the log (last_move());
//   - a claim of a NAME the package does not bind, at a bound unit's address (a device that took
//     its address), and a claim of a bound NAME from the null address 254 (its device cannot
//     claim one), leave the unit without an address: its frames are refused (the decoder counts
//     them unknown_source) and conflict(unit) holds until a claim of its NAME gives it an
//     address again;
//   - a bound NAME that claims the address of another bound unit takes it (the other device
//     lost the arbitration and will claim elsewhere): the other unit has no address meanwhile,
//     which is no conflict (its device re-claims within 250 ms, ISO 11783-5).
// A unit bound by address only (no NAME) keeps its package address: claims cannot move it; a
// bound NAME that claims such a unit's address within the same device gets no address and a
// conflict (the two units' frames could not be told apart).
// Fixed storage, no heap; counters never decrease.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/app/sensor_registry.hpp"
#include "firmware/protocol/iso_address_claim.hpp"
#include "hal/base/event_counter.hpp"
#include "hal/base/status.hpp"

namespace dp::app {

/// NAME per unit per device row (0: the unit is bound by its address only).
using SensorNames = std::array<std::array<protocol::IsoName, kMaxSensorUnits>, kMaxSensorDevices>;
using SensorSources = std::array<SourceAddresses, kMaxSensorDevices>;

/// What is wrong with a set of NAMEs (the one check of the address book and the vessel package
/// loader): a NAME on a unit with no address; one NAME on two units of one device; one NAME at
/// two addresses (one device has one address); two NAMEs at one address (two devices).
struct NameProblem {
  enum class Kind : std::uint8_t {
    kNone,
    kNameWithoutAddress,
    kNameTwiceInDevice,
    kOneNameTwoAddresses,
    kTwoNamesOneAddress,
  };
  Kind kind{Kind::kNone};
  std::size_t device_a{0U};
  std::size_t unit_a{0U};
  std::size_t device_b{0U};  ///< the other unit, for the kinds of two units
  std::size_t unit_b{0U};
};
/// O((devices x units)^2).
[[nodiscard]] NameProblem check_sensor_names(const SensorSources& sources,
                                             const SensorNames& names) noexcept;

struct AddressBookCounters {
  EventCounter claims;        ///< every address claim taken
  EventCounter moves;         ///< a bound NAME claimed a new address (its units moved)
  EventCounter taken_over;    ///< a bound unit's address claimed by a NAME the package lacks
  EventCounter cannot_claim;  ///< a bound NAME claimed the null address
  EventCounter displaced;     ///< a bound unit's address claimed by another bound NAME
  /// A bound NAME claimed the address of a unit of the same device bound by its address only:
  /// the bound unit gets no address (conflict), the other keeps its package address.
  EventCounter ambiguous;
  EventCounter other_devices;  ///< claims of unbound NAMES at no bound address (other devices)
};

/// The last move of a bound NAME, for the log.
struct AddressMove {
  std::uint32_t sequence{0U};  ///< 1, 2, ...; 0: none yet
  protocol::IsoName name{0U};
  std::uint8_t from{kNoSource};  ///< kNoSource: the unit had no address
  std::uint8_t to{kNoSource};
};

class AddressBook {
 public:
  /// Takes the package's addresses (the expected ones, used until a claim says otherwise) and
  /// NAMEs. kInvalidArgument if check_sensor_names finds a problem. O((devices x units)^2).
  Status init(const SensorSources& sources, const SensorNames& names) noexcept;

  /// One received claim. O(devices x units).
  void on_claim(const protocol::AddressClaim& claim) noexcept;

  /// The unit of `device` sending from `source`; -1 if none. O(units).
  [[nodiscard]] int unit_of(std::size_t device, std::size_t units,
                            std::uint8_t source) const noexcept;
  /// The address a unit sends from now; kNoSource if it has none. O(1).
  [[nodiscard]] std::uint8_t address(std::size_t device, std::size_t unit) const noexcept {
    return device < kMaxSensorDevices && unit < kMaxSensorUnits ? sources_[device][unit]
                                                                : kNoSource;
  }
  /// Units in address conflict (sensor_unit_bit): taken over or cannot claim. O(1).
  [[nodiscard]] std::uint32_t conflicts() const noexcept { return conflicts_; }
  /// Units that went into conflict since the last call, even if they left it again (a device
  /// that takes an address and the sensor's claim elsewhere arrive in one cycle). O(1).
  [[nodiscard]] std::uint32_t take_conflict_events() noexcept {
    const std::uint32_t e = conflict_events_;
    conflict_events_ = 0U;
    return e;
  }
  [[nodiscard]] const AddressMove& last_move() const noexcept { return last_move_; }
  [[nodiscard]] const AddressBookCounters& counters() const noexcept { return counters_; }
  /// The NAME a unit is bound to; 0 if by address only. O(1).
  [[nodiscard]] protocol::IsoName name(std::size_t device, std::size_t unit) const noexcept {
    return device < kMaxSensorDevices && unit < kMaxSensorUnits ? names_[device][unit] : 0U;
  }

 private:
  /// A unit of `device` bound by its address only holds `source`. O(units).
  [[nodiscard]] bool held_by_address(std::size_t device, std::uint8_t source) const noexcept;

  SensorSources sources_{};
  SensorNames names_{};
  std::uint32_t conflicts_{0U};
  std::uint32_t conflict_events_{0U};
  AddressMove last_move_{};
  AddressBookCounters counters_{};
};

}  // namespace dp::app
