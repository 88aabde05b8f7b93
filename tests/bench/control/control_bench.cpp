// One control step on the Table 2 vessel. States cycle over a recorded-like set (far from the
// target: saturated; near: unsaturated) so the branch predictor does not see one fixed input.
#include <benchmark/benchmark.h>

#include <array>

#include "firmware/control/nmpc_controller.hpp"
#include "firmware/control/pid_controller.hpp"
#include "tests/unit/control/table2_vessel.hpp"

namespace {

using dp::Vector3;
using dp::control::ControllerInput;
using dp::control::ControllerOutput;
namespace test = dp::control::test;

std::array<ControllerInput, 16> inputs(bool near_target) {
  std::array<ControllerInput, 16> in{};
  for (std::size_t i = 0; i < in.size(); ++i) {
    const double k = static_cast<double>(i);
    const double scale = near_target ? 0.01 : 1.0;
    in[i].eta = Vector3{scale * (10.0 * k - 70.0), scale * (60.0 - 7.0 * k), 0.02 * k};
    in[i].nu = Vector3{0.1 * k - 0.8, 0.05 * k - 0.4, 0.001 * k - 0.008};
    in[i].eta_d = Vector3{0.0, 0.0, test::deg(30.0) * scale};
  }
  return in;
}

template <int N>
void bm_nmpc(benchmark::State& state, dp::control::NmpcMode mode, bool near_target) {
  dp::control::NmpcController<N> c;
  if (c.configure(test::table2_model(), test::paper_params(9.0, mode), test::table3_limits()) !=
      dp::Status::kOk) {
    state.SkipWithError("configure");
    return;
  }
  const auto in = inputs(near_target);
  ControllerOutput out;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(c.step(in[i], 0.1, out));
    benchmark::DoNotOptimize(out.tau.data());
    i = (i + 1) % in.size();
  }
}

void bm_pid(benchmark::State& state) {
  dp::control::PidController pid;
  dp::control::PidParams p;
  p.natural_frequency_radps = Vector3{0.06, 0.06, 0.15};
  if (pid.configure(test::table2_model(), p, test::table3_limits()) != dp::Status::kOk) {
    state.SkipWithError("configure");
    return;
  }
  const auto in = inputs(false);
  ControllerOutput out;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(pid.step(in[i], 0.1, out));
    benchmark::DoNotOptimize(out.tau.data());
    i = (i + 1) % in.size();
  }
}

using dp::control::NmpcMode;
void bm_nmpc2(benchmark::State& s, NmpcMode m, bool near) {
  bm_nmpc<2>(s, m, near);
}
void bm_nmpc3(benchmark::State& s, NmpcMode m, bool near) {
  bm_nmpc<3>(s, m, near);
}
void bm_nmpc4(benchmark::State& s, NmpcMode m, bool near) {
  bm_nmpc<4>(s, m, near);
}
BENCHMARK_CAPTURE(bm_nmpc3, paper_far, NmpcMode::kPaper, false)
    ->Repetitions(5)
    ->ReportAggregatesOnly();
BENCHMARK_CAPTURE(bm_nmpc3, paper_near, NmpcMode::kPaper, true)
    ->Repetitions(5)
    ->ReportAggregatesOnly();
BENCHMARK_CAPTURE(bm_nmpc3, constrained_far, NmpcMode::kConstrained, false)
    ->Repetitions(5)
    ->ReportAggregatesOnly();
BENCHMARK_CAPTURE(bm_nmpc3, constrained_near, NmpcMode::kConstrained, true)
    ->Repetitions(5)
    ->ReportAggregatesOnly();
BENCHMARK_CAPTURE(bm_nmpc2, paper_far, NmpcMode::kPaper, false)
    ->Repetitions(5)
    ->ReportAggregatesOnly();
BENCHMARK_CAPTURE(bm_nmpc4, paper_far, NmpcMode::kPaper, false)
    ->Repetitions(5)
    ->ReportAggregatesOnly();
BENCHMARK_CAPTURE(bm_nmpc4, constrained_far, NmpcMode::kConstrained, false)
    ->Repetitions(5)
    ->ReportAggregatesOnly();
BENCHMARK(bm_pid)->Repetitions(5)->ReportAggregatesOnly();

}  // namespace
