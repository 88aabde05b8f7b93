// dp-sim SCENARIO --out DIR [--controller KIND] [--backend dpnode|core] [--duration S]
//        [--vessel DIR] [--quiet]
// Runs one SIL scenario (sim_host/scenarios/README.md) lock-step and writes DIR/timeseries.csv
// and DIR/summary.json. Backends: "dpnode" (default when built: the firmware's DpNode, the code
// dpfw runs, with the plant as CAN nodes on memory buses and the operator panel) and "core"
// (the firmware controller and allocator called directly on the plant's truth).
// Exit codes: 0 ok, 1 run failed, 2 bad arguments or a refused scenario. A bad argument is named
// with the reason (e.g. 'dp-sim: --duration: "12abc" is not a number', CLI11 through
// tools/host_cli.hpp); --help prints the help and exits 0.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "sim_host/sil/core_loop.hpp"
#include "sim_host/sil/dpnode_loop.hpp"
#include "sim_host/sil/firmware_default.hpp"
#include "sim_host/sil/report.hpp"
#include "sim_host/sil/sil_scenario.hpp"
#include "sim_host/tools/host_cli.hpp"
#ifdef DP_SIL_HAVE_PEER
#include "sim_host/sil/peer_adapter.hpp"
#endif

namespace {

const char* const kUsage =
    "usage: dp-sim SCENARIO.toml --out DIR [--controller KIND] [--backend B] [--duration S] "
    "[--vessel DIR] [--set table.key=VALUE]... [--quiet]\n";

int usage(const std::string& msg) {
  std::fprintf(stderr, "dp-sim: %s\n%s", msg.c_str(), kUsage);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_path, out_dir, kind_name, backend, duration_text, vessel_dir;
  std::vector<std::string> sets;
  bool quiet = false;
  CLI::App app{"dp-sim: lock-step SIL run of one scenario", "dp-sim"};
  app.add_option("SCENARIO", scenario_path, "scenario TOML (sim_host/scenarios/README.md)")
      ->required();
  app.add_option("--out", out_dir, "output directory (timeseries.csv, summary.json)")->required();
  app.add_option("--controller", kind_name,
                 "default (the firmware's), nmpc_paper, nmpc_constrained, pid, ipopt_paper_cost, "
                 "ipopt_long_horizon (default: the scenario's controller.kind)");
  app.add_option("--vessel", vessel_dir,
                 "vessel package of the firmware side (default: the scenario's vessel, else "
                 "firmware/config/vessels/paper_ship_76m)");
  app.add_option("--backend", backend, "dpnode (default if built) or core")
      ->check(dp::cli::one_of({"dpnode", "core"}));
  // Kept as text: the scenario's setpoint.time_s bounds it once the scenario is loaded.
  CLI::Option* o_duration =
      app.add_option("--duration", duration_text, "run length [s] (default: the scenario's)")
          ->check(dp::cli::number_above(0.0));
  app.add_option("--set", sets,
                 "table.key=VALUE: replaces a scenario field before validation, VALUE in TOML "
                 "(e.g. --set controller.axis_horizon_s=[20,20,12]); repeatable")
      ->allow_extra_args(false)
      ->check(CLI::Validator(
          [](std::string& kv) -> std::string {
            return kv.find('=') == std::string::npos
                       ? dp::cli::in_quotes(kv) + ": expected table.key=VALUE"
                       : std::string{};
          },
          ""));
  app.add_flag("--quiet", quiet, "no progress and no result line");
  app.footer("Exit status: 0 ok, 1 run failed, 2 bad arguments or a refused scenario.");
  if (const int rc = dp::cli::parse(app, argc, argv, 2, kUsage); rc >= 0) {
    return rc;
  }
  std::vector<dp::sil::FieldOverride> overrides;
  for (const std::string& kv : sets) {
    const std::size_t eq = kv.find('=');
    overrides.push_back({kv.substr(0, eq), kv.substr(eq + 1)});
  }
  if (backend.empty()) {
    backend = "dpnode";
  }

  auto loaded = dp::sil::load_sil_scenario(scenario_path, overrides, vessel_dir);
  if (!loaded.ok()) {
    std::fprintf(stderr, "dp-sim: scenario refused: %s\n", loaded.error().message().c_str());
    return 2;
  }
  dp::sil::SilScenario sc = std::move(loaded).value();
  // --controller replaces the kind and keeps the scenario's parameters (a scenario without them
  // gets the paper's, SilScenario's defaults; "default" brings the firmware's own).
  if (!kind_name.empty() && !dp::sil::parse_controller_kind(kind_name, sc.controller)) {
    return usage("--controller: \"" + kind_name + "\" is not a controller kind");
  }
  if (!kind_name.empty() && sc.controller == dp::sil::ControllerKind::kFirmwareDefault) {
    sc.given = {};  // --controller default: the firmware's tuning, not the file's parameters
    sc.has_output_weight = false;
  }
  try {
    dp::sil::resolve_firmware_default(sc);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dp-sim: %s\n", e.what());
    return 1;
  }
  const dp::sil::ControllerKind kind = sc.controller;
  if (o_duration->count() > 0) {
    double d = 0.0;
    (void)dp::cli::parse_number(duration_text, d);  // checked by the option's validator
    if (!(d > sc.engage_time_s)) {
      return usage("--duration: \"" + duration_text +
                   "\" is out of range (expected more than setpoint.time_s = " +
                   dp::cli::format_number(sc.engage_time_s) + " s)");
    }
    sc.duration_s = d;
  }

  try {
    std::filesystem::create_directories(out_dir);
    dp::sil::RunInfo info;
    std::unique_ptr<dp::control::Controller> external;
    if (kind == dp::sil::ControllerKind::kIpoptPaperCost ||
        kind == dp::sil::ControllerKind::kIpoptLongHorizon) {
#ifdef DP_SIL_HAVE_PEER
      external = dp::sil::make_peer_controller(sc, kind, info);
#else
      std::fprintf(stderr,
                   "dp-sim: controller %s needs the IPOPT peer (sim_host/peer), which this build "
                   "does not have\n",
                   dp::sil::to_string(kind));
      return 2;
#endif
    }
    double next_report = 0.0;
    const double step = sc.duration_s / 10.0;
    auto progress = [&](double t) {
      if (!quiet && t + 1e-9 >= next_report + step) {
        next_report += step;
        std::fprintf(stderr, "\r  %s [%s] %5.0f / %.0f s", sc.name.c_str(),
                     dp::sil::to_string(kind), t, sc.duration_s);
      }
      return true;
    };
    const dp::sil::RunRecord rec =
        backend == "dpnode" ? dp::sil::run_dpnode(sc, kind, external.get(), info, progress)
                            : dp::sil::run_core(sc, kind, external.get(), info, progress);
#ifdef DP_SIL_HAVE_PEER
    if (external) {
      dp::sil::describe_peer(*external, info);
    }
#endif
    if (!quiet) {
      std::fprintf(stderr, "\n");
    }
    dp::sil::write_timeseries(out_dir + "/timeseries.csv", rec);
    const nlohmann::json summary = dp::sil::summarise(sc, rec, info);
    std::ofstream js(out_dir + "/summary.json");
    js << summary.dump(2) << "\n";
    if (!js) {
      throw std::runtime_error("cannot write " + out_dir + "/summary.json");
    }
    if (!quiet) {
      std::printf("%s [%s, %s]: wall %.1f s, final error %.2f m / %.2f m / %.2f deg -> %s\n",
                  sc.name.c_str(), dp::sil::to_string(kind), info.backend.c_str(), info.wall_s,
                  summary["axes"]["north"]["final_error"].get<double>(),
                  summary["axes"]["east"]["final_error"].get<double>(),
                  summary["axes"]["heading"]["final_error"].get<double>(), out_dir.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\ndp-sim: %s\n", e.what());
    return 1;
  }
  return 0;
}
