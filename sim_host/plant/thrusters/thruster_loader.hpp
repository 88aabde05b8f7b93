// Loads a thruster layout file ("format": "dp-plant thrusters 1"); refuses missing fields,
// wrong types, non-positive limits or time constants, duplicate ids.
#pragma once

#include <string>
#include <vector>

#include "plant/core/load_result.hpp"
#include "plant/io/json_fields.hpp"
#include "plant/thrusters/thruster.hpp"

namespace dp::plant {

LoadResult<std::vector<ThrusterSpec>> load_thrusters(const std::string& path);
LoadResult<std::vector<ThrusterSpec>> parse_thrusters(const io::Json& doc, const std::string& file);

}  // namespace dp::plant
