// One Estimator::step() (3 position references with lat/lon conversion and lever arms, 3 headings,
// voting, passive observer RK4, fluid memory, wind) and one bare PassiveObserver::step().
// Goal (issue 5): median <= 10 us.
#include <benchmark/benchmark.h>

#include <cmath>

#include "firmware/estimation/estimator.hpp"
#include "firmware/vessel/default_vessel.hpp"

namespace {

using dp::Vector3;

void BM_EstimatorStep(benchmark::State& state) {
  dp::estimation::EstimatorConfig c;
  (void)dp::vessel::default_vessel_estimator_config(c);
  dp::estimation::Estimator est;
  (void)est.init(c);
  dp::estimation::EstimatorInput in;
  dp::estimation::EstimatorOutput out;
  in.attitude_valid = true;
  in.rate_of_turn_valid = true;
  in.wind_valid = true;
  in.wind_speed_m_s = 10.0;
  in.wind_angle_rad = 0.5;
  std::int64_t k = 0;
  for (auto _ : state) {
    ++k;
    const double t = static_cast<double>(k) * 0.1;
    in.now_ns = k * 100 * dp::kNsPerMs;
    for (std::size_t r = 0; r < 3; ++r) {
      // Small noise-like variation so the frozen test never trips.
      const double n = 1e-8 * std::sin(1.7 * t + static_cast<double>(r));
      in.position[r] = {true, in.now_ns, c.origin_lat_rad + n, c.origin_lon_rad - n};
      in.heading[r] = {true, in.now_ns, 0.1 + 1e-4 * std::sin(1.3 * t + static_cast<double>(r))};
    }
    in.roll_rad = 0.02 * std::sin(0.8 * t);
    (void)est.step(in, out);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_EstimatorStep)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_ObserverStep(benchmark::State& state) {
  dp::estimation::EstimatorConfig c;
  (void)dp::vessel::default_vessel_estimator_config(c);
  dp::estimation::PassiveObserver obs;
  (void)obs.init(c.observer);
  const std::array<bool, 3> measured{true, true, true};
  double t = 0.0;
  for (auto _ : state) {
    t += 0.1;
    obs.step(Vector3{0.5 * std::sin(0.8 * t), 0.2, 0.01}, measured, 0.01, Vector3{1e4, 2e4, 1e5},
             Vector3::Zero());
    benchmark::DoNotOptimize(obs.state());
  }
}
BENCHMARK(BM_ObserverStep)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace
