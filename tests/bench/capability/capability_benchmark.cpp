// Capability analysis speed, the paper ship's study (sim_host/capability/studies): one Level 1
// case (36 directions), one Level 3 run (900 s of the firmware cycle against the 6-DOF plant,
// two-time-scale loads, DP 2 from the beam: held; DP 5: lost) and one Level 3 job (the
// bisection of one direction: log2(L1 + 2) runs). A campaign's cost is jobs x runs per job x
// one run: linear in directions x failure cases x seeds (sim_host/capability/README.md).
#include <benchmark/benchmark.h>

#include <stdexcept>
#include <string>

#include "sim_host/capability/level1.hpp"
#include "sim_host/capability/level3.hpp"
#include "sim_host/capability/study_inputs.hpp"

namespace {

using namespace dp::capability;

const StudyInputs& inputs() {
  static const StudyInputs in = [] {
    auto r = load_study_inputs(std::string(DP_CAPABILITY_STUDY_DIR) + "/paper_ship_76m.toml");
    if (!r.ok()) throw std::runtime_error(r.error().message());
    return std::move(r).value();
  }();
  return in;
}

void BM_Level1Case(benchmark::State& state) {
  const StudyInputs& in = inputs();
  const Level1Analysis l1(in.hydrodynamics, in.allocator, in.study, in.controller_limits);
  for (auto _ : state) benchmark::DoNotOptimize(l1.run(in.cases[0]).points.size());
  state.counters["directions"] = static_cast<double>(in.study.directions_deg.size());
}
BENCHMARK(BM_Level1Case)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Level3Run(benchmark::State& state) {
  const StudyInputs& in = inputs();
  auto l3 = Level3Analysis::create(in);
  if (!l3.ok()) throw std::runtime_error(l3.error().message());
  const Level3Job job{0, 0, 90.0, 1};
  bool pass = false;
  std::int64_t runs = 0;
  for (auto _ : state) {
    pass = l3.value().trial(job, static_cast<int>(state.range(0))).pass;
    ++runs;
  }
  state.counters["held"] = pass ? 1.0 : 0.0;
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(
      static_cast<double>(runs) * in.study.level3.duration_s, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Level3Run)->Arg(2)->Arg(5)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Level3Job(benchmark::State& state) {
  const StudyInputs& in = inputs();
  auto l3 = Level3Analysis::create(in);
  if (!l3.ok()) throw std::runtime_error(l3.error().message());
  const Level1Analysis l1(in.hydrodynamics, in.allocator, in.study, in.controller_limits);
  const int top = l1.evaluate(in.cases[0], 90.0).dp_number;
  std::size_t runs = 0;
  std::int64_t jobs = 0;
  for (auto _ : state) {
    runs = l3.value().run(Level3Job{0, 0, 90.0, 1}, top).trials.size();
    ++jobs;
  }
  state.counters["runs_per_job"] = static_cast<double>(runs);
  state.counters["jobs_per_s"] =
      benchmark::Counter(static_cast<double>(jobs), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Level3Job)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
