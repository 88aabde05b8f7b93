// The vessel package: one folder per ship holding everything that is specific to her (control
// model, tuning, thruster layout and limits, allocation settings, estimation and sensor
// installation, feed-forward data), read by dpfw at start (--vessel DIR) and by the host tools.
// Nothing vessel-specific is compiled into dpfw or the firmware libraries. Schema, checks and
// how to make a package for a new vessel: firmware/vessel/README.md.
//
// Start-up only: this library uses the heap (nlohmann-json, std::string) and is never called
// from the cycle; the node it fills allocates nothing after init (tests/unit/app, zero-allocation
// test).
#pragma once

#include <array>
#include <cstddef>

#include "firmware/app/dp_node.hpp"
#include "hal/base/status.hpp"

namespace dp::vessel {

/// "vessel package 'DIR': FILE: field 'PATH': REASON" (truncated to fit).
using PackageError = std::array<char, 512>;

/// The format string of package.json this loader reads.
inline constexpr const char* kPackageFormat = "dp vessel package 1";

/// The files of a package (fixed names, all required).
inline constexpr std::array<const char*, 9> kPackageFiles{
    "package.json",    "control_model.json", "controller.json", "pid.json",        "thrusters.json",
    "allocation.json", "estimation.json",    "sensors.json",    "feedforward.json"};

struct VesselIdentity {
  std::array<char, 64> name{};  ///< package.json "name" (NUL-terminated)
  double length_overall_m{0.0};
  double beam_m{0.0};
  std::size_t thruster_count{0U};
  /// thrusters.json failure_group names (NUL-terminated): entry g - 1 names the group that
  /// ThrusterConfig::failure_group g refers to; group_count of them.
  std::array<std::array<char, 48>, dp::kMaxThrusters> failure_group_names{};
  std::size_t failure_group_count{0U};
};

/// Reads and checks every file of the package in `dir` and writes the vessel-specific parts of
/// `node` (model_mass/damping, controller_kind, nmpc, pid, limits, demand filter, estimator,
/// allocator, decoder sources and thruster count); the rest of `node` (rates, timeouts, alarm
/// settings: app::default_node_settings or a site file) is kept. The result is validated as
/// DpNode::init would (app::validate_node_config). On any error `node` is unchanged, `error`
/// names the file, the field and the reason: kIoError for a missing or unreadable file,
/// kInvalidArgument for the rest. O(size of the files).
[[nodiscard]] Status load_vessel_package(const char* dir, app::DpNodeConfig& node,
                                         VesselIdentity& identity, PackageError& error) noexcept;

/// Upper bound of the generalized force the layout can produce on each axis alone (surge N,
/// sway N, yaw N m), every thruster at its largest thrust in its best direction (azimuths
/// any direction, fixed units along their axis), ignoring what the other axes need: a limit above
/// it can never be met. The loader's check is stricter (the allocator's steady-state solve of
/// each limit alone); this bound is what --check-vessel prints beside it. O(thrusters).
[[nodiscard]] dp::Vector3 layout_force_bound(const allocation::AllocatorConfig& a) noexcept;

}  // namespace dp::vessel
