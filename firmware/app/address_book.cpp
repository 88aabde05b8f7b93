#include "firmware/app/address_book.hpp"

namespace dp::app {

namespace {

std::uint32_t bit(std::size_t device, std::size_t unit) noexcept {
  return std::uint32_t{1U} << sensor_unit_bit(device, unit);
}

}  // namespace

NameProblem check_sensor_names(const SensorSources& sources, const SensorNames& names) noexcept {
  using Kind = NameProblem::Kind;
  for (std::size_t d = 0U; d < kMaxSensorDevices; ++d) {
    for (std::size_t u = 0U; u < kMaxSensorUnits; ++u) {
      const protocol::IsoName n = names[d][u];
      const std::uint8_t a = sources[d][u];
      if (n != 0U && a == kNoSource) {
        return NameProblem{Kind::kNameWithoutAddress, d, u, d, u};
      }
      for (std::size_t e = d; e < kMaxSensorDevices; ++e) {
        for (std::size_t v = e == d ? u + 1U : 0U; v < kMaxSensorUnits; ++v) {
          const protocol::IsoName m = names[e][v];
          const std::uint8_t b = sources[e][v];
          if (n != 0U && n == m && d == e) {
            return NameProblem{Kind::kNameTwiceInDevice, d, u, e, v};
          }
          if (n != 0U && n == m && a != b) {
            return NameProblem{Kind::kOneNameTwoAddresses, d, u, e, v};
          }
          if (n != 0U && m != 0U && n != m && a == b) {
            return NameProblem{Kind::kTwoNamesOneAddress, d, u, e, v};
          }
        }
      }
    }
  }
  return NameProblem{};
}

Status AddressBook::init(const SensorSources& sources, const SensorNames& names) noexcept {
  if (check_sensor_names(sources, names).kind != NameProblem::Kind::kNone) {
    return Status::kInvalidArgument;
  }
  sources_ = sources;
  names_ = names;
  conflicts_ = 0U;
  conflict_events_ = 0U;
  last_move_ = AddressMove{};
  return Status::kOk;
}

void AddressBook::on_claim(const protocol::AddressClaim& c) noexcept {
  counters_.claims.increment();
  const bool no_address = c.source >= protocol::kNullAddress;  // 254 "cannot claim"; 255 invalid
  bool bound = false;
  bool changed = false;
  std::uint8_t from = kNoSource;
  for (std::size_t d = 0U; d < kMaxSensorDevices; ++d) {
    for (std::size_t u = 0U; u < kMaxSensorUnits; ++u) {
      if (names_[d][u] == 0U || names_[d][u] != c.name) {
        continue;
      }
      bound = true;
      // No address, or the address of a unit of this device bound by its address only (its
      // frames and this device's could not be told apart): the unit has none, in conflict.
      if (no_address || held_by_address(d, c.source)) {
        if (!no_address) {
          counters_.ambiguous.increment();
        }
        sources_[d][u] = kNoSource;
        conflicts_ |= bit(d, u);
        conflict_events_ |= bit(d, u);
        continue;
      }
      if (sources_[d][u] != c.source) {
        changed = true;
        from = sources_[d][u];
      }
      sources_[d][u] = c.source;
      conflicts_ &= ~bit(d, u);
    }
  }
  if (no_address) {
    (bound ? counters_.cannot_claim : counters_.other_devices).increment();
    return;
  }
  // Whoever held this address before loses it, unless bound by its address only.
  bool taken = false;
  for (std::size_t d = 0U; d < kMaxSensorDevices; ++d) {
    for (std::size_t u = 0U; u < kMaxSensorUnits; ++u) {
      if (sources_[d][u] != c.source || names_[d][u] == 0U || names_[d][u] == c.name) {
        continue;
      }
      sources_[d][u] = kNoSource;
      taken = true;
      if (!bound) {
        conflicts_ |= bit(d, u);  // a device the package does not know took a sensor's address
        conflict_events_ |= bit(d, u);
      }
    }
  }
  if (!bound) {
    (taken ? counters_.taken_over : counters_.other_devices).increment();
    return;
  }
  if (taken) {
    counters_.displaced.increment();  // two bound devices: the other one lost, it re-claims
  }
  if (changed) {
    counters_.moves.increment();
    last_move_ = AddressMove{last_move_.sequence + 1U, c.name, from, c.source};
  }
}

bool AddressBook::held_by_address(std::size_t device, std::uint8_t source) const noexcept {
  for (std::size_t u = 0U; u < kMaxSensorUnits; ++u) {
    if (names_[device][u] == 0U && sources_[device][u] == source) {
      return true;
    }
  }
  return false;
}

int AddressBook::unit_of(std::size_t device, std::size_t units,
                         std::uint8_t source) const noexcept {
  if (device >= kMaxSensorDevices || source == kNoSource) {
    return -1;
  }
  for (std::size_t u = 0U; u < units && u < kMaxSensorUnits; ++u) {
    if (sources_[device][u] == source) {
      return static_cast<int>(u);
    }
  }
  return -1;
}

}  // namespace dp::app
