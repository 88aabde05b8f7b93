// One ThrustAllocator::step() (allocation + one consequence-analysis case) for the paper vessel
// layout (7 thrusters), with a demand that changes every step (random within 1.2x Table 3, so
// both attainable and unattainable steps are timed). Goal (issue 5): median <= 10 us.
#include <benchmark/benchmark.h>

#include <random>

#include "firmware/allocation/allocator.hpp"
#include "firmware/vessel/default_vessel.hpp"

namespace {

void BM_AllocationStep(benchmark::State& state) {
  dp::allocation::AllocatorConfig c;
  (void)dp::vessel::default_vessel_allocator_config(c);
  dp::allocation::ThrustAllocator a;
  (void)a.init(c);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  std::array<dp::Vector3, 256> demands{};
  for (auto& d : demands) {
    d = dp::Vector3{u(rng) * 1.0e6, u(rng) * 3.0e5, u(rng) * 7.62e6};
  }
  dp::allocation::AllocationOutput out;
  std::size_t k = 0;
  for (auto _ : state) {
    (void)a.step(demands[k++ & 255U], out);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_AllocationStep)->Repetitions(5)->ReportAggregatesOnly(true);

// Steady demand (the common case on station): warm-started active set.
void BM_AllocationStepSteady(benchmark::State& state) {
  dp::allocation::AllocatorConfig c;
  (void)dp::vessel::default_vessel_allocator_config(c);
  dp::allocation::ThrustAllocator a;
  (void)a.init(c);
  dp::allocation::AllocationOutput out;
  const dp::Vector3 tau{3.0e5, -1.0e5, 2.0e6};
  for (auto _ : state) {
    (void)a.step(tau, out);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_AllocationStepSteady)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace
