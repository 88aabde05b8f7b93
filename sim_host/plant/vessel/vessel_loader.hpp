// Loads and validates a vessel file ("format": "dp-plant vessel 1"). Refuses a file with a
// missing field, a wrong type, a parameter without a source or a non-physical value (mass <= 0,
// M not positive definite, negative damping, an unstable fluid-memory model).
#pragma once

#include <string>

#include "sim_host/plant/core/load_result.hpp"
#include "sim_host/plant/io/json_fields.hpp"
#include "sim_host/plant/vessel/vessel_model.hpp"

namespace dp::plant {

LoadResult<VesselModel> load_vessel(const std::string& path);

// Same checks on an already parsed document; `file` is used in messages only.
LoadResult<VesselModel> parse_vessel(const io::Json& doc, const std::string& file);

}  // namespace dp::plant
