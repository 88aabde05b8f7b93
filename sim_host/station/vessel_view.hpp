// What the operator station draws of the vessel, from her vessel package (the file dpfw loads):
// name, length and beam for the outline, each thruster's place, type, direction and rated
// thrust for its arrow and for the thrust per axis.
#pragma once

#include <array>
#include <cstddef>
#include <string>

#include "firmware/allocation/thruster_config.hpp"
#include "firmware/app/frame_decoder.hpp"
#include "firmware/app/inputs.hpp"

namespace dp::station {

struct VesselView {
  std::string name;
  std::string package_dir;
  double length_overall_m{0.0};
  double beam_m{0.0};
  std::size_t thruster_count{0U};
  std::array<allocation::ThrusterConfig, kMaxThrusters> thrusters{};
  /// Which NMEA 2000 source is which sensor (sensors.json), for the sensor bus's wind.
  app::DecoderConfig decoder{};
};

/// Loads the package in `dir` with the firmware's loader (dp::vessel::load_vessel_package).
/// Throws std::runtime_error with the loader's message (file, field, reason). O(package size).
[[nodiscard]] VesselView load_vessel_view(const std::string& dir);

/// The thrust the units report (feedback ratio x rated thrust along the reported azimuth, fixed
/// units along their axis), in body axes: surge N, sway N, yaw N m (as dpfw's observer takes it).
/// Units without feedback count nothing. O(thrusters).
struct BodyForce {
  double surge_N{0.0};
  double sway_N{0.0};
  double yaw_Nm{0.0};
};
[[nodiscard]] BodyForce feedback_force(const VesselView& v,
                                       const std::array<bool, kMaxThrusters>& seen,
                                       const std::array<app::ThrusterFeedback, kMaxThrusters>& fb);

}  // namespace dp::station
