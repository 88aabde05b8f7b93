#include "sim_host/station/vessel_view.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>

#include "firmware/app/dp_node.hpp"
#include "firmware/vessel/vessel_package.hpp"

namespace dp::station {

VesselView load_vessel_view(const std::string& dir) {
  auto node = std::make_unique<app::DpNodeConfig>();
  if (app::default_node_settings(*node) != Status::kOk) {
    throw std::runtime_error("the firmware's default settings are invalid");
  }
  vessel::VesselIdentity id;
  vessel::PackageError err{};
  if (vessel::load_vessel_package(dir.c_str(), *node, id, err) != Status::kOk) {
    throw std::runtime_error(err.data());
  }
  VesselView v;
  v.name = id.name.data();
  v.package_dir = dir;
  v.length_overall_m = id.length_overall_m;
  v.beam_m = id.beam_m;
  v.thruster_count = node->allocator.thruster_count;
  v.thrusters = node->allocator.thrusters;
  v.decoder = node->decoder;
  return v;
}

BodyForce feedback_force(const VesselView& v, const std::array<bool, kMaxThrusters>& seen,
                         const std::array<app::ThrusterFeedback, kMaxThrusters>& fb) {
  BodyForce f;
  for (std::size_t k = 0; k < v.thruster_count && k < kMaxThrusters; ++k) {
    if (!seen[k] || !std::isfinite(fb[k].thrust_ratio) || !std::isfinite(fb[k].azimuth_rad)) {
      continue;
    }
    const allocation::ThrusterConfig& t = v.thrusters[k];
    const double angle =
        t.type == allocation::ThrusterType::kAzimuth ? fb[k].azimuth_rad : t.direction_rad;
    const double thrust = fb[k].thrust_ratio * t.max_thrust_N;
    const double fx = thrust * std::cos(angle);
    const double fy = thrust * std::sin(angle);
    f.surge_N += fx;
    f.sway_N += fy;
    f.yaw_Nm += t.x_m * fy - t.y_m * fx;
  }
  return f;
}

}  // namespace dp::station
