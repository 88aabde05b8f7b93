// nmpc-tune: scan T (and lambda1, lambda2) for a move scenario, the way paper Sec. 4.3 and 5
// pick T. Per grid point (CSV on stdout):
//   stability: max Re of the numerically linearised closed loop at the target (margin),
//              max Re of A1 (eq. 54) and A2 (eq. 66), conditions (55), (67), and the (53), (65)
//              ratios;
//   response : rise time (90 %), settling time (2 % band), overshoot per axis, peak |tau|,
//              on the 3-DOF control-model simulation (model3dof_sim.hpp, RK4, no environment).
// Options: --vessel FILE --config FILE --scenario FILE --T list|a:step:b --lambda1 list
//          --lambda2 list --lambda3 v --order 2|3|4 --mode paper|constrained --w_x --w_y --w_psi
// A bad option (unknown, missing value, not a number, out of range) is named on stderr with the
// reason, exit status 1 (sim_host/tools/host_cli.hpp); --help prints the help, exit 0.
#include <cstdio>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "firmware/control/stability.hpp"
#include "sim_host/tools/control_config.hpp"
#include "sim_host/tools/host_cli.hpp"
#include "sim_host/tools/model3dof_sim.hpp"

namespace {

using dp::Vector3;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const char* const kUsage =
    "usage: nmpc-tune [--vessel FILE] [--config FILE] [--scenario FILE] [--T 7.5:0.5:20]\n"
    "                 [--lambda1 1,2] [--lambda2 5e-4] [--lambda3 0] [--order 2|3|4]\n"
    "                 [--mode paper|constrained] [--w_x v] [--w_y v] [--w_psi v]\n";

/// Comma-separated numbers "a,b,c" or an inclusive range "start:step:stop" (step > 0,
/// stop >= start), every number strict; empty why when text is one.
std::vector<double> parse_number_list(const std::string& text, std::string& why) {
  std::vector<double> out;
  std::vector<std::string> parts;
  const char sep = text.find(':') != std::string::npos ? ':' : ',';
  std::size_t pos = 0;
  for (;;) {
    const auto next = text.find(sep, pos);
    parts.push_back(text.substr(pos, next == std::string::npos ? std::string::npos : next - pos));
    if (next == std::string::npos) {
      break;
    }
    pos = next + 1;
  }
  std::vector<double> v(parts.size());
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (!dp::cli::parse_number(parts[i], v[i])) {
      why = dp::cli::in_quotes(text) + ": " + dp::cli::in_quotes(parts[i]) + " is not a number";
      return {};
    }
  }
  if (sep == ',') {
    return v;
  }
  if (v.size() != 3) {
    why = dp::cli::in_quotes(text) + ": a range is start:step:stop";
    return {};
  }
  if (!(v[1] > 0.0) || v[2] < v[0]) {
    why = dp::cli::in_quotes(text) + ": a range needs step > 0 and stop >= start";
    return {};
  }
  for (int i = 0; v[0] + i * v[1] <= v[2] + 1e-9 * v[1]; ++i) {
    out.push_back(v[0] + i * v[1]);
  }
  return out;
}

CLI::Validator number_list() {
  return CLI::Validator(
      [](std::string& s) {
        std::string why;
        (void)parse_number_list(s, why);
        return why;
      },
      "");
}

std::vector<double> expand_number_list(const std::string& text) {
  std::string why;
  std::vector<double> v = parse_number_list(text, why);
  if (!why.empty()) {
    throw std::invalid_argument(why);
  }
  return v;
}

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
  CLI::App app{"nmpc-tune: scan T (and lambda1, lambda2) on the move scenario; CSV on stdout",
               "nmpc-tune"};
  std::string vessel_path = DP_DEFAULT_VESSEL;
  std::string config_path = DP_DEFAULT_NMPC_CONFIG;
  std::string scenario_path = DP_DEFAULT_SCENARIO;
  std::string mode, t_list, l1_list, l2_list;
  double lambda3 = 0.0, w_x = 0.0, w_y = 0.0, w_psi = 0.0, order = 0.0;
  app.add_option("--vessel", vessel_path, "vessel JSON (default: the paper's Table 2 vessel)");
  app.add_option("--config", config_path, "controller JSON (default: nmpc_paper.json)");
  app.add_option("--scenario", scenario_path, "move scenario JSON (default: paper_move.json)");
  // Lists and numbers default to the controller file's values (only a given option replaces one).
  CLI::Option* o_t =
      app.add_option("--T", t_list, "horizons [s]: a,b,c or start:step:stop")->check(number_list());
  CLI::Option* o_l1 =
      app.add_option("--lambda1", l1_list, "a,b,c or start:step:stop")->check(number_list());
  CLI::Option* o_l2 =
      app.add_option("--lambda2", l2_list, "a,b,c or start:step:stop")->check(number_list());
  CLI::Option* o_l3 = app.add_option("--lambda3", lambda3)->check(dp::cli::number());
  CLI::Option* o_order =
      app.add_option("--order", order, "Taylor order 2, 3 or 4")
          ->check(dp::cli::number([](double v) { return v == 2.0 || v == 3.0 || v == 4.0; },
                                  "2, 3 or 4"));
  CLI::Option* o_mode =
      app.add_option("--mode", mode, "paper or constrained (default: the controller file's)")
          ->check(dp::cli::one_of({"paper", "constrained"}));
  CLI::Option* o_wx =
      app.add_option("--w_x", w_x, "output weight, north")->check(dp::cli::number());
  CLI::Option* o_wy = app.add_option("--w_y", w_y, "output weight, east")->check(dp::cli::number());
  CLI::Option* o_wpsi =
      app.add_option("--w_psi", w_psi, "output weight, heading")->check(dp::cli::number());
  app.footer("Exit status: 0 ok, 1 a bad option or input file.");
  if (const int rc = dp::cli::parse(app, argc, argv, 1, kUsage); rc >= 0) {
    return rc;
  }
  try {
    const auto vessel = dp::tools::load_vessel(vessel_path);
    const auto cfg = dp::tools::load_nmpc_config(config_path);
    const auto sd = dp::tools::load_scenario(scenario_path);
    auto given = [](const CLI::Option* o, double v, double def) {
      return o->count() > 0 ? v : def;
    };
    auto list = [](const CLI::Option* o, const std::string& text, double def) {
      return o->count() > 0 ? expand_number_list(text) : std::vector<double>{def};
    };
    dp::control::NmpcParams base = cfg.params;
    base.lambda3 = given(o_l3, lambda3, base.lambda3);
    base.output_weight =
        Vector3{given(o_wx, w_x, base.output_weight.x()), given(o_wy, w_y, base.output_weight.y()),
                given(o_wpsi, w_psi, base.output_weight.z())};
    if (o_mode->count() > 0) {
      base.mode = dp::tools::parse_mode(mode);
    }
    const double n = given(o_order, order, cfg.order);
    if (!cfg.has_limits && !vessel.has_limits) {
      throw std::runtime_error("no generalised force limits in the config or vessel file");
    }
    const dp::control::ThrustLimits limits = cfg.has_limits ? cfg.limits : vessel.limits;
    dp::control::ControlModel model;
    if (model.init(vessel.mass, vessel.damping) != dp::Status::kOk) {
      throw std::runtime_error("vessel M must be positive definite and M, D finite");
    }
    if (n != 2.0 && n != 3.0 && n != 4.0) {
      throw std::runtime_error("taylor_order_N must be 2, 3 or 4");
    }
    std::printf(
        "T_s,lambda1,lambda2,closed_loop_max_re,A1_max_re,A2_max_re,cond55,cond67,cond53_T_ratio,"
        "cond65_T_ratio,rise_x_s,rise_y_s,rise_psi_s,settle_x_s,settle_y_s,settle_psi_s,"
        "overshoot_x_m,overshoot_y_m,overshoot_psi_deg,peak_X_N,peak_Y_N,peak_N_Nm,"
        "max_tau_rate_per_s,failed_steps\n");
    for (const double t : list(o_t, t_list, base.horizon_s)) {
      for (const double l1 : list(o_l1, l1_list, base.lambda1)) {
        for (const double l2 : list(o_l2, l2_list, base.lambda2)) {
          dp::control::NmpcParams p = base;
          p.horizon_s = t;
          p.lambda1 = l1;
          p.lambda2 = l2;
          if (n == 2.0) {
            scan_point<2>(model, p, limits, sd, vessel);
          } else if (n == 3.0) {
            scan_point<3>(model, p, limits, sd, vessel);
          } else {
            scan_point<4>(model, p, limits, sd, vessel);
          }
        }
      }
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "nmpc-tune: " << e.what() << "\n";
    return 1;
  }
}
