// CSV output of a plant run: one header naming every column with its unit, one row per output
// interval.
#pragma once

#include <ostream>
#include <vector>

#include "sim_host/plant/plant.hpp"

namespace dp::plant {

void write_csv_header(std::ostream& out, const Plant& plant);
void write_csv_row(std::ostream& out, const Plant& plant, const SensorSamples& latest);

}  // namespace dp::plant
