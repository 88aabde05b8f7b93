// dp-plant: runs a plant-only scenario (fixed thrust or a thrust schedule) and writes a CSV.
//   dp-plant <scenario.toml> [-o out.csv] [--duration <s>]
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include "plant/cli/csv_writer.hpp"
#include "plant/plant.hpp"
#include "plant/scenario/scenario.hpp"

namespace {

int usage() {
  std::cerr << "usage: dp-plant <scenario.toml> [-o out.csv] [--duration <s>]\n"
               "  Wind and waves: direction they come FROM; current: direction it flows TO;\n"
               "  degrees clockwise from north. See sim_host/plant/README.md.\n";
  return 2;
}

// Keeps the most recent sample of each sensor since the last CSV row.
void keep_latest(const dp::plant::SensorSamples& in, dp::plant::SensorSamples& latest) {
  for (const auto& s : in.gnss) latest.gnss.push_back(s);
  for (const auto& s : in.gyro) latest.gyro.push_back(s);
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_path, out_path;
  double duration_override = -1.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-o" && i + 1 < argc) {
      out_path = argv[++i];
    } else if (a == "--duration" && i + 1 < argc) {
      duration_override = std::atof(argv[++i]);
    } else if (a == "-h" || a == "--help") {
      return usage();
    } else if (scenario_path.empty()) {
      scenario_path = a;
    } else {
      return usage();
    }
  }
  if (scenario_path.empty()) return usage();

  auto loaded = dp::plant::load_scenario(scenario_path);
  if (!loaded) {
    std::cerr << "dp-plant: " << loaded.error().message() << "\n";
    return 1;
  }
  const dp::plant::Scenario scenario = std::move(loaded).value();
  const double duration = duration_override > 0.0 ? duration_override : scenario.duration_s;

  std::ofstream file;
  if (!out_path.empty()) {
    file.open(out_path);
    if (!file) {
      std::cerr << "dp-plant: cannot write " << out_path << "\n";
      return 1;
    }
  }
  std::ostream& out = out_path.empty() ? std::cout : file;

  dp::plant::Plant plant(scenario.plant);
  dp::plant::SensorSamples latest;
  write_csv_header(out, plant);
  write_csv_row(out, plant, latest);
  const double dt = scenario.output_interval_s;
  const auto rows = static_cast<long>(std::floor(duration / dt + 1e-9));
  for (long k = 0; k < rows; ++k) {
    const auto& entry = dp::plant::schedule_entry_at(scenario, plant.time_s());
    plant.set_thruster_demands(entry.demands);
    plant.set_external_force(entry.generalised_force_N);
    // Step in scheduler-sized chunks so a schedule change between rows takes effect on time.
    const auto r = plant.step(dt);
    if (!r.ok) {
      std::cerr << "dp-plant: " << r.error << "\n";
      return 1;
    }
    keep_latest(plant.sensor_samples(), latest);
    write_csv_row(out, plant, latest);
    latest.clear();
  }
  return 0;
}
