#include "sim_host/plant/plant.hpp"

#include <array>
#include <cmath>
#include <utility>

#include "sim_host/plant/kinematics/euler_kinematics.hpp"

namespace dp::plant {
namespace {

// Independent engines per environment process, derived from the one scenario seed.
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t salt) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(salt)};
  std::array<std::uint32_t, 2> out{};
  seq.generate(out.begin(), out.end());
  return (static_cast<std::uint64_t>(out[0]) << 32) | out[1];
}

}  // namespace

Plant::Plant(PlantConfig config)
    : config_(std::move(config)),
      dynamics_(config_.vessel),
      wind_(config_.environment.wind, derive_seed(config_.seed, 1)),
      waves_(config_.environment.sea, &config_.vessel, derive_seed(config_.seed, 2)),
      current_(config_.environment.current, derive_seed(config_.seed, 3)),
      sensors_(config_.sensors, derive_seed(config_.seed, 4)) {
  for (const auto& spec : config_.thrusters) {
    thrusters_.emplace_back(spec);
  }
  const auto n = dynamics_.state_size();
  state_ = Eigen::VectorXd::Zero(n);
  k1_ = k2_ = k3_ = k4_ = tmp_ = Eigen::VectorXd::Zero(n);
  reset_state(config_.initial);
  samples_.gnss.reserve(16);
  samples_.gyro.reserve(16);
  samples_.rate_of_turn.reserve(16);
  samples_.mru.reserve(16);
  samples_.anemometer.reserve(16);
}

void Plant::reset_state(const InitialState& initial) {
  state_.setZero();
  state_.segment<6>(kEtaOffset) = initial.eta;
  state_.segment<6>(kNuOffset) = initial.nu;
  unwrapped_heading_ = initial.eta[kYaw];
  lf_pose_ = Vector3(initial.eta[kSurge], initial.eta[kSway], initial.eta[kYaw]);
  // rotation_zyx, not eta_rate: the latter throws at theta = +-90 deg, which step() reports.
  const Vector3 v_ned = rotation_zyx(initial.eta.tail<3>()) * initial.nu.head<3>();
  lf_pose_rate_ = Vector3(v_ned[0], v_ned[1], initial.nu[kYaw]);
  lf_nu_ = Vector3(initial.nu[kSurge], initial.nu[kSway], initial.nu[kYaw]);
  lf_nu_rate_.setZero();
  truth_dirty_ = true;
}

void Plant::advance_low_frequency_filter(double h) {
  // Critically damped 2nd-order low-pass x'' = w^2 (u - x) - 2 w x' (semi-implicit Euler; w h is
  // about 0.005), on the pose and on the body velocity.
  const double w = config_.low_frequency_filter_rad_s;
  const double psi = state_[kEtaOffset + kYaw];
  unwrapped_heading_ += std::remainder(psi - unwrapped_heading_, 2.0 * kPi);
  const Vector3 pose(state_[kEtaOffset + kSurge], state_[kEtaOffset + kSway], unwrapped_heading_);
  const Vector3 nu(state_[kNuOffset + kSurge], state_[kNuOffset + kSway], state_[kNuOffset + kYaw]);
  lf_pose_rate_ += h * (w * w * (pose - lf_pose_) - 2.0 * w * lf_pose_rate_);
  lf_pose_ += h * lf_pose_rate_;
  lf_nu_rate_ += h * (w * w * (nu - lf_nu_) - 2.0 * w * lf_nu_rate_);
  lf_nu_ += h * lf_nu_rate_;
}

void Plant::fill_low_frequency_inputs(const Vector3& current, const Vector3& wind,
                                      StageInputs& in) const {
  in.low_frequency_viscous = config_.low_frequency_viscous_loads;
  if (!in.low_frequency_viscous) {
    return;
  }
  const double c = std::cos(lf_pose_[2]), s = std::sin(lf_pose_[2]);
  const auto to_body = [&](const Vector3& v) {
    return Vector3(c * v[0] + s * v[1], -s * v[0] + c * v[1], 0.0);
  };
  const Vector3 v_lf = to_body(Vector3(lf_pose_rate_[0], lf_pose_rate_[1], 0.0));
  in.lf_velocity_body = Vector3(v_lf[0], v_lf[1], lf_pose_rate_[2]);
  in.lf_current_body = to_body(current);
  in.lf_wind_body = to_body(wind);
  in.lowpass_nu = lf_nu_;
}

void Plant::set_thruster_demand(std::size_t index, const ThrusterDemand& demand) {
  thrusters_.at(index).set_demand(demand);
}

bool Plant::set_thruster_demands(std::span<const ThrusterDemand> demands) {
  if (demands.size() != thrusters_.size()) {
    return false;
  }
  for (std::size_t k = 0; k < demands.size(); ++k) {
    thrusters_[k].set_demand(demands[k]);
  }
  return true;
}

void Plant::set_thruster_fault(std::size_t index, ThrusterFault fault, double stuck_thrust_N) {
  thrusters_.at(index).set_fault(fault, stuck_thrust_N);
}

std::vector<ThrusterFeedback> Plant::thruster_feedback() const {
  std::vector<ThrusterFeedback> out;
  out.reserve(thrusters_.size());
  for (const auto& t : thrusters_) {
    out.push_back(t.feedback());
  }
  return out;
}

StepResult Plant::step(double dt) {
  samples_.clear();
  if (!fault_.empty()) {
    return {false, fault_};
  }
  if (!(dt > 0.0)) {
    return {false, "step: dt must be positive"};
  }
  const double h_max = config_.step_s;
  const int n = static_cast<int>(std::ceil(dt / h_max - 1e-9));
  const double h = dt / n;
  try {
    for (int k = 0; k < n; ++k) {
      substep(h);
      sensors_.sample(time_s_, state_.segment<6>(kEtaOffset), state_.segment<6>(kNuOffset), wind_,
                      samples_);
    }
  } catch (const SingularAttitudeError& e) {
    fault_ = std::string("plant stopped at t = ") + std::to_string(time_s_) + " s: " + e.what();
    return {false, fault_};
  }
  truth_dirty_ = true;
  return {};
}

void Plant::substep(double h) {
  // Inputs held over the step (zero-order hold): thrust, current, wind at 10 m; wave loads are
  // evaluated at the start, middle and end of the step for the RK4 stages.
  thrusters_N_.setZero();
  for (auto& t : thrusters_) {
    t.advance(h, time_s_ + h);
    thrusters_N_ += t.generalised_force();
  }
  current_.advance(h);
  const Vector3 current = current_.velocity_ned();
  const Vector3 wind = wind_.velocity_ned(time_s_, 10.0);
  const bool lf = config_.wave_loads_at_low_frequency_pose || config_.low_frequency_viscous_loads;
  if (lf) {
    advance_low_frequency_filter(h);
  }
  if (config_.wave_loads_at_low_frequency_pose) {
    waves_.step_loads(time_s_, h, lf_pose_[0], lf_pose_[1], lf_pose_[2], wave_loads_);
  } else {
    waves_.step_loads(time_s_, h, state_[kEtaOffset + kSurge], state_[kEtaOffset + kSway],
                      state_[kEtaOffset + kYaw], wave_loads_);
  }
  for (std::size_t s = 0; s < 3; ++s) {
    fill_low_frequency_inputs(current, wind, stage_[s]);
    stage_[s].tau_N =
        thrusters_N_ + external_N_ + wave_loads_.first_order_N[s] + wave_loads_.drift_N[s];
    stage_[s].current_ned_m_s = current;
    stage_[s].wind_ned_m_s = wind;
    stage_[s].wind_loads = config_.environment.wind.mean_speed_m_s > 0.0;
  }
  dynamics_.derivative(state_, stage_[0], k1_);
  tmp_ = state_ + 0.5 * h * k1_;
  dynamics_.derivative(tmp_, stage_[1], k2_);
  tmp_ = state_ + 0.5 * h * k2_;
  dynamics_.derivative(tmp_, stage_[1], k3_);
  tmp_ = state_ + h * k3_;
  dynamics_.derivative(tmp_, stage_[2], k4_);
  state_ += (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
  time_s_ += h;
}

const VesselTruth& Plant::truth() const {
  if (truth_dirty_) {
    update_truth();
  }
  return truth_;
}

void Plant::update_truth() const {
  VesselTruth& t = truth_;
  t.time_s = time_s_;
  t.eta = state_.segment<6>(kEtaOffset);
  t.nu = state_.segment<6>(kNuOffset);
  t.tau_thrusters_N = thrusters_N_;
  t.tau_external_N = external_N_;
  t.tau_wave_first_order_N = wave_loads_.first_order_N[2];
  t.tau_wave_drift_N = wave_loads_.drift_N[2];
  t.current_ned_m_s = current_.velocity_ned();
  t.wind_ned_m_s = wind_.velocity_ned(time_s_, 10.0);
  t.wave_elevation_m = waves_.elevation_m(time_s_, t.eta[kSurge], t.eta[kSway]);
  StageInputs in;
  in.tau_N = t.tau_thrusters_N + t.tau_external_N + t.tau_wave_first_order_N + t.tau_wave_drift_N;
  in.current_ned_m_s = t.current_ned_m_s;
  in.wind_ned_m_s = t.wind_ned_m_s;
  in.wind_loads = config_.environment.wind.mean_speed_m_s > 0.0;
  fill_low_frequency_inputs(t.current_ned_m_s, t.wind_ned_m_s, in);
  DynamicsTerms terms;
  Eigen::VectorXd ds(state_.size());
  try {
    dynamics_.derivative(state_, in, ds, &terms);
  } catch (const SingularAttitudeError&) {
    // Truth stays as far as it is known; step() reports the error.
  }
  t.nu_r = terms.nu_r;
  t.memory_N = terms.memory_N;
  t.damping_N = terms.damping_N;
  t.tau_wind_N = terms.wind_N;
  truth_dirty_ = false;
}

}  // namespace dp::plant
