// Default allocator config for the paper's 76.2 m vessel, built from the data files
// firmware/config/thrusters_paper_vessel.json and firmware/config/allocation_paper_vessel.json
// (turned into constexpr headers at configure time by DpJsonHeader.cmake; every value's source
// is in the data file).
#pragma once

#include "firmware/allocation/thruster_config.hpp"
#include "hal/base/status.hpp"

namespace dp::allocation {

/// Fills `out` from the data files. kInvalidArgument if a thruster type is unknown or the file
/// lists more than kMaxThrusters thrusters (nothing written then). Does not validate limits:
/// ThrustAllocator::init() does. O(n).
[[nodiscard]] Status paper_vessel_config(AllocatorConfig& out) noexcept;

}  // namespace dp::allocation
