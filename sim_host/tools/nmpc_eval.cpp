// nmpc-eval: probe the analytic NMPC law row by row.
//
// stdin : CSV rows  x,y,psi,u,v,r,x_d,y_d,psi_d   (SI units, radians; NED/body as in
//         firmware/control/frames.hpp). Blank lines, '#' comments and a header line are skipped.
// stdout: one row  X,Y,N  per input row: the law's u (eq. 48 in paper mode, the box-constrained
//         optimum in constrained mode), before eq. (49) and before saturation [N, N, N m].
//         A bad row gets "error: row <line>: <reason>" in its place and the rest still run;
//         the exit status is then 2.
// Options: --vessel FILE --config FILE --T s --lambda1 --lambda2 --lambda3 --order 2|3|4
//          --mode paper|constrained --w_x --w_y --w_psi (per-output weights); numbers default
//          to the controller file's. A bad option (unknown, missing value, not a number, out of
//          range) is named on stderr with the reason and the exit status is 1 (sim_host/tools/
//          host_cli.hpp), as for refused parameters; --help prints the help, exit 0.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "sim_host/tools/control_config.hpp"
#include "sim_host/tools/host_cli.hpp"

namespace {

using dp::Vector3;

const char* const kUsage =
    "usage: nmpc-eval [--vessel FILE] [--config FILE] [--T s] [--lambda1 v] [--lambda2 v]\n"
    "                 [--lambda3 v] [--order 2|3|4] [--mode paper|constrained]\n"
    "                 [--w_x v] [--w_y v] [--w_psi v]  < rows x,y,psi,u,v,r,x_d,y_d,psi_d\n";

bool parse_row(const std::string& line, std::vector<double>& v, std::string& why) {
  v.clear();
  std::stringstream ss(line);
  std::string field;
  while (std::getline(ss, field, ',')) {
    const auto b = field.find_first_not_of(" \t\r");
    const auto e = field.find_last_not_of(" \t\r");
    field = (b == std::string::npos) ? std::string{} : field.substr(b, e - b + 1);
    char* end = nullptr;
    const double d = std::strtod(field.c_str(), &end);
    if (field.empty() || end != field.c_str() + field.size()) {
      why = "field " + std::to_string(v.size() + 1) + " is not a number: '" + field + "'";
      return false;
    }
    v.push_back(d);
  }
  if (!line.empty() && line.back() == ',') {
    why = "trailing comma";
    return false;
  }
  if (v.size() != 9) {
    why = "expected 9 fields (x,y,psi,u,v,r,x_d,y_d,psi_d), got " + std::to_string(v.size());
    return false;
  }
  return true;
}

template <int N>
int run(const dp::control::ControlModel& model, const dp::control::NmpcParams& params,
        const dp::control::ThrustLimits& limits) {
  dp::control::NmpcController<N> ctl;
  if (ctl.configure(model, params, limits) != dp::Status::kOk) {
    std::cerr << "nmpc-eval: parameters refused (need T > 0, lambda2 > 0, lambda1, lambda3 >= 0, "
                 "weights > 0, limits > 0, all finite)\n";
    return 1;
  }
  std::string line;
  int row = 0;
  int bad = 0;
  bool first = true;
  std::vector<double> v;
  while (std::getline(std::cin, line)) {
    ++row;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') {
      continue;
    }
    const bool looks_like_header = first && line.find_first_of("xX") == 0;
    first = false;
    if (looks_like_header) {
      continue;
    }
    std::string why;
    if (!parse_row(line, v, why)) {
      std::printf("error: row %d: %s\n", row, why.c_str());
      ++bad;
      continue;
    }
    dp::control::ControllerInput in;
    in.eta = Vector3{v[0], v[1], v[2]};
    in.nu = Vector3{v[3], v[4], v[5]};
    in.eta_d = Vector3{v[6], v[7], v[8]};
    dp::control::ControllerOutput out;
    const dp::Status s = ctl.step(in, 0.1, out);
    if (s != dp::Status::kOk) {
      std::printf("error: row %d: %s\n", row, dp::to_string(s));
      ++bad;
      continue;
    }
    std::printf("%.10g,%.10g,%.10g\n", out.u_law.x(), out.u_law.y(), out.u_law.z());
  }
  return bad > 0 ? 2 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "nmpc-eval: the analytic NMPC law on CSV rows x,y,psi,u,v,r,x_d,y_d,psi_d from stdin",
      "nmpc-eval"};
  std::string vessel_path = DP_DEFAULT_VESSEL;
  std::string config_path = DP_DEFAULT_NMPC_CONFIG;
  std::string mode = "paper";
  double horizon = 0.0, lambda1 = 0.0, lambda2 = 0.0, lambda3 = 0.0, w_x = 0.0, w_y = 0.0,
         w_psi = 0.0, order = 0.0;
  app.add_option("--vessel", vessel_path, "vessel JSON (default: the paper's Table 2 vessel)");
  app.add_option("--config", config_path, "controller JSON (default: nmpc_paper.json)");
  // Numbers default to the controller file's values (only a given option replaces one).
  CLI::Option* o_t =
      app.add_option("--T", horizon, "prediction horizon [s]")->check(dp::cli::number());
  CLI::Option* o_l1 = app.add_option("--lambda1", lambda1)->check(dp::cli::number());
  CLI::Option* o_l2 = app.add_option("--lambda2", lambda2)->check(dp::cli::number());
  CLI::Option* o_l3 = app.add_option("--lambda3", lambda3)->check(dp::cli::number());
  CLI::Option* o_order =
      app.add_option("--order", order, "Taylor order 2, 3 or 4")
          ->check(dp::cli::number([](double v) { return v == 2.0 || v == 3.0 || v == 4.0; },
                                  "2, 3 or 4"));
  app.add_option("--mode", mode, "paper (default) or constrained")
      ->check(dp::cli::one_of({"paper", "constrained"}));
  CLI::Option* o_wx =
      app.add_option("--w_x", w_x, "output weight, north")->check(dp::cli::number());
  CLI::Option* o_wy = app.add_option("--w_y", w_y, "output weight, east")->check(dp::cli::number());
  CLI::Option* o_wpsi =
      app.add_option("--w_psi", w_psi, "output weight, heading")->check(dp::cli::number());
  app.footer("Exit status: 0 ok, 1 bad option or refused parameters, 2 some rows were bad.");
  // Usage errors exit 1, as a refused parameter does (2 means bad rows).
  if (const int rc = dp::cli::parse(app, argc, argv, 1, kUsage); rc >= 0) {
    return rc;
  }
  try {
    const auto vessel = dp::tools::load_vessel(vessel_path);
    const auto cfg = dp::tools::load_nmpc_config(config_path);
    dp::control::NmpcParams p = cfg.params;
    auto given = [](const CLI::Option* o, double v, double def) {
      return o->count() > 0 ? v : def;
    };
    p.horizon_s = given(o_t, horizon, p.horizon_s);
    p.lambda1 = given(o_l1, lambda1, p.lambda1);
    p.lambda2 = given(o_l2, lambda2, p.lambda2);
    p.lambda3 = given(o_l3, lambda3, p.lambda3);
    p.output_weight =
        Vector3{given(o_wx, w_x, p.output_weight.x()), given(o_wy, w_y, p.output_weight.y()),
                given(o_wpsi, w_psi, p.output_weight.z())};
    p.mode = dp::tools::parse_mode(mode);
    const double n = given(o_order, order, cfg.order);
    dp::control::ThrustLimits limits = cfg.has_limits ? cfg.limits : vessel.limits;
    if (!cfg.has_limits && !vessel.has_limits) {
      throw std::runtime_error("no generalised force limits in the config or vessel file");
    }
    dp::control::ControlModel model;
    if (model.init(vessel.mass, vessel.damping) != dp::Status::kOk) {
      throw std::runtime_error("vessel M must be positive definite and M, D finite");
    }
    if (n == 2.0) {
      return run<2>(model, p, limits);
    }
    if (n == 3.0) {
      return run<3>(model, p, limits);
    }
    if (n == 4.0) {
      return run<4>(model, p, limits);
    }
    throw std::runtime_error("taylor_order_N must be 2, 3 or 4");
  } catch (const std::exception& e) {
    std::cerr << "nmpc-eval: " << e.what() << "\n";
    return 1;
  }
}
