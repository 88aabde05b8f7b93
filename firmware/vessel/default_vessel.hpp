// The default vessel package of this source tree (firmware/config/vessels/paper_ship_76m), for
// the unit tests, benchmarks and host tools that run from a build tree. dpfw never links this
// (it loads the package it is given, --vessel DIR); firmware/vessel/CMakeLists.txt checks that.
#pragma once

#include "firmware/allocation/allocator.hpp"
#include "firmware/app/dp_node.hpp"
#include "firmware/estimation/estimator.hpp"
#include "firmware/vessel/vessel_package.hpp"
#include "hal/base/status.hpp"

namespace dp::vessel {

/// Absolute path of the package directory in the source tree this build came from.
[[nodiscard]] const char* default_vessel_dir() noexcept;

/// app::default_node_settings() with the package in `dir` loaded on top; `error` names file,
/// field and reason on failure (kIoError or kInvalidArgument). O(files).
[[nodiscard]] Status node_config_from_package(const char* dir, app::DpNodeConfig& out,
                                              PackageError& error) noexcept;

/// app::default_node_settings() with the default package loaded on top. On failure the
/// package's error goes to stderr and kInvalidArgument (or kIoError) is returned. O(files).
[[nodiscard]] Status default_vessel_node_config(app::DpNodeConfig& out) noexcept;

/// The estimator / allocator part of default_vessel_node_config() (the node's control period
/// applied). O(files).
[[nodiscard]] Status default_vessel_estimator_config(estimation::EstimatorConfig& out) noexcept;
[[nodiscard]] Status default_vessel_allocator_config(allocation::AllocatorConfig& out) noexcept;

}  // namespace dp::vessel
