#include "sim_host/sil/station_keeping.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sim_host/sil/metrics.hpp"

namespace dp::sil {

std::vector<double> butter2_lowpass_zero_phase(const std::vector<double>& x, double fs_hz,
                                               double fc_hz) {
  if (x.size() < 3) {
    return x;
  }
  const double w = std::tan(std::numbers::pi * fc_hz / fs_hz);
  const double k1 = std::sqrt(2.0) * w;
  const double k2 = w * w;
  const double a0 = 1.0 + k1 + k2;
  const double b0 = k2 / a0, b1 = 2.0 * k2 / a0, b2 = k2 / a0;
  const double a1 = 2.0 * (k2 - 1.0) / a0;
  const double a2 = (1.0 - k1 + k2) / a0;
  const auto len = static_cast<std::ptrdiff_t>(x.size());
  const std::ptrdiff_t n =
      std::min<std::ptrdiff_t>(len - 1, static_cast<std::ptrdiff_t>(3.0 / fc_hz * fs_hz));
  std::vector<double> ext;
  ext.reserve(x.size() + 2 * static_cast<std::size_t>(n));
  for (std::ptrdiff_t i = n; i >= 1; --i) {
    ext.push_back(2.0 * x.front() - x[static_cast<std::size_t>(i)]);
  }
  ext.insert(ext.end(), x.begin(), x.end());
  for (std::ptrdiff_t i = len - 2; i >= len - 1 - n; --i) {
    ext.push_back(2.0 * x.back() - x[static_cast<std::size_t>(i)]);
  }
  auto run = [&](std::vector<double>& s) {
    double x1 = s.front(), x2 = s.front(), y1 = s.front(), y2 = s.front();
    for (double& v : s) {
      const double xi = v;
      const double yi = b0 * xi + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
      x2 = x1;
      x1 = xi;
      y2 = y1;
      y1 = yi;
      v = yi;
    }
  };
  run(ext);
  std::reverse(ext.begin(), ext.end());
  run(ext);
  std::reverse(ext.begin(), ext.end());
  return {ext.begin() + n, ext.begin() + n + len};
}

StationKeepingMetrics station_keeping_metrics(const SilScenario& sc, const RunRecord& rec,
                                              const RunInfo& info,
                                              const allocation::AllocatorConfig& alloc,
                                              double lf_cutoff_hz) {
  StationKeepingMetrics m;
  const double engaged = info.engaged_at_s >= 0.0 ? info.engaged_at_s : sc.engage_time_s;
  m.window_start_s = engaged + sc.station_keeping_from_s;
  m.window_end_s = rec.time_s.empty() ? 0.0 : rec.time_s.back();
  // Filter from the engage on (the drift before it would leak into the window's start).
  std::size_t k_engage = 0;
  while (k_engage < rec.time_s.size() && rec.time_s[k_engage] + 1e-9 < engaged) {
    ++k_engage;
  }
  std::size_t k0 = k_engage;
  while (k0 < rec.time_s.size() && rec.time_s[k0] + 1e-9 < m.window_start_s) {
    ++k0;
  }
  const std::size_t n = rec.time_s.size();
  if (n < k0 + 3) {
    return m;
  }
  m.valid = true;
  const double duration_s = rec.time_s.back() - rec.time_s[k0];
  const double per_100s = duration_s > 0.0 ? 100.0 / duration_s : 0.0;
  const double fs = 1.0 / sc.control_period_s;

  for (Eigen::Index i = 0; i < 3; ++i) {
    double tv = 0.0;
    for (std::size_t k = k0 + 1; k < n; ++k) {
      tv += std::abs(rec.tau_cmd[k][i] - rec.tau_cmd[k - 1][i]);
    }
    m.tv_limits_per_100s[i] = tv / sc.limits[i] * per_100s;
  }

  // Errors against the held setpoint; heading unwrapped around it before filtering.
  std::vector<double> en, ee, ep;
  for (std::size_t k = k_engage; k < n; ++k) {
    en.push_back(rec.eta_true[k][0] - rec.setpoint[k][0]);
    ee.push_back(rec.eta_true[k][1] - rec.setpoint[k][1]);
    ep.push_back(wrap_to_pi(rec.eta_true[k][2] - rec.setpoint[k][2]) * dp::kDegPerRad);
  }
  const std::vector<double> ln = butter2_lowpass_zero_phase(en, fs, lf_cutoff_hz);
  const std::vector<double> le = butter2_lowpass_zero_phase(ee, fs, lf_cutoff_hz);
  const std::vector<double> lp = butter2_lowpass_zero_phase(ep, fs, lf_cutoff_hz);
  double s_lp = 0.0, s_lh = 0.0, s_p = 0.0, s_h = 0.0;
  std::size_t count = 0;
  for (std::size_t k = k0; k < n; ++k) {
    const std::size_t j = k - k_engage;
    const double lpos = std::hypot(ln[j], le[j]);
    const double pos = std::hypot(en[j], ee[j]);
    m.lf_position_max_m = std::max(m.lf_position_max_m, lpos);
    m.lf_heading_max_deg = std::max(m.lf_heading_max_deg, std::abs(lp[j]));
    m.position_max_m = std::max(m.position_max_m, pos);
    m.heading_max_deg = std::max(m.heading_max_deg, std::abs(ep[j]));
    s_lp += lpos * lpos;
    s_lh += lp[j] * lp[j];
    s_p += pos * pos;
    s_h += ep[j] * ep[j];
    ++count;
  }
  const double c = static_cast<double>(count);
  m.lf_position_rms_m = std::sqrt(s_lp / c);
  m.lf_heading_rms_deg = std::sqrt(s_lh / c);
  m.position_rms_m = std::sqrt(s_p / c);
  m.heading_rms_deg = std::sqrt(s_h / c);

  // An alarm already standing when the window opens counts as one edge (as the HIL check).
  for (std::size_t k = k0; k < n; ++k) {
    const std::uint64_t rising = k == k0 ? rec.alarms[k] : rec.alarms[k] & ~rec.alarms[k - 1];
    for (std::size_t b = 0; b < m.alarm_edges.size(); ++b) {
      if (((rising >> b) & 1U) != 0U) {
        ++m.alarm_edges[b];
        ++m.alarm_edges_total;
      }
    }
  }

  for (std::size_t t = 0; t < rec.thruster_names.size(); ++t) {
    ThrusterUse u;
    u.name = rec.thruster_names[t];
    const bool have = t < alloc.thruster_count;
    const double tmax =
        have ? std::max(alloc.thrusters[t].max_thrust_N, -alloc.thrusters[t].min_thrust_N) : 1.0;
    const double power = have ? alloc.thrusters[t].rated_power_W : 0.0;
    double travel = 0.0, az = 0.0, util = 0.0, energy_J = 0.0;
    for (std::size_t k = k0; k < n; ++k) {
      const double f = std::abs(rec.thruster_thrust_N[k][t]) / tmax;
      util += f;
      energy_J += power * std::pow(f, 1.5) * sc.control_period_s;
      if (k > k0) {
        travel += std::abs(rec.thruster_thrust_N[k][t] - rec.thruster_thrust_N[k - 1][t]);
        az += std::abs(
            wrap_to_pi(rec.thruster_direction_rad[k][t] - rec.thruster_direction_rad[k - 1][t]));
      }
    }
    u.thrust_travel_per_100s = travel / tmax * per_100s;
    u.azimuth_travel_deg_per_100s = az * dp::kDegPerRad * per_100s;
    u.mean_utilisation = util / c;
    u.energy_kWh = energy_J / 3.6e6;
    m.energy_kWh += u.energy_kWh;
    m.thrusters.push_back(u);
  }
  return m;
}

}  // namespace dp::sil
