// A plant-only scenario file (TOML, "format": "dp-plant scenario 1"): data files, step, seed,
// duration, initial state, environment and a piecewise-constant thrust schedule.
// Direction conventions (also in sim_host/plant/README.md): wind and waves give the direction
// they come FROM, the current the direction it flows TO; degrees clockwise from north (NED).
// File paths are relative to the scenario file. [simulation] two_time_scale (default true) sets
// both two-time-scale load options of PlantConfig (default on), low_frequency_filter_rad_s
// (default 0.1) sets their low-pass.
#pragma once

#include <string>
#include <vector>

#include "sim_host/plant/core/load_result.hpp"
#include "sim_host/plant/plant.hpp"

namespace dp::plant {

struct ThrustScheduleEntry {
  double time_s = 0.0;
  std::vector<ThrusterDemand> demands;  // one per thruster in layout order (unnamed ones zero)
  Vector6 generalised_force_N = Vector6::Zero();
};

struct Scenario {
  std::string file;
  PlantConfig plant;
  double duration_s = 0.0;
  double output_interval_s = 1.0;
  std::vector<ThrustScheduleEntry> schedule;  // ascending time_s, first at 0
};

LoadResult<Scenario> load_scenario(const std::string& path);

// The schedule entry in force at time t.
const ThrustScheduleEntry& schedule_entry_at(const Scenario& scenario, double time_s);

}  // namespace dp::plant
