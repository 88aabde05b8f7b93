// nmpc-tune: scan T (and lambda1, lambda2) for a move scenario, the way paper Sec. 4.3 and 5
// pick T. Per grid point (CSV on stdout):
//   stability: max Re of the numerically linearised closed loop at the target (margin),
//              max Re of A1 (eq. 54) and A2 (eq. 66), conditions (55), (67), and the (53), (65)
//              ratios;
//   response : rise time (90 %), settling time (2 % band), overshoot per axis, peak |tau|,
//              on the 3-DOF control-model simulation (model3dof_sim.hpp, RK4, no environment).
// Options: --vessel FILE --config FILE --scenario FILE --T list|a:step:b --lambda1 list
//          --lambda2 list --lambda3 v --order 2|3|4 --mode paper|constrained --w_x --w_y --w_psi
#include <cstdio>
#include <iostream>
#include <limits>

#include "firmware/control/stability.hpp"
#include "sim_host/tools/cli_args.hpp"
#include "sim_host/tools/control_config.hpp"
#include "sim_host/tools/model3dof_sim.hpp"

namespace {

using dp::Vector3;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const char* const kUsage =
    "usage: nmpc-tune [--vessel FILE] [--config FILE] [--scenario FILE] [--T 7.5:0.5:20]\n"
    "                 [--lambda1 1,2] [--lambda2 5e-4] [--lambda3 0] [--order 2|3|4]\n"
    "                 [--mode paper|constrained] [--w_x v] [--w_y v] [--w_psi v]\n";

template <int N>
void scan_point(const dp::control::ControlModel& model, const dp::control::NmpcParams& p,
                const dp::control::ThrustLimits& limits, const dp::tools::MoveScenarioData& sd,
                const dp::tools::VesselData& vessel) {
  dp::control::NmpcController<N> ctl;
  if (ctl.configure(model, p, limits) != dp::Status::kOk) {
    std::printf("%g,%g,%g,refused\n", p.horizon_s, p.lambda1, p.lambda2);
    return;
  }
  dp::control::ClosedLoopLinearisation lin;
  const bool lin_ok = dp::control::linearise_closed_loop<N>(ctl, sd.eta_d, lin) == dp::Status::kOk;
  // sigma1 = |L_g1 L_f h1|, sigma2 = |L_g1 L_f^2 h1| for surge at rest, heading 0.
  const double sigma1 = std::abs(model.mass_inv()(0, 0));
  const double sigma2 = std::abs((model.drift() * model.mass_inv())(0, 0));
  dp::control::TheoremAnalysis th;
  const bool th_ok = dp::control::analyse_theorems<N>(ctl.weights(), p.horizon_s, p.lambda3, sigma1,
                                                      sigma2, th) == dp::Status::kOk;
  dp::sim::MoveScenario sc;
  sc.eta0 = sd.eta0;
  sc.eta_d = sd.eta_d;
  sc.control_period_s = sd.control_period_s;
  sc.duration_s = sd.duration_s;
  const dp::sim::Model3DofSim plant(vessel.mass, vessel.damping);
  const auto m = dp::sim::run_move(ctl, plant, sc, limits.max_abs);
  std::printf(
      "%g,%g,%g,%.5f,%.5f,%.5f,%d,%d,%.3g,%.3g,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%.2f,%.2f,%.2f,%.4g,"
      "%.4g,%.4g,%.3g,%d\n",
      p.horizon_s, p.lambda1, p.lambda2, lin_ok ? lin.max_real : kNaN,
      th_ok ? th.a1_max_real : kNaN, th_ok && th.has_a2 ? th.a2_max_real : kNaN,
      th_ok && th.condition55 ? 1 : 0, th_ok && th.has_a2 && th.condition67 ? 1 : 0,
      th.condition53_horizon_ratio, th.condition65_horizon_ratio, m.rise_time_s.x(),
      m.rise_time_s.y(), m.rise_time_s.z(), m.settling_time_s.x(), m.settling_time_s.y(),
      m.settling_time_s.z(), m.overshoot.x(), m.overshoot.y(), m.overshoot.z() * dp::kDegPerRad,
      m.peak_abs_tau.x(), m.peak_abs_tau.y(), m.peak_abs_tau.z(), m.max_tau_rate, m.failed_steps);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const dp::tools::CliArgs args(argc, argv,
                                  {"vessel", "config", "scenario", "T", "lambda1", "lambda2",
                                   "lambda3", "order", "mode", "w_x", "w_y", "w_psi"});
    if (args.help()) {
      std::cout << kUsage;
      return 0;
    }
    const auto vessel = dp::tools::load_vessel(args.str("vessel", DP_DEFAULT_VESSEL));
    const auto cfg = dp::tools::load_nmpc_config(args.str("config", DP_DEFAULT_NMPC_CONFIG));
    const auto sd = dp::tools::load_scenario(args.str("scenario", DP_DEFAULT_SCENARIO));
    dp::control::NmpcParams base = cfg.params;
    base.lambda3 = args.num("lambda3", base.lambda3);
    base.output_weight =
        Vector3{args.num("w_x", base.output_weight.x()), args.num("w_y", base.output_weight.y()),
                args.num("w_psi", base.output_weight.z())};
    if (args.has("mode")) {
      base.mode = dp::tools::parse_mode(args.str("mode", "paper"));
    }
    const double order = args.num("order", cfg.order);
    if (!cfg.has_limits && !vessel.has_limits) {
      throw std::runtime_error("no generalised force limits in the config or vessel file");
    }
    const dp::control::ThrustLimits limits = cfg.has_limits ? cfg.limits : vessel.limits;
    dp::control::ControlModel model;
    if (model.init(vessel.mass, vessel.damping) != dp::Status::kOk) {
      throw std::runtime_error("vessel M must be positive definite and M, D finite");
    }
    if (order != 2.0 && order != 3.0 && order != 4.0) {
      throw std::runtime_error("--order must be 2, 3 or 4");
    }
    std::printf(
        "T_s,lambda1,lambda2,closed_loop_max_re,A1_max_re,A2_max_re,cond55,cond67,cond53_T_ratio,"
        "cond65_T_ratio,rise_x_s,rise_y_s,rise_psi_s,settle_x_s,settle_y_s,settle_psi_s,"
        "overshoot_x_m,overshoot_y_m,overshoot_psi_deg,peak_X_N,peak_Y_N,peak_N_Nm,"
        "max_tau_rate_per_s,failed_steps\n");
    for (const double t : args.list("T", base.horizon_s)) {
      for (const double l1 : args.list("lambda1", base.lambda1)) {
        for (const double l2 : args.list("lambda2", base.lambda2)) {
          dp::control::NmpcParams p = base;
          p.horizon_s = t;
          p.lambda1 = l1;
          p.lambda2 = l2;
          if (order == 2.0) {
            scan_point<2>(model, p, limits, sd, vessel);
          } else if (order == 3.0) {
            scan_point<3>(model, p, limits, sd, vessel);
          } else {
            scan_point<4>(model, p, limits, sd, vessel);
          }
        }
      }
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "nmpc-tune: " << e.what() << "\n" << kUsage;
    return 1;
  }
}
