// dpfw start-up configuration: a site JSON file (dpfw --config) read and validated once at start,
// on top of the compiled-in settings (app::default_node_settings, firmware/config/
// dpfw_defaults.json) and the vessel package (firmware/vessel/), which must be loaded first: the
// result is validated as a whole. Start-up only:
// this library uses the heap (nlohmann-json) and is never called from the cycle.
//
// Every field is {"value": ..., "source": "..."} (a bare value is accepted too); unknown fields
// are refused, so a typo cannot silently fall back to a default. On any error the message names
// the field and says what was expected.
#pragma once

#include <array>
#include <cstddef>

#include "firmware/app/dp_node.hpp"
#include "hal/base/status.hpp"

namespace dp::programs {

struct DpfwConfig {
  std::array<char, 16> sensor_interface{'v', 'c', 'a', 'n', '0', '\0'};
  std::array<char, 16> control_interface{'v', 'c', 'a', 'n', '1', '\0'};
  app::DpNodeConfig node{};
};

using ErrorText = std::array<char, 256>;

/// Fills `out` with the compiled-in settings (app::default_node_settings, vcan0/vcan1); no
/// vessel yet (dp::vessel::load_vessel_package fills those parts).
[[nodiscard]] Status default_dpfw_config(DpfwConfig& out) noexcept;

/// Parses JSON text on top of the defaults already in `out` and validates the result
/// (validate_node_config). kInvalidArgument with `error` naming the field. O(text length).
[[nodiscard]] Status parse_dpfw_config(const char* text, std::size_t length, DpfwConfig& out,
                                       ErrorText& error) noexcept;

/// Reads the file and parses it as above; kIoError if it cannot be read.
[[nodiscard]] Status load_dpfw_config_file(const char* path, DpfwConfig& out,
                                           ErrorText& error) noexcept;

/// Sets the control period (node.period_ns, the one source; the modules' copies follow,
/// app::apply_control_period) and revalidates. O(thrusters).
[[nodiscard]] Status set_period(DpfwConfig& cfg, TimeNs period_ns, ErrorText& error) noexcept;

/// Copies an interface name; kInvalidArgument if empty or longer than 15 characters.
[[nodiscard]] Status set_interface(std::array<char, 16>& dst, const char* name) noexcept;

}  // namespace dp::programs
