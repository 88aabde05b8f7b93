// dp-sim SCENARIO --out DIR [--controller KIND] [--backend dpnode|core] [--duration S] [--quiet]
// Runs one SIL scenario (sim_host/scenarios/README.md) lock-step and writes DIR/timeseries.csv
// and DIR/summary.json. Backends: "dpnode" (default when built: the firmware's DpNode, the code
// dpfw runs, with the plant as CAN nodes on memory buses and the operator panel) and "core"
// (the firmware controller and allocator called directly on the plant's truth).
// Exit codes: 0 ok, 1 run failed, 2 bad arguments or a refused scenario.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "sil/core_loop.hpp"
#include "sil/firmware_default.hpp"
#ifdef DP_SIL_HAVE_DPNODE
#include "sil/dpnode_loop.hpp"
#endif
#include "sil/report.hpp"
#include "sil/sil_scenario.hpp"
#ifdef DP_SIL_HAVE_PEER
#include "sil/peer_adapter.hpp"
#endif

namespace {

int usage(const char* msg) {
  std::fprintf(stderr,
               "%s\nusage: dp-sim SCENARIO.toml --out DIR [--controller KIND] [--backend B] "
               "[--duration S] [--set table.key=VALUE]... [--quiet]\n  B: dpnode (default if built), core\n"
               "  KIND: default (the firmware's), nmpc_paper, nmpc_constrained, pid, "
               "ipopt_paper_cost, ipopt_long_horizon (default: the scenario's controller.kind)\n"
               "  --set: replaces a scenario field before validation, VALUE in TOML "
               "(e.g. --set controller.axis_horizon_s=[20,20,12])\n",
               msg);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_path, out_dir, kind_name, duration, backend;
  std::vector<dp::sil::FieldOverride> overrides;
  bool quiet = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& dst) {
      if (i + 1 >= argc) return false;
      dst = argv[++i];
      return true;
    };
    if (a == "--out") {
      if (!value(out_dir)) return usage("--out needs a directory");
    } else if (a == "--controller") {
      if (!value(kind_name)) return usage("--controller needs a kind");
    } else if (a == "--backend") {
      if (!value(backend)) return usage("--backend needs dpnode or core");
    } else if (a == "--duration") {
      if (!value(duration)) return usage("--duration needs seconds");
    } else if (a == "--set") {
      std::string kv;
      if (!value(kv)) return usage("--set needs table.key=VALUE");
      const std::size_t eq = kv.find('=');
      if (eq == std::string::npos) return usage(("--set " + kv + ": expected table.key=VALUE").c_str());
      overrides.push_back({kv.substr(0, eq), kv.substr(eq + 1)});
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a == "-h" || a == "--help") {
      return usage("dp-sim: lock-step SIL run of one scenario");
    } else if (!a.empty() && a[0] == '-') {
      return usage(("unknown option " + a).c_str());
    } else if (scenario_path.empty()) {
      scenario_path = a;
    } else {
      return usage("more than one scenario given");
    }
  }
  if (scenario_path.empty()) return usage("no scenario given");
#ifdef DP_SIL_HAVE_DPNODE
  if (backend.empty()) backend = "dpnode";
#else
  if (backend.empty()) backend = "core";
  if (backend == "dpnode") return usage("this build has no DpNode backend");
#endif
  if (backend != "dpnode" && backend != "core") return usage("--backend: dpnode or core");
  if (out_dir.empty()) return usage("--out DIR is required");

  auto loaded = dp::sil::load_sil_scenario(scenario_path, overrides);
  if (!loaded.ok()) {
    std::fprintf(stderr, "dp-sim: scenario refused: %s\n", loaded.error().message().c_str());
    return 2;
  }
  dp::sil::SilScenario sc = std::move(loaded).value();
  // --controller replaces the kind and keeps the scenario's parameters (a scenario without them
  // gets the paper's, SilScenario's defaults; "default" brings the firmware's own).
  if (!kind_name.empty() && !dp::sil::parse_controller_kind(kind_name, sc.controller)) {
    return usage(("unknown controller " + kind_name).c_str());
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
  if (!duration.empty()) {
    try {
      const double d = std::stod(duration);
      if (!(d > sc.engage_time_s)) return usage("--duration must exceed setpoint.time_s");
      sc.duration_s = d;
    } catch (const std::exception&) {
      return usage("--duration needs a number of seconds");
    }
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
#ifdef DP_SIL_HAVE_DPNODE
        backend == "dpnode" ? dp::sil::run_dpnode(sc, kind, external.get(), info, progress) :
#endif
                            dp::sil::run_core(sc, kind, external.get(), info, progress);
#ifdef DP_SIL_HAVE_PEER
    if (external) dp::sil::describe_peer(*external, info);
#endif
    if (!quiet) std::fprintf(stderr, "\n");
    dp::sil::write_timeseries(out_dir + "/timeseries.csv", rec);
    const nlohmann::json summary = dp::sil::summarise(sc, rec, info);
    std::ofstream js(out_dir + "/summary.json");
    js << summary.dump(2) << "\n";
    if (!js) throw std::runtime_error("cannot write " + out_dir + "/summary.json");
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
