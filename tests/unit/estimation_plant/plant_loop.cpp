#include "tests/unit/estimation_plant/plant_loop.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "firmware/vessel/default_vessel.hpp"
#include "sim_host/plant/scenario/scenario.hpp"
#include "sim_host/tools/control_config.hpp"

namespace dp::estimation::plant_test {
namespace {

constexpr double kWindHoldS = 3.0;  // anemometer at 1 Hz: a sample stays valid for 3 s

plant::PlantConfig condition1_config(const LoopOptions& o) {
  auto sc = plant::load_scenario(DP_CONDITION1_SCENARIO);
  if (!sc.ok()) {
    throw std::runtime_error(sc.error().message());
  }
  plant::PlantConfig c = sc.value().plant;
  if (!o.gusts) {
    c.environment.wind.gust = plant::GustSpectrum::kNone;
  }
  if (o.no_waves) {
    c.environment.sea.spectrum.type = plant::WaveSpectrumType::kNone;
  }
  c.initial.eta[plant::kYaw] = o.heading_deg * kRadPerDeg;
  c.seed = o.seed;
  return c;
}

TimeNs to_ns(double t_s) {
  return static_cast<TimeNs>(std::llround(t_s * 1e9));
}

}  // namespace

PlantLoop::PlantLoop(const LoopOptions& options)
    : opt_(options), plant_(condition1_config(options)) {
  if (!ok(vessel::default_vessel_estimator_config(est_cfg_))) {
    throw std::runtime_error("estimator config");
  }
  if (opt_.configure) {
    opt_.configure(est_cfg_);
  }
  if (!ok(estimator_.init(est_cfg_))) {
    throw std::runtime_error("estimator config");
  }
  if (!ok(vessel::default_vessel_allocator_config(alloc_cfg_)) || !ok(allocator_.init(alloc_cfg_))) {
    throw std::runtime_error("allocator config");
  }
  if (alloc_cfg_.thruster_count != plant_.thruster_count()) {
    throw std::runtime_error("allocator and plant layouts differ");
  }
  const tools::VesselData vessel = tools::load_vessel(DP_TABLE2_VESSEL);
  control::ControlModel model;
  if (!ok(model.init(vessel.mass, vessel.damping)) ||
      !ok(pid_.configure(model, tools::load_pid_config(DP_PID_CONFIG), vessel.limits))) {
    throw std::runtime_error("pid config");
  }
  setpoint_ = Vector3{0.0, 0.0, opt_.heading_deg * kRadPerDeg};
}

Vector3 PlantLoop::environment_load_body() const {
  // Everything the environment applies to the hull: wind, first-order and drift wave loads, and
  // the current's load, i.e. the change of the hull's damping force that the current makes
  // (D(nu) nu - D(nu_r) nu_r; plant eq. M nu_r_dot + D(nu_r) nu_r + mu = tau_env + tau).
  const plant::VesselTruth& t = plant_.truth();
  const plant::Vector6 current =
      plant_.dynamics().damping_force(t.nu) - plant_.dynamics().damping_force(t.nu_r);
  const plant::Vector6 f = t.tau_wind_N + t.tau_wave_first_order_N + t.tau_wave_drift_N + current;
  return Vector3{f[plant::kSurge], f[plant::kSway], f[plant::kYaw]};
}

void PlantLoop::build_input(EstimatorInput& in) {
  const plant::SensorSamples& s = plant_.sensor_samples();
  const double now = plant_.time_s();
  in = EstimatorInput{};
  in.now_ns = to_ns(now);
  for (const auto& g : s.gnss) {
    const auto k = static_cast<std::size_t>(g.receiver);
    if (k < kMaxReferences) {
      in.position[k] = PositionFix{true, to_ns(g.time_s), g.latitude_deg * kRadPerDeg,
                                   g.longitude_deg * kRadPerDeg};
    }
  }
  for (const auto& h : s.gyro) {
    const auto k = static_cast<std::size_t>(h.gyro);
    if (k < kMaxReferences) {
      in.heading[k] = HeadingMeasurement{true, to_ns(h.time_s), h.heading_rad};
    }
  }
  for (const auto& r : s.rate_of_turn) {
    rot_ = r.rate_rad_s;
    rot_valid_ = true;
  }
  for (const auto& m : s.mru) {
    if (m.mru == 0) {
      roll_ = m.roll_rad;
      pitch_ = m.pitch_rad;
      attitude_ = true;
    }
  }
  for (const auto& a : s.anemometer) {
    wind_time_s_ = a.time_s;
    wind_speed_ = a.apparent_speed_m_s;
    wind_angle_ = a.apparent_angle_rad;
  }
  in.attitude_valid = attitude_;
  in.roll_rad = roll_;
  in.pitch_rad = pitch_;
  in.rate_of_turn_valid = rot_valid_;
  in.rate_of_turn_rad_s = rot_;
  in.wind_valid = opt_.anemometer && now - wind_time_s_ <= kWindHoldS;
  in.wind_speed_m_s = wind_speed_;
  in.wind_angle_rad = wind_angle_;
  // Thrust produced, from the thruster feedback with the firmware's geometry.
  Vector3 thrust = Vector3::Zero();
  const auto fb = plant_.thruster_feedback();
  for (std::size_t k = 0; k < fb.size(); ++k) {
    const auto& g = alloc_cfg_.thrusters[k];
    const double fx = fb[k].thrust_N * std::cos(fb[k].azimuth_rad);
    const double fy = fb[k].thrust_N * std::sin(fb[k].azimuth_rad);
    thrust += Vector3{fx, fy, g.x_m * fy - g.y_m * fx};
  }
  in.thrust = thrust;
}

void PlantLoop::run_until(double t_end_s) {
  allocation::AllocationOutput alloc{};
  while (plant_.time_s() < t_end_s - 1e-9) {
    const auto r = plant_.step(kPeriodS);
    if (!r.ok) {
      throw std::runtime_error(r.error);
    }
    EstimatorInput in;
    build_input(in);
    if (opt_.fault) {
      opt_.fault(plant_.time_s(), in);
    }
    if (!ok(estimator_.step(in, out_))) {
      ++estimator_failures_;
    }
    const plant::VesselTruth& t = plant_.truth();
    Sample smp;
    smp.t_s = t.time_s;
    smp.eta_true = Vector3{t.eta[plant::kSurge], t.eta[plant::kSway], t.eta[plant::kYaw]};
    smp.nu_true = Vector3{t.nu[plant::kSurge], t.nu[plant::kSway], t.nu[plant::kYaw]};
    smp.env_body = environment_load_body();
    smp.wave1_body =
        Vector3{t.tau_wave_first_order_N[plant::kSurge], t.tau_wave_first_order_N[plant::kSway],
                t.tau_wave_first_order_N[plant::kYaw]};
    smp.thrust_body = Vector3{t.tau_thrusters_N[plant::kSurge], t.tau_thrusters_N[plant::kSway],
                              t.tau_thrusters_N[plant::kYaw]};
    const plant::Vector6 dn = plant_.dynamics().damping_force(t.nu);
    smp.damping_body = Vector3{dn[plant::kSurge], dn[plant::kSway], dn[plant::kYaw]};
    smp.memory_body =
        Vector3{t.memory_N[plant::kSurge], t.memory_N[plant::kSway], t.memory_N[plant::kYaw]};

    control::ControllerInput ci;
    ci.eta_d = setpoint_;
    ci.tau_env_hat = out_.tau_env;
    ci.mu_hat = out_.mu_hat;
    if (opt_.use_filter) {
      ci.eta = out_.eta;
      ci.nu = out_.nu;
    } else {
      ci.eta = smp.eta_true;
      ci.nu = smp.nu_true;
    }
    control::ControllerOutput co;
    if (out_.valid && ok(pid_.step(ci, kPeriodS, co))) {
      tau_cmd_ = co.tau;
    } else {
      tau_cmd_.setZero();
    }
    (void)allocator_.step(tau_cmd_, alloc);
    for (std::size_t k = 0; k < plant_.thruster_count(); ++k) {
      plant_.set_thruster_demand(
          k, plant::ThrusterDemand{alloc.commands[k].thrust_N, alloc.commands[k].direction_rad});
    }

    smp.eta_hat = out_.eta;
    smp.nu_hat = out_.nu;
    smp.bias_ned = out_.bias_ned;
    smp.tau_wind_hat = out_.tau_wind;
    smp.tau_cmd = tau_cmd_;
    smp.dead_reckoning = out_.dead_reckoning;
    smp.position_measured = out_.position_measured;
    smp.innovation_held = out_.position_held;
    smp.position_alarm = out_.position_alarm;
    smp.heading_alarm = out_.heading_alarm;
    samples_.push_back(smp);
  }
}

std::vector<double> zero_phase_lowpass(const std::vector<double>& x, double dt_s,
                                       double cutoff_rad_s) {
  // Bilinear transform of H(s) = wc^2 / (s^2 + sqrt(2) wc s + wc^2) with pre-warping.
  const double k = std::tan(0.5 * cutoff_rad_s * dt_s);
  const double norm = 1.0 / (1.0 + std::numbers::sqrt2 * k + k * k);
  const double b0 = k * k * norm;
  const double b1 = 2.0 * b0;
  const double a1 = 2.0 * (k * k - 1.0) * norm;
  const double a2 = (1.0 - std::numbers::sqrt2 * k + k * k) * norm;
  auto pass = [&](std::vector<double> v) {
    double x1 = v.empty() ? 0.0 : v.front();
    double x2 = x1;
    double y1 = x1;
    double y2 = x1;
    for (double& s : v) {
      const double y = b0 * s + b1 * x1 + b0 * x2 - a1 * y1 - a2 * y2;
      x2 = x1;
      x1 = s;
      y2 = y1;
      y1 = y;
      s = y;
    }
    return v;
  };
  std::vector<double> f = pass(x);
  std::vector<double> r(f.rbegin(), f.rend());
  r = pass(r);
  return std::vector<double>(r.rbegin(), r.rend());
}

double band_power(const std::vector<double>& x, double dt_s, double w_lo, double w_hi) {
  const std::size_t n = x.size();
  double mean = 0.0;
  for (double v : x) {
    mean += v;
  }
  mean /= static_cast<double>(n);
  const double span = static_cast<double>(n) * dt_s;
  const double dw = 2.0 * std::numbers::pi / span;
  double power = 0.0;
  for (auto m = static_cast<std::size_t>(std::ceil(w_lo / dw)); static_cast<double>(m) * dw <= w_hi;
       ++m) {
    const double w = static_cast<double>(m) * dw;
    double re = 0.0;
    double im = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double hann = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * static_cast<double>(i) /
                                               static_cast<double>(n - 1));
      const double v = (x[i] - mean) * hann;
      const double ph = w * static_cast<double>(i) * dt_s;
      re += v * std::cos(ph);
      im -= v * std::sin(ph);
    }
    power += re * re + im * im;
  }
  return power;
}

}  // namespace dp::estimation::plant_test
