// Full-plant speed: 6 DOF, all 14 fluid-memory pairs, 100 wave components with first-order and
// mean-drift loads, NORSOK gusts, current, the 7-thruster layout
// (firmware/config/vessels/paper_ship_76m/thrusters.json) and the full sensor suite, at the default RK4 step.
// Reports simulated seconds per wall-clock second (goal >= 1000).
#include <benchmark/benchmark.h>

#include <stdexcept>
#include <string>

#include "firmware/math/angles.hpp"
#include "sim_host/plant/plant.hpp"
#include "sim_host/plant/sensors/sensor_config.hpp"
#include "sim_host/plant/thrusters/thruster_loader.hpp"
#include "sim_host/plant/vessel/vessel_loader.hpp"

namespace {

dp::plant::PlantConfig full_config() {
  using namespace dp::plant;
  const std::string d = DP_PLANT_DATA_DIR;
  auto v = load_vessel(d + "/vessels/paper_ship_76m_6dof.json");
  auto t = load_thrusters(DP_THRUSTER_LAYOUT_FILE);  // firmware/config: the one layout
  auto s = load_sensor_config(d + "/sensors/paper_ship_sensors.json");
  if (!v.ok() || !t.ok() || !s.ok()) throw std::runtime_error("default data files do not load");
  PlantConfig c;
  c.vessel = std::move(v).value();
  c.thrusters = std::move(t).value();
  c.sensors = std::move(s).value();
  c.environment.wind = {10.0, 90.0 * dp::kRadPerDeg, GustSpectrum::kNorsok, 60, 0.11};
  c.environment.sea.spectrum = {WaveSpectrumType::kJonswap, 3.0, 8.5, 3.3};
  c.environment.sea.from_direction_rad = 100.0 * dp::kRadPerDeg;
  c.environment.sea.components = 100;
  c.environment.current.speed_m_s = 0.5;
  c.environment.current.to_direction_rad = 120.0 * dp::kRadPerDeg;
  c.step_s = kDefaultStepS;
  return c;
}

void BM_FullPlantStep(benchmark::State& state) {
  using namespace dp::plant;
  Plant plant(full_config());
  for (std::size_t k = 0; k < plant.thruster_count(); ++k) {
    plant.set_thruster_demand(k, {5.0e4, 0.3});
  }
  std::int64_t steps = 0;
  for (auto _ : state) {
    const auto r = plant.step(kDefaultStepS);
    benchmark::DoNotOptimize(r.ok);
    benchmark::DoNotOptimize(plant.sensor_samples().gnss.size());
    ++steps;
  }
  state.counters["sim_s_per_wall_s"] =
      benchmark::Counter(static_cast<double>(steps) * kDefaultStepS, benchmark::Counter::kIsRate);
  state.counters["memory_states"] = plant.dynamics().memory().state_size();
}
// Wall-clock rate (UseRealTime), as the goal is stated per wall second.
BENCHMARK(BM_FullPlantStep)->UseRealTime();

}  // namespace
