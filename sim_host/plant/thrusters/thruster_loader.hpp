// Loads the thruster layout file shared with the firmware allocator
// (firmware/config/vessels/paper_ship_76m/thrusters.json, "format": "dp thruster layout 1"): the
// one source of the layout, so plant thruster k == allocator thruster k == bus thruster k. Every
// numeric field is {"value": ..., "source": "..."}; refuses missing fields, wrong types, missing
// sources, non-positive limits, rates or time constants, a thrust range that does not contain 0, a
// reversing azimuth, directions the plant cannot model (tunnel != +y, main propeller != +x) and
// duplicate ids. Mapping to ThrusterSpec: position_m = (x_m, y_m, z_m),
// max_forward_thrust_N = max_thrust_N, max_reverse_thrust_N = -min_thrust_N,
// thrust_rate_limit_N_s = rate_N_per_s, azimuth_slew_rate_rad_s = slew_rad_per_s,
// initial_azimuth_rad = direction_rad (azimuths). The forbidden sector and rated power are
// allocation data and not used by the plant.
#pragma once

#include <string>
#include <vector>

#include "sim_host/plant/core/load_result.hpp"
#include "sim_host/plant/io/json_fields.hpp"
#include "sim_host/plant/thrusters/thruster.hpp"

namespace dp::plant {

LoadResult<std::vector<ThrusterSpec>> load_thrusters(const std::string& path);
LoadResult<std::vector<ThrusterSpec>> parse_thrusters(const io::Json& doc, const std::string& file);

}  // namespace dp::plant
