#include "sim_host/sil/report.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "firmware/app/alarms.hpp"
#include "sim_host/sil/controller_factory.hpp"
#include "sim_host/sil/metrics.hpp"
#include "sim_host/sil/station_keeping.hpp"

namespace dp::sil {
namespace {

constexpr std::array<const char*, 3> kAxis = {"north", "east", "heading"};
constexpr std::array<const char*, 3> kTau = {"surge", "sway", "yaw"};

nlohmann::json opt(const std::optional<double>& v, double scale = 1.0) {
  if (!v) {
    return nullptr;
  }
  return *v * scale;
}

std::vector<double> column(const Vec3s& v, Eigen::Index i, std::size_t from = 0) {
  std::vector<double> c;
  c.reserve(v.size());
  for (std::size_t k = from; k < v.size(); ++k) {
    c.push_back(v[k][i]);
  }
  return c;
}

}  // namespace

nlohmann::json station_keeping_json(const SilScenario& sc, const RunRecord& rec,
                                    const RunInfo& info) {
  using nlohmann::json;
  const allocation::AllocatorConfig alloc = vessel_node_config(sc).allocator;
  const StationKeepingMetrics m = station_keeping_metrics(sc, rec, info, alloc);
  json j;
  j["window_s"] = {m.window_start_s, m.window_end_s};
  j["valid"] = m.valid;
  j["definition"] =
      "from metrics.station_keeping_from_s after the engage to the end; errors against the "
      "setpoint the controller holds (reference-model output); lf = truth through a zero-phase "
      "2nd-order Butterworth low-pass at 0.04 Hz; total_variation_limits_per_100s = sum "
      "|d tau_cmd| / limit per 100 s; thruster energy = integral of P_rated (|T|/T_max)^1.5 dt";
  j["total_variation_limits_per_100s"] = {{"surge", m.tv_limits_per_100s[0]},
                                          {"sway", m.tv_limits_per_100s[1]},
                                          {"yaw", m.tv_limits_per_100s[2]}};
  j["lf_position_error_m"] = {{"rms", m.lf_position_rms_m}, {"max", m.lf_position_max_m}};
  j["lf_heading_error_deg"] = {{"rms", m.lf_heading_rms_deg}, {"max", m.lf_heading_max_deg}};
  j["position_error_m"] = {{"rms", m.position_rms_m}, {"max", m.position_max_m}};
  j["heading_error_deg"] = {{"rms", m.heading_rms_deg}, {"max", m.heading_max_deg}};
  json edges = json::object();
  for (std::size_t b = 0; b < m.alarm_edges.size(); ++b) {
    if (m.alarm_edges[b] > 0) {
      edges[app::alarm_bit_name(b)] = m.alarm_edges[b];
    }
  }
  j["alarm_rising_edges"] = edges;
  j["alarm_rising_edges_total"] = m.alarm_edges_total;
  json thr = json::array();
  for (const ThrusterUse& u : m.thrusters) {
    thr.push_back({{"name", u.name},
                   {"thrust_travel_per_100s", u.thrust_travel_per_100s},
                   {"azimuth_travel_deg_per_100s", u.azimuth_travel_deg_per_100s},
                   {"mean_utilisation", u.mean_utilisation},
                   {"energy_kWh", u.energy_kWh}});
  }
  j["thrusters"] = thr;
  j["energy_kWh"] = m.energy_kWh;
  return j;
}

nlohmann::json summarise(const SilScenario& sc, const RunRecord& rec, const RunInfo& info) {
  using nlohmann::json;
  json s;
  s["scenario"] = sc.name;
  s["description"] = sc.description;
  s["file"] = sc.file;
  s["plant_file"] = sc.plant_file;
  s["vessel"] = sc.vessel_dir;  // the firmware side's package
  s["figure"] = sc.figure;
  s["condition"] = sc.condition;
  s["backend"] = info.backend;
  s["estimate"] = info.estimate;
  s["controller"] = to_string(info.controller);
  s["firmware_default"] = sc.firmware_default;  // the controller is what dpfw runs by default
  s["horizon_s"] = sc.horizon_s;
  s["axis_horizon_s"] = {sc.axis_horizon_s[0], sc.axis_horizon_s[1], sc.axis_horizon_s[2]};
  s["demand_filter_time_constant_s"] = {sc.demand_filter_time_constant_s[0],
                                        sc.demand_filter_time_constant_s[1],
                                        sc.demand_filter_time_constant_s[2]};
  s["taylor_order"] = sc.taylor_order;
  s["lambda"] = {sc.lambda1, sc.lambda2, sc.lambda3};
  if (!sc.faults_file.empty()) {
    nlohmann::json ev = nlohmann::json::array();
    for (const RunInfo::FaultEvent& e : info.fault_events) {
      ev.push_back(
          {{"fault", e.label}, {"time_s", e.time_s}, {"event", e.started ? "start" : "clear"}});
    }
    s["faults"] = {{"file", sc.faults_file}, {"events", ev}};
  }
  if (sc.redundant_pair) {
    nlohmann::json sw = nlohmann::json::array();
    for (const RunInfo::PairSwitch& p : info.pair_switches) {
      sw.push_back({{"time_s", p.time_s},
                    {"from", p.from == 0 ? "A" : "B"},
                    {"to", p.to == 0 ? "A" : "B"},
                    {"gap_s", p.gap_s},
                    {"max_command_step_ratio", p.max_command_step_ratio},
                    {"setpoint_step_m", p.setpoint_step_m},
                    {"setpoint_step_deg", p.setpoint_step_rad * kDegPerRad}});
    }
    nlohmann::json ev = nlohmann::json::array();
    for (const SilScenario::ControllerEvent& e : sc.controller_events) {
      ev.push_back({{"instance", e.instance == 0U ? "A" : "B"},
                    {"kind", controller_event_name(e.kind)},
                    {"start_s", e.start_s},
                    {"duration_s", e.duration_s < 0.0 ? json(nullptr) : json(e.duration_s)}});
      if (e.kind == SilScenario::ControllerEvent::Kind::kControlBusSplit) {
        ev.back()["far_thrusters"] = e.far_thrusters;
      }
    }
    s["redundancy"] = {{"events", ev},
                       {"switches", sw},
                       {"both_active_steps", info.both_active_steps},
                       {"no_active_steps", info.no_active_steps},
                       {"panel_status_lost_steps", info.panel_status_lost_steps},
                       {"takeovers", {info.takeovers[0], info.takeovers[1]}},
                       {"stalls", {info.stalls[0], info.stalls[1]}},
                       {"peer_resyncs", {info.peer_resyncs[0], info.peer_resyncs[1]}}};
  }
  s["setpoint_mode"] = sc.setpoint_mode == SetpointMode::kRawStep ? "raw_step" : "reference_model";
  s["start"] = {
      {"north_m", sc.start[0]}, {"east_m", sc.start[1]}, {"heading_deg", sc.start[2] * kDegPerRad}};
  s["target"] = {{"north_m", sc.target[0]},
                 {"east_m", sc.target[1]},
                 {"heading_deg", sc.target[2] * kDegPerRad}};
  s["limits"] = {{"surge_N", sc.limits[0]}, {"sway_N", sc.limits[1]}, {"yaw_Nm", sc.limits[2]}};
  s["duration_s"] = sc.duration_s;
  s["control_period_s"] = sc.control_period_s;
  s["engage_time_s"] = sc.engage_time_s;
  s["samples"] = rec.time_s.size();

  // Engaged part of the record (from the first step in DP).
  const double t_step = info.engaged_at_s >= 0.0 ? info.engaged_at_s : sc.engage_time_s;
  s["engaged_at_s"] = info.engaged_at_s >= 0.0 ? json(info.engaged_at_s) : json(nullptr);
  std::size_t k0 = 0;
  while (k0 < rec.time_s.size() && rec.time_s[k0] + 1e-9 < t_step) {
    ++k0;
  }
  const std::vector<double> t(rec.time_s.begin() + static_cast<std::ptrdiff_t>(k0),
                              rec.time_s.end());

  // Positions as seen against the target: heading unwrapped around the target.
  std::vector<std::vector<double>> y(3);
  for (std::size_t k = k0; k < rec.time_s.size(); ++k) {
    y[0].push_back(rec.eta_true[k][0]);
    y[1].push_back(rec.eta_true[k][1]);
    y[2].push_back(sc.target[2] + wrap_to_pi(rec.eta_true[k][2] - sc.target[2]));
  }
  json axes;
  for (Eigen::Index i = 0; i < 3; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const double scale = i == 2 ? kDegPerRad : 1.0;
    const StepMetrics m =
        step_metrics(t, y[iu], sc.target[i], t_step, sc.settle_band_fraction, sc.min_band[i]);
    json a;
    a["unit"] = i == 2 ? "deg" : "m";
    a["step"] = m.step * scale;
    a["rise_time_s"] = opt(m.rise_time_s);
    a["t10_s"] = opt(m.t10_s);
    a["t90_s"] = opt(m.t90_s);
    a["settling_time_s"] = opt(m.settling_time_s);
    a["settle_band"] = m.band * scale;
    a["overshoot"] = m.overshoot * scale;
    a["overshoot_percent"] = m.overshoot_percent;
    a["final_error"] = m.final_error * scale;
    a["iae"] = iae(t, y[iu], sc.target[i]) * scale;
    a["iae_unit"] = i == 2 ? "deg s" : "m s";
    axes[kAxis[static_cast<std::size_t>(i)]] = a;
  }
  s["axes"] = axes;

  // Thrust per axis (controller command; allocation and plant for reference).
  json thrust;
  double energy = 0.0;
  std::vector<double> cost_integrand(t.size(), 0.0);
  for (Eigen::Index i = 0; i < 3; ++i) {
    const std::vector<double> c = column(rec.tau_cmd, i, k0);
    const std::vector<double> a = column(rec.tau_alloc, i, k0);
    const double lim = sc.limits[i];
    json j;
    j["unit"] = i == 2 ? "N m" : "N";
    j["limit"] = lim;
    j["peak_cmd"] = peak_abs(c);
    j["peak_ratio"] = peak_abs(c) / lim;
    j["peak_allocated"] = peak_abs(a);
    j["peak_allocated_ratio"] = peak_abs(a) / lim;
    j["saturated_fraction"] = fraction_at_or_above(c, 0.999 * lim);
    j["total_variation"] = total_variation(c);
    j["total_variation_ratio"] = total_variation(c) / lim;
    j["max_step_change"] = max_step_change(c);
    j["max_step_change_ratio"] = max_step_change(c) / lim;
    thrust[kTau[static_cast<std::size_t>(i)]] = j;
    std::vector<double> sq(c.size());
    for (std::size_t k = 0; k < c.size(); ++k) {
      sq[k] = (c[k] / lim) * (c[k] / lim);
    }
    energy += integrate(t, sq);
    for (std::size_t k = 0; k < c.size(); ++k) {
      cost_integrand[k] += sc.cost_thrust_weight_m2 * sq[k];
    }
  }
  std::size_t sat = 0;
  for (std::size_t k = k0; k < rec.saturated.size(); ++k) {
    sat += rec.saturated[k] != 0 ? 1U : 0U;
  }
  thrust["saturated_fraction_any"] =
      t.empty() ? 0.0 : static_cast<double>(sat) / static_cast<double>(t.size());
  thrust["energy_normalised_s"] = energy;
  thrust["energy_definition"] = "integral of sum_i (tau_cmd_i / limit_i)^2 dt (s)";
  json thr = json::array();
  for (std::size_t n = 0; n < rec.thruster_names.size(); ++n) {
    std::vector<double> c;
    for (std::size_t k = k0; k < rec.thruster_thrust_N.size(); ++k) {
      c.push_back(rec.thruster_thrust_N[k][n]);
    }
    thr.push_back({{"name", rec.thruster_names[n]},
                   {"peak_N", peak_abs(c)},
                   {"total_variation_N", total_variation(c)},
                   {"max_step_change_N", max_step_change(c)}});
  }
  thrust["thrusters"] = thr;
  s["thrust"] = thrust;

  // Common closed-loop cost.
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double en = y[0][k] - sc.target[0];
    const double ee = y[1][k] - sc.target[1];
    const double ep = (y[2][k] - sc.target[2]) * sc.cost_m_per_rad;
    cost_integrand[k] += en * en + ee * ee + ep * ep;
  }
  s["cost"] = {
      {"value_m2s", integrate(t, cost_integrand)},
      {"definition",
       "J = integral over the engaged run of [e_N^2 + e_E^2 + (c e_psi)^2 + w sum_i (tau_cmd_i / "
       "limit_i)^2] dt, errors to the target in m and rad, c = " +
           std::to_string(sc.cost_m_per_rad) + " m/rad (1 deg weighs as 1 m), w = " +
           std::to_string(sc.cost_thrust_weight_m2) + " m^2"}};

  // Estimate quality (controller's estimate against the truth) and DpNode states.
  {
    double max_pos = 0.0, sum_sq = 0.0, max_psi = 0.0;
    std::size_t in_dp = 0, rejected = 0, dead_reckoning = 0;
    for (std::size_t k = k0; k < rec.time_s.size(); ++k) {
      const Eigen::Vector3d d = rec.eta_est[k] - rec.eta_true[k];
      const double pos = std::hypot(d[0], d[1]);
      max_pos = std::max(max_pos, pos);
      sum_sq += pos * pos;
      max_psi = std::max(max_psi, std::abs(wrap_to_pi(d[2])));
      in_dp += rec.mode[k] != 0 ? 1U : 0U;
      rejected += (rec.alarms[k] & 1U) != 0U ? 1U : 0U;        // kPositionRefRejected
      dead_reckoning += (rec.alarms[k] & 4U) != 0U ? 1U : 0U;  // kDeadReckoning
    }
    const double n = t.empty() ? 1.0 : static_cast<double>(t.size());
    s["estimate_error"] = {{"max_position_m", max_pos},
                           {"rms_position_m", std::sqrt(sum_sq / n)},
                           {"max_heading_deg", max_psi * kDegPerRad}};
    s["node_states"] = {{"in_dp_fraction", static_cast<double>(in_dp) / n},
                        {"position_ref_rejected_fraction", static_cast<double>(rejected) / n},
                        {"dead_reckoning_fraction", static_cast<double>(dead_reckoning) / n}};
  }

  s["station_keeping"] = station_keeping_json(sc, rec, info);

  std::vector<double> ct;
  for (std::size_t k = k0; k < rec.compute_ns.size(); ++k) {
    ct.push_back(rec.compute_ns[k] * 1e-3);
  }
  s["compute_time_us"] = {{"median", quantile(ct, 0.5)},
                          {"p99", quantile(ct, 0.99)},
                          {"max", quantile(ct, 1.0)},
                          {"what",
                           "wall-clock duration of the controller step per control "
                           "period (shared machine)"}};
  s["wall_time_s"] = info.wall_s;
  s["failed_controller_steps"] = info.failed_controller_steps;
  s["allocator_unattainable_steps"] = info.allocator_unattainable_steps;
  s["notes"] = info.notes;
  return s;
}

void write_timeseries(const std::string& path, const RunRecord& rec) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) {
    throw std::runtime_error("cannot write " + path);
  }
  std::fputs(
      "time_s,north_m,east_m,heading_deg,est_north_m,est_east_m,est_heading_deg,"
      "sp_north_m,sp_east_m,sp_heading_deg,tau_cmd_surge_N,tau_cmd_sway_N,tau_cmd_yaw_Nm,"
      "tau_alloc_surge_N,tau_alloc_sway_N,tau_alloc_yaw_Nm,tau_plant_surge_N,tau_plant_sway_N,"
      "tau_plant_yaw_Nm,tau_wind_surge_N,tau_wind_sway_N,tau_wind_yaw_Nm,tau_wave1_surge_N,"
      "tau_wave1_sway_N,tau_wave1_yaw_Nm,tau_drift_surge_N,tau_drift_sway_N,tau_drift_yaw_Nm",
      f);
  for (const auto& n : rec.thruster_names) {
    std::fprintf(f, ",%s_thrust_N,%s_direction_deg", n.c_str(), n.c_str());
  }
  std::fputs(",saturated,mode,alarms_hex,compute_us\n", f);
  for (std::size_t k = 0; k < rec.time_s.size(); ++k) {
    std::fprintf(f, "%.3f", rec.time_s[k]);
    for (const Vec3s* v : {&rec.eta_true, &rec.eta_est, &rec.setpoint}) {
      const Eigen::Vector3d& e = (*v)[k];
      std::fprintf(f, ",%.4f,%.4f,%.4f", e[0], e[1], e[2] * kDegPerRad);
    }
    for (const Vec3s* v : {&rec.tau_cmd, &rec.tau_alloc, &rec.tau_plant, &rec.tau_wind,
                           &rec.tau_wave1, &rec.tau_drift}) {
      const Eigen::Vector3d& e = (*v)[k];
      std::fprintf(f, ",%.1f,%.1f,%.1f", e[0], e[1], e[2]);
    }
    for (std::size_t n = 0; n < rec.thruster_names.size(); ++n) {
      std::fprintf(f, ",%.1f,%.3f", rec.thruster_thrust_N[k][n],
                   rec.thruster_direction_rad[k][n] * kDegPerRad);
    }
    std::fprintf(f, ",%d,%d,%llx,%.3f\n", rec.saturated[k], rec.mode[k],
                 static_cast<unsigned long long>(rec.alarms[k]), rec.compute_ns[k] * 1e-3);
  }
  if (std::fclose(f) != 0) {
    throw std::runtime_error("cannot write " + path);
  }
}

}  // namespace dp::sil
