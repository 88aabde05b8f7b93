#include "firmware/vessel/default_vessel.hpp"

#include <cstdio>

#include "firmware/vessel/vessel_package.hpp"

namespace dp::vessel {

const char* default_vessel_dir() noexcept {
  return DP_DEFAULT_VESSEL_DIR;  // dp_path_definitions (firmware/vessel/CMakeLists.txt)
}

Status node_config_from_package(const char* dir, app::DpNodeConfig& out,
                                PackageError& error) noexcept {
  app::DpNodeConfig c;
  if (app::default_node_settings(c) != Status::kOk) {
    return Status::kInvalidArgument;
  }
  VesselIdentity id;
  const Status s = load_vessel_package(dir, c, id, error);
  if (s != Status::kOk) {
    return s;
  }
  out = c;
  return Status::kOk;
}

Status default_vessel_node_config(app::DpNodeConfig& out) noexcept {
  PackageError error{};
  const Status s = node_config_from_package(DP_DEFAULT_VESSEL_DIR, out, error);
  if (s != Status::kOk) {
    (void)std::fprintf(stderr, "default vessel: %s\n", error.data());
  }
  return s;
}

Status default_vessel_estimator_config(estimation::EstimatorConfig& out) noexcept {
  app::DpNodeConfig c;
  const Status s = default_vessel_node_config(c);
  if (s == Status::kOk) {
    out = c.estimator;
  }
  return s;
}

Status default_vessel_allocator_config(allocation::AllocatorConfig& out) noexcept {
  app::DpNodeConfig c;
  const Status s = default_vessel_node_config(c);
  if (s == Status::kOk) {
    out = c.allocator;
  }
  return s;
}

}  // namespace dp::vessel
