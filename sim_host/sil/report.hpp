// Writes a SIL run: DIR/timeseries.csv (one row per control step, units in the header) and
// DIR/summary.json (metrics of sil/metrics.hpp; definitions in sim_host/scenarios/README.md).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "sim_host/sil/run_record.hpp"
#include "sim_host/sil/sil_scenario.hpp"

namespace dp::sil {

/// The summary of a run (also what summary.json holds). Optional metrics that are not reached
/// (no 90 % crossing, not settled at the end) are null.
[[nodiscard]] nlohmann::json summarise(const SilScenario& sc, const RunRecord& rec,
                                       const RunInfo& info);

/// The "station_keeping" part of the summary (sil/station_keeping.hpp). O(n * thrusters).
[[nodiscard]] nlohmann::json station_keeping_json(const SilScenario& sc, const RunRecord& rec,
                                                  const RunInfo& info);

/// Writes timeseries.csv. Throws std::runtime_error if the file cannot be written.
void write_timeseries(const std::string& path, const RunRecord& rec);

}  // namespace dp::sil
