#include "sim_host/capability/level1_report.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace dp::capability {
namespace {

std::string fmt(const char* f, double v) {
  std::array<char, 64> b{};
  std::snprintf(b.data(), b.size(), f, v);
  return b.data();
}

}  // namespace

std::string case_slug(const std::string& name) {
  std::string s;
  for (const char c : name) {
    s += std::isalnum(static_cast<unsigned char>(c)) != 0 ? c : '_';
  }
  return s;
}

bool write_level1_report(const std::string& dir, const StudyInputs& in, double criterion,
                         const std::vector<Level1Result>& results, std::string& error) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    error = dir + ": " + ec.message();
    return false;
  }
  std::ofstream index(dir + "/level1_cases.csv");
  index << "case,file,group,removed\n";
  for (const Level1Result& r : results) {
    const std::string file = "level1_" + case_slug(r.failure.name) + ".csv";
    std::string removed;
    for (const auto& id : r.failure.thruster_ids) {
      removed += (removed.empty() ? "" : " ") + id;
    }
    index << r.failure.name << "," << file << "," << (r.failure.group ? 1 : 0) << "," << removed
          << "\n";
    std::ofstream csv(std::filesystem::path(dir) / file);
    csv << "direction_deg,dp_number,dp_number_continuous,monotone,wind_m_s,hs_m,tp_s,current_m_s,"
           "demand_surge_N,demand_sway_N,demand_yaw_Nm,max_utilisation,relative_residual,"
           "dp_number_within_limits,dp_number_within_limits_continuous";
    for (const auto& id : in.thruster_ids) {
      csv << ",utilisation_" << id;
    }
    csv << "\n";
    for (const Level1Point& p : r.points) {
      csv << p.direction_deg << "," << p.dp_number << "," << fmt("%.3f", p.dp_number_continuous)
          << "," << (p.monotone ? 1 : 0) << "," << p.environment.wind_m_s << ","
          << p.environment.hs_m << "," << p.environment.period_s << "," << p.environment.current_m_s
          << "," << fmt("%.1f", p.demand_N[0]) << "," << fmt("%.1f", p.demand_N[1]) << ","
          << fmt("%.1f", p.demand_N[2]) << "," << fmt("%.4f", p.max_utilisation) << ","
          << fmt("%.2e", p.relative_residual) << "," << p.dp_number_within_limits << ","
          << fmt("%.3f", p.dp_number_within_limits_continuous);
      for (std::size_t i = 0; i < in.thruster_ids.size(); ++i) {
        csv << "," << fmt("%.4f", p.utilisation[i]);
      }
      csv << "\n";
    }
    if (!csv) {
      error = dir;
      error.append("/").append(file).append(": write failed");
      return false;
    }
  }
  std::ostringstream md;
  md << "# DP capability, DNV-ST-0111 Level 1: " << in.vessel_name << "\n\n"
     << "Study `" << in.study.name << "` (" << in.study.file << "); vessel package `"
     << in.study.vessel_dir << "`, hydrodynamics `" << in.study.hydrodynamics_file << "`.\n\n"
     << "- Environment: the DNV-ST-0111 Level 1 table per DP number (wind at 10 m, Hs, T, "
        "current), co-linear, from each direction relative to the bow (0 = head-on, 90 = from "
        "starboard); T read as the JONSWAP peak period Tp (gamma "
     << in.study.spectrum.gamma << "), long-crested.\n"
     << "- Loads: the plant's mean loads at rest (sim_host/plant/environment/mean_loads.hpp): "
        "Blendermann wind, mean wave drift from the drift table, current through the hull's "
        "damping and the fluid memory's zero-frequency gain.\n"
     << "- Thrust: the firmware's allocator in steady state (ThrustAllocator::steady_state: "
        "limits, forbidden sectors, azimuths at their best angles); balanced when the relative "
        "residual is below "
     << criterion
     << ". No thrust losses beyond the package's limits, no dynamic allowance (Level 1).\n"
     << "- DP number: the highest integer number balanced with every lower one balanced too; "
        "the continuous number interpolates the table linearly between numbers (bisection).\n\n";
  md << "| case | removed | lowest number (direction) | highest | head 0 deg | beam 90 deg | "
        "stern 180 deg | beam 270 deg |\n|---|---|---|---|---|---|---|---|\n";
  for (const Level1Result& r : results) {
    int lo = 99, hi = -1;
    double lo_dir = 0.0;
    for (const Level1Point& p : r.points) {
      if (p.dp_number < lo) {
        lo = p.dp_number;
        lo_dir = p.direction_deg;
      }
      hi = std::max(hi, p.dp_number);
    }
    auto at = [&r](double d) -> std::string {
      for (const Level1Point& p : r.points) {
        if (std::abs(p.direction_deg - d) < 1e-9) {
          return std::to_string(p.dp_number) + " (" + fmt("%.2f", p.dp_number_continuous) + ")";
        }
      }
      return "-";
    };
    std::string removed;
    for (const auto& id : r.failure.thruster_ids) {
      removed += (removed.empty() ? "" : ", ") + id;
    }
    md << "| " << r.failure.name << " | " << (removed.empty() ? "-" : removed) << " | " << lo
       << " (" << lo_dir << " deg) | " << hi << " | " << at(0) << " | " << at(90) << " | "
       << at(180) << " | " << at(270) << " |\n";
  }
  md << "\nWithin the controller's generalized force limits (controller.json: |X| <= "
     << in.controller_limits[0] * 1e-3 << " kN, |Y| <= " << in.controller_limits[1] * 1e-3
     << " kN, |N| <= " << in.controller_limits[2] * 1e-3
     << " kN m; the firmware's law never asks for more): the number the firmware can hold "
        "whatever the thrusters could give.\n\n| case | lowest number (direction) | beam 90 deg |"
        "\n|---|---|---|\n";
  for (const Level1Result& r : results) {
    int lo = 99;
    double lo_dir = 0.0;
    std::string beam = "-";
    for (const Level1Point& p : r.points) {
      if (p.dp_number_within_limits < lo) {
        lo = p.dp_number_within_limits;
        lo_dir = p.direction_deg;
      }
      if (std::abs(p.direction_deg - 90.0) < 1e-9) {
        beam = std::to_string(p.dp_number_within_limits) + " (" +
               fmt("%.2f", p.dp_number_within_limits_continuous) + ")";
      }
    }
    md << "| " << r.failure.name << " | " << lo << " (" << lo_dir << " deg) | " << beam << " |\n";
  }
  md << "\nPer direction (integer DP number per case; files `level1_<case>.csv` give the "
        "continuous number, the demand and each thruster's utilisation):\n\n| direction deg |";
  for (const Level1Result& r : results) {
    md << " " << r.failure.name << " |";
  }
  md << "\n|---|";
  for (std::size_t k = 0; k < results.size(); ++k) {
    md << "---|";
  }
  md << "\n";
  for (std::size_t d = 0; d < in.study.directions_deg.size(); ++d) {
    md << "| " << in.study.directions_deg[d] << " |";
    for (const Level1Result& r : results) {
      md << " " << r.points[d].dp_number << (r.points[d].monotone ? "" : "*") << " |";
    }
    md << "\n";
  }
  md << "\n(* a higher number balances again after one that does not.)\n";
  std::ofstream summary(dir + "/summary.md");
  summary << md.str();
  if (!summary || !index) {
    error = dir + ": write failed";
    return false;
  }
  return true;
}

}  // namespace dp::capability
