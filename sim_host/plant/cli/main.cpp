// dp-plant: runs a plant-only scenario (fixed thrust or a thrust schedule) and writes a CSV.
//   dp-plant <scenario.toml> [-o out.csv] [--duration <s>]
// Exit status: 0 ok, 1 scenario refused or run failed, 2 a bad argument (named with the reason,
// e.g. 'dp-plant: --duration: "12abc" is not a number'); --help prints the help and exits 0.
#include <cmath>
#include <fstream>
#include <iostream>
#include <string>

#include "sim_host/plant/cli/csv_writer.hpp"
#include "sim_host/plant/plant.hpp"
#include "sim_host/plant/scenario/scenario.hpp"
#include "sim_host/tools/host_cli.hpp"

namespace {

const char* const kUsage = "usage: dp-plant <scenario.toml> [-o out.csv] [--duration <s>]\n";

// Keeps the most recent sample of each sensor since the last CSV row.
void keep_latest(const dp::plant::SensorSamples& in, dp::plant::SensorSamples& latest) {
  for (const auto& s : in.gnss) {
    latest.gnss.push_back(s);
  }
  for (const auto& s : in.gyro) {
    latest.gyro.push_back(s);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_path, out_path;
  double duration_override = -1.0;
  CLI::App app{"dp-plant: plant-only scenario run (fixed thrust or a thrust schedule), CSV out",
               "dp-plant"};
  app.add_option("SCENARIO", scenario_path, "scenario TOML")->required();
  app.add_option("-o", out_path, "CSV file (default: stdout)");
  app.add_option("--duration", duration_override,
                 "run length [s] (default: the scenario's duration_s)")
      ->check(dp::cli::number_above(0.0));
  app.footer(
      "Wind and waves: direction they come FROM; current: direction it flows TO;\n"
      "degrees clockwise from north. See sim_host/plant/README.md.\n"
      "Exit status: 0 ok, 1 scenario refused or run failed, 2 bad arguments.");
  if (const int rc = dp::cli::parse(app, argc, argv, 2, kUsage); rc >= 0) {
    return rc;
  }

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
