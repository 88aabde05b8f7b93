#include "sim_host/capability/level3.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "sim_host/capability/dp_number_table.hpp"
#include "sim_host/sil/dpnode_loop.hpp"
#include "sim_host/sil/firmware_default.hpp"
#include "sim_host/sil/station_keeping.hpp"

namespace dp::capability {

plant::LoadResult<Level3Analysis> Level3Analysis::create(const StudyInputs& in) {
  const CapabilityStudy::Level3& L = in.study.level3;
  if (!L.given) {
    return plant::LoadError{in.study.file, "level3", "missing table"};
  }
  auto sc = sil::load_sil_scenario(L.scenario_file);
  if (!sc.ok()) {
    return plant::LoadError{in.study.file, "level3.scenario", sc.error().message()};
  }
  Level3Analysis a;
  a.in_ = &in;
  a.base_ = std::move(sc).value();
  std::error_code ec;
  if (!std::filesystem::equivalent(a.base_.vessel_dir, in.study.vessel_dir, ec)) {
    return plant::LoadError{in.study.file, "level3.scenario",
                            "the template's vessel " + a.base_.vessel_dir + " is not the study's " +
                                in.study.vessel_dir};
  }
  if (a.base_.duration_s < L.duration_s) {
    a.base_.duration_s = L.duration_s;
  }
  try {
    sil::resolve_firmware_default(a.base_);
  } catch (const std::exception& e) {
    return plant::LoadError{in.study.file, "level3.scenario", e.what()};
  }
  return a;
}

Level3Trial Level3Analysis::trial(const Level3Job& job, int dp_number) const {
  const CapabilityStudy::Level3& L = in_->study.level3;
  const FailureCase& fc = in_->cases.at(job.case_index);
  sil::SilScenario sc = base_;
  sc.duration_s = L.duration_s;
  plant::PlantConfig& p = sc.plant.plant;
  const DpEnvironment e = dp_environment(dp_number);
  const double from = job.direction_deg * kRadPerDeg;  // heading 0: relative == NED
  p.seed = job.seed;
  p.environment.wind.mean_speed_m_s = e.wind_m_s;
  p.environment.wind.from_direction_rad = from;
  p.environment.sea.spectrum = in_->study.spectrum;
  p.environment.sea.spectrum.significant_height_m = e.hs_m;
  p.environment.sea.spectrum.peak_period_s = e.period_s;
  p.environment.sea.from_direction_rad = from;
  p.environment.sea.spreading_exponent_s = 0.0;  // co-linear, long-crested (as Level 1)
  p.environment.sea.min_frequency_factor = in_->study.min_frequency_factor;
  p.environment.sea.max_frequency_factor = in_->study.max_frequency_factor;
  p.environment.sea.drift = plant::WaveDriftMode::kMean;
  p.environment.current.speed_m_s = e.current_m_s;
  p.environment.current.to_direction_rad = from + kPi;
  p.wave_loads_at_low_frequency_pose = true;  // the loads Level 1 balances (load_balance_test)
  p.low_frequency_viscous_loads = true;
  sc.faults = {};
  for (const std::string& id : fc.thruster_ids) {
    faults::Fault f;
    f.unit.kind = faults::UnitKind::kThruster;
    f.unit.thruster_id = id;
    f.kind = faults::FaultKind::kTrip;
    f.start_s = L.failure_time_s;
    f.label = "capability " + fc.name + ": thruster:" + id + " trip";
    sc.faults.faults.push_back(f);
  }
  sil::RunInfo info;
  const auto t0 = std::chrono::steady_clock::now();
  const sil::RunRecord rec = sil::run_dpnode(sc, sc.controller, nullptr, info, {});
  Level3Trial t;
  t.dp_number = dp_number;
  t.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::size_t n = rec.time_s.size();
  if (n < 10) {
    throw std::runtime_error("Level 3 run produced no record");
  }
  const double fs = 1.0 / sc.control_period_s;
  std::vector<double> north(n), east(n), psi(n);
  double unwrapped = rec.eta_true[0][2];
  for (std::size_t k = 0; k < n; ++k) {
    unwrapped += std::remainder(rec.eta_true[k][2] - unwrapped, 2.0 * kPi);
    north[k] = rec.eta_true[k][0];
    east[k] = rec.eta_true[k][1];
    psi[k] = unwrapped;
  }
  // The same low-pass as the station-keeping figures (0.04 Hz, zero phase): LF motion only.
  const auto lf_n = sil::butter2_lowpass_zero_phase(north, fs, 0.04);
  const auto lf_e = sil::butter2_lowpass_zero_phase(east, fs, 0.04);
  const auto lf_p = sil::butter2_lowpass_zero_phase(psi, fs, 0.04);
  const bool failure = !fc.thruster_ids.empty();
  const allocation::AllocatorConfig& a = in_->allocator;
  for (std::size_t k = 0; k < n; ++k) {
    const double time = rec.time_s[k];
    if (time < L.settle_s) {
      continue;
    }
    if (rec.mode[k] == 0) {
      t.stayed_in_dp = false;
    }
    const double d = std::hypot(lf_n[k] - rec.setpoint[k][0], lf_e[k] - rec.setpoint[k][1]);
    const double h = std::abs(std::remainder(lf_p[k] - rec.setpoint[k][2], 2.0 * kPi)) * kDegPerRad;
    if (failure && time >= L.failure_time_s) {
      t.transient_m = std::max(t.transient_m, d);
    } else {
      t.footprint_m = std::max(t.footprint_m, d);
    }
    t.heading_deg = std::max(t.heading_deg, h);
    if (k < rec.thruster_actual_N.size()) {
      for (std::size_t i = 0; i < rec.thruster_actual_N[k].size() && i < a.thruster_count; ++i) {
        const double f = rec.thruster_actual_N[k][i];
        const double lim = f >= 0.0 ? a.thrusters[i].max_thrust_N : -a.thrusters[i].min_thrust_N;
        if (lim > 0.0) {
          t.peak_utilisation = std::max(t.peak_utilisation, std::abs(f) / lim);
        }
      }
    }
  }
  t.pass = t.stayed_in_dp && t.footprint_m <= L.footprint_radius_m &&
           t.heading_deg <= L.heading_band_deg &&
           (!failure || t.transient_m <= L.transient_excursion_m);
  return t;
}

Level3Result Level3Analysis::run(const Level3Job& job, int level1_number) const {
  Level3Result r;
  r.job = job;
  r.level1_number = level1_number;
  const auto t0 = std::chrono::steady_clock::now();
  int lo = 0;                                              // assumed held (no environment)
  int hi = std::min(level1_number + 1, kMaxDpNumber) + 1;  // assumed not held
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    Level3Trial t = trial(job, mid);
    r.simulated_s += in_->study.level3.duration_s;
    r.trials.push_back(t);
    if (t.pass) {
      lo = mid;
      r.at = t;
    } else {
      hi = mid;
    }
  }
  r.dp_number = lo;
  r.above_level1 = lo > level1_number;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace dp::capability
