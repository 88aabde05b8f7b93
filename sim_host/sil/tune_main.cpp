// dp-tune: closed-loop tuning sweep on dp-sim (issue 12). Runs every combination of the grid
// over every scenario of the set with the firmware's DpNode (the dpnode backend of dp-sim) and
// prints, per combination, the worst case over the set of the station-keeping figures
// (sil/station_keeping.hpp) and of the move figures, so that the trade-off between footprint and
// thrust variation can be read off; '*' marks the combinations no other one beats in both the
// footprint (worst low-frequency position error RMS) and the thrust variation (worst sum over
// the axes of the total variation per 100 s).
//
//   dp-tune --scenario FILE [--scenario FILE]... [--set table.key=VALUE]...
//           [--grid table.key=V1|V2|...]... [--jobs N] [--csv FILE] [--per-scenario]
//
// --per-scenario also prints every (combination, scenario) row.
// VALUE and Vi are TOML values (arrays with commas, e.g. [20,20,12]); the grid is the cartesian
// product of its fields. Exit codes: 0 ok, 1 a run failed, 2 bad arguments or a refused scenario;
// a bad argument is named with the reason (CLI11 through sim_host/tools/host_cli.hpp), --help
// prints the help and exits 0.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "sim_host/sil/controller_factory.hpp"
#include "sim_host/sil/dpnode_loop.hpp"
#include "sim_host/sil/firmware_default.hpp"
#include "sim_host/sil/metrics.hpp"
#include "sim_host/sil/sil_scenario.hpp"
#include "sim_host/sil/station_keeping.hpp"
#include "sim_host/tools/host_cli.hpp"

namespace {

using dp::sil::FieldOverride;

const char* const kUsage =
    "usage: dp-tune --scenario FILE [--scenario FILE]... [--set table.key=VALUE]... "
    "[--grid table.key=V1|V2|...]... [--jobs N] [--csv FILE] [--per-scenario]\n";

bool split_field(const std::string& arg, FieldOverride& out) {
  const std::size_t eq = arg.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == arg.size()) {
    return false;
  }
  out.field = arg.substr(0, eq);
  out.value = arg.substr(eq + 1);
  return true;
}

struct Axis {
  std::string field;
  std::vector<std::string> values;
};

struct Outcome {  // one scenario under one combination
  dp::sil::StationKeepingMetrics sk;
  double overshoot_m{0.0}, overshoot_deg{0.0}, final_error_m{0.0}, final_error_deg{0.0};
  bool ok{false};
  std::string error;
};

struct Row {  // one combination, worst case over the set
  std::vector<std::string> values;
  Eigen::Vector3d tv{Eigen::Vector3d::Zero()};
  double lf_pos_rms{0}, lf_pos_max{0}, lf_head_rms{0}, lf_head_max{0};
  double overshoot_m{0}, overshoot_deg{0}, final_m{0}, final_deg{0};
  int alarms{0};
  double energy_kWh{0};
  bool failed{false};
  bool pareto{false};
  [[nodiscard]] double tv_sum() const { return tv.sum(); }
};

Outcome run_one(const std::string& file, const std::vector<FieldOverride>& overrides) {
  Outcome o;
  auto loaded = dp::sil::load_sil_scenario(file, overrides);
  if (!loaded.ok()) {
    o.error = loaded.error().message();
    return o;
  }
  try {
    dp::sil::SilScenario sc = std::move(loaded).value();
    dp::sil::resolve_firmware_default(sc);
    dp::sil::RunInfo info;
    const dp::sil::RunRecord rec = dp::sil::run_dpnode(sc, sc.controller, nullptr, info, {});
    const dp::allocation::AllocatorConfig alloc = dp::sil::vessel_node_config(sc).allocator;
    o.sk = dp::sil::station_keeping_metrics(sc, rec, info, alloc);
    // Move figures: overshoot beyond the target along the move and the final error.
    const Eigen::Vector3d step = sc.target - sc.start;
    const double dist = std::hypot(step[0], step[1]);
    for (std::size_t k = 0; k < rec.time_s.size(); ++k) {
      if (rec.time_s[k] + 1e-9 < info.engaged_at_s) {
        continue;
      }
      const Eigen::Vector3d e = rec.eta_true[k] - sc.target;
      if (dist > 1.0) {
        const double along = (e[0] * step[0] + e[1] * step[1]) / dist;
        o.overshoot_m = std::max(o.overshoot_m, along);
      }
      const double ep = dp::wrap_to_pi(e[2]) * dp::kDegPerRad;
      const double turn = dp::wrap_to_pi(step[2]);  // the short way round, as the reference
      if (std::abs(turn) > 1e-6) {
        o.overshoot_deg = std::max(o.overshoot_deg, turn > 0 ? ep : -ep);
      }
    }
    const Eigen::Vector3d ef = rec.eta_true.back() - sc.target;
    o.final_error_m = std::hypot(ef[0], ef[1]);
    o.final_error_deg = std::abs(dp::wrap_to_pi(ef[2])) * dp::kDegPerRad;
    o.ok = true;
  } catch (const std::exception& e) {
    o.error = e.what();
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> scenarios, set_args, grid_args;
  std::string csv_path;
  bool per_scenario = false;
  unsigned jobs = std::max(1U, std::thread::hardware_concurrency());
  CLI::App app{"dp-tune: closed-loop tuning sweep on dp-sim's dpnode backend", "dp-tune"};
  auto field_value = [](const char* form, bool is_grid) {
    return CLI::Validator(
        [form, is_grid](std::string& arg) -> std::string {
          FieldOverride f;
          if (!split_field(arg, f)) {
            return dp::cli::in_quotes(arg) + ": expected " + form;
          }
          if (is_grid && ("|" + f.value + "|").find("||") != std::string::npos) {
            return dp::cli::in_quotes(arg) + ": empty value";
          }
          return {};
        },
        "");
  };
  app.add_option("--scenario", scenarios, "scenario TOML; repeatable (the set)")
      ->required()
      ->allow_extra_args(false);
  app.add_option("--set", set_args, "table.key=VALUE (TOML) for every run; repeatable")
      ->allow_extra_args(false)
      ->check(field_value("table.key=VALUE", false));
  app.add_option("--grid", grid_args,
                 "table.key=V1|V2|... (TOML values), one grid axis; repeatable")
      ->allow_extra_args(false)
      ->check(field_value("table.key=V1|V2|...", true));
  app.add_option("--jobs", jobs, "parallel runs, 1..64 (default: the number of cores)")
      ->check(dp::cli::integer_in(1, 64));
  app.add_option("--csv", csv_path, "also write the rows to this file (;-separated)");
  app.add_flag("--per-scenario", per_scenario, "also print every (combination, scenario) row");
  app.footer("Exit status: 0 ok, 1 a run failed, 2 bad arguments or a refused scenario.");
  if (const int rc = dp::cli::parse(app, argc, argv, 2, kUsage); rc >= 0) {
    return rc;
  }
  std::vector<FieldOverride> sets;
  for (const std::string& v : set_args) {
    FieldOverride f;
    (void)split_field(v, f);  // checked by the option's validator
    sets.push_back(f);
  }
  std::vector<Axis> grid;
  for (const std::string& v : grid_args) {
    FieldOverride f;
    (void)split_field(v, f);
    Axis ax{f.field, {}};
    std::size_t start = 0;
    for (;;) {
      const std::size_t bar = f.value.find('|', start);
      ax.values.push_back(
          f.value.substr(start, bar == std::string::npos ? std::string::npos : bar - start));
      if (bar == std::string::npos) {
        break;
      }
      start = bar + 1;
    }
    grid.push_back(ax);
  }

  // Combinations (cartesian product), each a list of overrides after --set.
  std::vector<std::vector<std::string>> combos{{}};
  for (const Axis& ax : grid) {
    std::vector<std::vector<std::string>> next;
    for (const auto& c : combos) {
      for (const std::string& v : ax.values) {
        auto d = c;
        d.push_back(v);
        next.push_back(d);
      }
    }
    combos = next;
  }
  const std::size_t total = combos.size() * scenarios.size();
  std::vector<Outcome> outcomes(total);
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex io;
  auto worker = [&]() {
    for (;;) {
      const std::size_t job = next.fetch_add(1);
      if (job >= total) {
        return;
      }
      const std::size_t c = job / scenarios.size();
      std::vector<FieldOverride> ov = sets;
      for (std::size_t g = 0; g < grid.size(); ++g) {
        ov.push_back({grid[g].field, combos[c][g]});
      }
      outcomes[job] = run_one(scenarios[job % scenarios.size()], ov);
      const std::size_t d = done.fetch_add(1) + 1;
      std::lock_guard<std::mutex> lock(io);
      std::fprintf(stderr, "\r  dp-tune: %zu / %zu runs", d, total);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned j = 0; j < std::min<std::size_t>(jobs, total); ++j) {
    pool.emplace_back(worker);
  }
  for (auto& t : pool) {
    t.join();
  }
  std::fprintf(stderr, "\n");

  int rc = 0;
  std::vector<Row> rows;
  for (std::size_t c = 0; c < combos.size(); ++c) {
    Row r;
    r.values = combos[c];
    for (std::size_t s = 0; s < scenarios.size(); ++s) {
      const Outcome& o = outcomes[c * scenarios.size() + s];
      if (!o.ok) {
        std::fprintf(stderr, "dp-tune: %s: %s\n", scenarios[s].c_str(), o.error.c_str());
        r.failed = true;
        rc = o.error.find("field") != std::string::npos ? 2 : 1;
        continue;
      }
      r.tv = r.tv.cwiseMax(o.sk.tv_limits_per_100s);
      r.lf_pos_rms = std::max(r.lf_pos_rms, o.sk.lf_position_rms_m);
      r.lf_pos_max = std::max(r.lf_pos_max, o.sk.lf_position_max_m);
      r.lf_head_rms = std::max(r.lf_head_rms, o.sk.lf_heading_rms_deg);
      r.lf_head_max = std::max(r.lf_head_max, o.sk.lf_heading_max_deg);
      r.overshoot_m = std::max(r.overshoot_m, o.overshoot_m);
      r.overshoot_deg = std::max(r.overshoot_deg, o.overshoot_deg);
      r.final_m = std::max(r.final_m, o.final_error_m);
      r.final_deg = std::max(r.final_deg, o.final_error_deg);
      r.alarms += o.sk.alarm_edges_total;
      r.energy_kWh = std::max(r.energy_kWh, o.sk.energy_kWh);
    }
    rows.push_back(r);
  }
  for (Row& r : rows) {
    r.pareto = !r.failed;
    for (const Row& q : rows) {
      if (&q == &r || q.failed) {
        continue;
      }
      const bool no_worse = q.lf_pos_rms <= r.lf_pos_rms && q.tv_sum() <= r.tv_sum();
      const bool better = q.lf_pos_rms < r.lf_pos_rms || q.tv_sum() < r.tv_sum();
      if (no_worse && better) {
        r.pareto = false;
      }
    }
  }

  std::printf("dp-tune: %zu combinations x %zu scenarios; worst case over the set\n", combos.size(),
              scenarios.size());
  for (const FieldOverride& f : sets) {
    std::printf("  set  %s = %s\n", f.field.c_str(), f.value.c_str());
  }
  for (std::size_t g = 0; g < grid.size(); ++g) {
    std::printf("  [%zu] %s\n", g, grid[g].field.c_str());
  }
  std::printf("%-40s  %6s %6s %6s  %6s %6s  %6s %6s  %6s %6s %6s %6s  %5s %7s\n", "grid values",
              "tvX", "tvY", "tvN", "lfPos", "lfPmx", "lfPsi", "lfYmx", "ovr_m", "ovr_d", "fin_m",
              "fin_d", "alarm", "kWh");
  for (const Row& r : rows) {
    std::string label;
    for (std::size_t g = 0; g < r.values.size(); ++g) {
      label.append(g > 0 ? " " : "").append(r.values[g]);
    }
    if (r.failed) {
      std::printf("%-40s  failed\n", label.c_str());
      continue;
    }
    std::printf(
        "%-40s%c %6.2f %6.2f %6.2f  %6.3f %6.3f  %6.3f %6.3f  %6.2f %6.2f %6.2f %6.2f  %5d %7.2f\n",
        label.c_str(), r.pareto ? '*' : ' ', r.tv[0], r.tv[1], r.tv[2], r.lf_pos_rms, r.lf_pos_max,
        r.lf_head_rms, r.lf_head_max, r.overshoot_m, r.overshoot_deg, r.final_m, r.final_deg,
        r.alarms, r.energy_kWh);
  }
  if (per_scenario) {
    std::printf("per scenario:\n");
    for (std::size_t c = 0; c < combos.size(); ++c) {
      std::string label;
      for (std::size_t g = 0; g < combos[c].size(); ++g) {
        label.append(g > 0 ? " " : "").append(combos[c][g]);
      }
      for (std::size_t sidx = 0; sidx < scenarios.size(); ++sidx) {
        const Outcome& o = outcomes[c * scenarios.size() + sidx];
        const std::string name = std::filesystem::path(scenarios[sidx]).stem().string();
        if (!o.ok) {
          std::printf("%-30s %-24s failed\n", label.c_str(), name.c_str());
          continue;
        }
        std::printf(
            "%-30s %-24s %6.2f %6.2f %6.2f  %6.3f %6.3f  %6.3f %6.3f  %6.2f %6.2f %6.2f %6.2f  "
            "%5d\n",
            label.c_str(), name.c_str(), o.sk.tv_limits_per_100s[0], o.sk.tv_limits_per_100s[1],
            o.sk.tv_limits_per_100s[2], o.sk.lf_position_rms_m, o.sk.lf_position_max_m,
            o.sk.lf_heading_rms_deg, o.sk.lf_heading_max_deg, o.overshoot_m, o.overshoot_deg,
            o.final_error_m, o.final_error_deg, o.sk.alarm_edges_total);
      }
    }
  }
  std::printf(
      "tv*: total variation of the commanded force per 100 s / limit (surge, sway, yaw); "
      "lf*: low-frequency position (m) and heading (deg) error RMS and max; ovr/fin: move "
      "overshoot and final error (m, deg); alarm: rising edges in the windows (sum); kWh: "
      "thruster energy (largest)\n");
  if (!csv_path.empty()) {
    std::ofstream csv(csv_path);
    for (const Axis& ax : grid) {
      csv << ax.field << ";";
    }
    csv << "tv_surge;tv_sway;tv_yaw;lf_pos_rms_m;lf_pos_max_m;lf_heading_rms_deg;"
           "lf_heading_max_deg;overshoot_m;overshoot_deg;final_m;final_deg;alarm_edges;"
           "energy_kWh;pareto;failed\n";
    for (const Row& r : rows) {
      for (const std::string& v : r.values) {
        csv << v << ";";
      }
      csv << r.tv[0] << ";" << r.tv[1] << ";" << r.tv[2] << ";" << r.lf_pos_rms << ";"
          << r.lf_pos_max << ";" << r.lf_head_rms << ";" << r.lf_head_max << ";" << r.overshoot_m
          << ";" << r.overshoot_deg << ";" << r.final_m << ";" << r.final_deg << ";" << r.alarms
          << ";" << r.energy_kWh << ";" << (r.pareto ? 1 : 0) << ";" << (r.failed ? 1 : 0) << "\n";
    }
    if (!csv) {
      std::fprintf(stderr, "dp-tune: cannot write %s\n", csv_path.c_str());
      return 1;
    }
  }
  return rc;
}
