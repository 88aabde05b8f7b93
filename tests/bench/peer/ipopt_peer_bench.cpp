// One control step of the IPOPT NMPC peer (paper cost, long horizon) next to the firmware's
// analytic law (paper mode, N = 3, T = 9 s; and the ship's default, the constrained mode with
// the tuning of the default vessel package), in closed loop on the Table 2 model: the move from
// rest to (100 m, 100 m, 30 deg) at a 0.1 s period, restarted after `kSteps` steps, so the warm
// start sees the same step-to-step changes as in the SIL. The plant step (one RK4 of the 3-DOF
// model) is inside the timed loop and is negligible next to an IPOPT solve. Counters: median and
// p99 of the controller's own steady_clock solve times, mean IPOPT iterations, failures. The IPOPT
// cases run exactly one 60 s move (kSteps steps, the first one a cold start).
#include <benchmark/benchmark.h>

#include "firmware/control/nmpc_controller.hpp"
#include "firmware/vessel/default_vessel.hpp"
#include "sim_host/peer/ipopt_nmpc.hpp"
#include "sim_host/tools/model3dof_sim.hpp"
#include "tests/unit/control/table2_vessel.hpp"

namespace {

using dp::Vector3;
using dp::control::ControllerInput;
using dp::control::ControllerOutput;
namespace test = dp::control::test;

constexpr int kSteps = 600;  // 60 s of the move, then restart from rest
constexpr double kPeriod = 0.1;

template <typename Ctl, typename Reset>
void closed_loop(benchmark::State& state, Ctl& ctl, Reset&& reset) {
  const dp::sim::Model3DofSim plant(test::table2_mass(), test::table2_damping());
  dp::sim::State6 s = dp::sim::State6::Zero();
  ControllerInput in;
  in.eta_d = Vector3{100.0, 100.0, test::deg(30.0)};
  ControllerOutput out;
  int k = 0;
  for (auto _ : state) {
    in.eta = s.head<3>();
    in.nu = s.tail<3>();
    benchmark::DoNotOptimize(ctl.step(in, kPeriod, out));
    plant.rk4(s, out.tau, kPeriod);
    if (++k == kSteps) {
      k = 0;
      s.setZero();
      reset();
    }
  }
}

void bm_analytic_paper(benchmark::State& state) {
  dp::control::NmpcController<3> c;
  if (c.configure(test::table2_model(), test::paper_params(9.0), test::table3_limits()) !=
      dp::Status::kOk) {
    state.SkipWithError("configure");
    return;
  }
  closed_loop(state, c, [] {});
}

// The firmware default (what dpfw runs, firmware/config/vessels/paper_ship_76m/controller.json:
// constrained mode, per-output horizons, heading weight, its limits); the demand filter after it
// is one multiply-add per axis and not part of the law.
void bm_firmware_default(benchmark::State& state) {
  dp::app::DpNodeConfig cfg;
  if (dp::vessel::default_vessel_node_config(cfg) != dp::Status::kOk) {
    state.SkipWithError("default vessel package");
    return;
  }
  dp::control::ControlModel model;
  dp::control::NmpcParams params = cfg.nmpc;
  params.mode = dp::control::NmpcMode::kConstrained;
  dp::control::NmpcController<3> c;
  if (model.init(cfg.model_mass, cfg.model_damping) != dp::Status::kOk ||
      c.configure(model, params, cfg.limits) != dp::Status::kOk) {
    state.SkipWithError("configure");
    return;
  }
  closed_loop(state, c, [] {});
}

void bm_ipopt(benchmark::State& state, dp::peer::IpoptNmpcKind kind) {
  auto c = dp::peer::make_ipopt_controller(kind, test::table2_model(), test::paper_params(9.0),
                                           test::table3_limits());
  closed_loop(state, *c, [&] { c->reset(); });
  const auto s = c->summary();
  state.counters["median_ms"] = 1e3 * s.median_solve_s;
  state.counters["p99_ms"] = 1e3 * s.p99_solve_s;
  state.counters["iterations"] = s.mean_iterations;
  state.counters["failures"] = static_cast<double>(s.failures);
}

}  // namespace

BENCHMARK(bm_analytic_paper);
BENCHMARK(bm_firmware_default);
BENCHMARK_CAPTURE(bm_ipopt, paper_cost, dp::peer::IpoptNmpcKind::kPaperCost)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(kSteps);
BENCHMARK_CAPTURE(bm_ipopt, long_horizon, dp::peer::IpoptNmpcKind::kLongHorizon)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(kSteps);
