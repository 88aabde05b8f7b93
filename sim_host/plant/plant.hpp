// The simulated vessel: 6-DOF unified model with fluid memory, wind, waves, current, thrusters
// and sensors behind one stepping interface, so the firmware's SIL loop can drive it in-process
// and a HIL plant process can wrap it on CAN:
//   set_thruster_demand(...)  ->  step(dt)  ->  truth(), sensor_samples(), thruster_feedback()
// Fixed-step RK4 with a default step of 0.05 s (20 Hz): an order of magnitude below the
// shortest wave period in the default band (3.5 w_p, about 2.6 s for Tp = 9 s) and the fastest
// fluid-memory pole (|lambda| h < 0.2, RK4 stable to 2.8), so the step is accuracy-, not
// stability-limited. Runs are deterministic for a given seed.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "sim_host/plant/core/types.hpp"
#include "sim_host/plant/dynamics/vessel_dynamics.hpp"
#include "sim_host/plant/environment/current_field.hpp"
#include "sim_host/plant/environment/wave_field.hpp"
#include "sim_host/plant/environment/wind_field.hpp"
#include "sim_host/plant/sensors/sensor_config.hpp"
#include "sim_host/plant/sensors/sensor_samples.hpp"
#include "sim_host/plant/sensors/sensor_suite.hpp"
#include "sim_host/plant/thrusters/thruster.hpp"
#include "sim_host/plant/vessel/vessel_model.hpp"

namespace dp::plant {

inline constexpr double kDefaultStepS = 0.05;

struct EnvironmentConditions {
  WindConditions wind;
  SeaState sea;
  CurrentConditions current;
};

struct InitialState {
  Vector6 eta = Vector6::Zero();  // [north east down roll pitch yaw], m and rad
  Vector6 nu = Vector6::Zero();   // body velocities, m/s and rad/s
};

struct PlantConfig {
  VesselModel vessel;
  std::vector<ThrusterSpec> thrusters;
  SensorSuiteConfig sensors;
  EnvironmentConditions environment;
  InitialState initial;
  double step_s = kDefaultStepS;
  std::uint64_t seed = 1;
  // Two-time-scale options (default on since issue 12's re-measurement; a scenario's
  // [simulation] two_time_scale = false turns both off): the wave-frequency (WF) motion is a
  // linear response superposed on the low-frequency (LF) motion, so second-order effects of the
  // WF motion are left to the drift table instead of arising again from the time-domain products.
  // LF pose / velocity = the state through a critically damped 2nd-order low-pass at
  // low_frequency_filter_rad_s (|H| = 1 / (1 + (w / wf)^2): 1/26 at 0.5 rad/s for 0.1 rad/s).
  // - wave_loads_at_low_frequency_pose: first-order and drift wave loads evaluated at the LF
  //   (north, east, heading) rather than at the instantaneous pose.
  // - low_frequency_viscous_loads: surge/sway/yaw quadratic damping and cross-flow drag and
  //   the wind load on the LF relative velocity (horizontal, LF heading); the linear damping of
  //   surge/sway/yaw on the LF velocity plus the high-passed body velocity.
  bool wave_loads_at_low_frequency_pose = true;
  bool low_frequency_viscous_loads = true;
  double low_frequency_filter_rad_s = 0.1;
};

// Ground truth after a step, with the generalised forces that act on the hull.
struct VesselTruth {
  double time_s = 0.0;
  Vector6 eta = Vector6::Zero();
  Vector6 nu = Vector6::Zero();
  Vector6 nu_r = Vector6::Zero();
  Vector6 tau_thrusters_N = Vector6::Zero();
  Vector6 tau_external_N = Vector6::Zero();
  Vector6 tau_wind_N = Vector6::Zero();
  Vector6 tau_wave_first_order_N = Vector6::Zero();
  Vector6 tau_wave_drift_N = Vector6::Zero();
  Vector6 memory_N = Vector6::Zero();
  Vector6 damping_N = Vector6::Zero();  // the damping force the step applies (D(nu_r) nu_r)
  Vector3 current_ned_m_s = Vector3::Zero();
  Vector3 wind_ned_m_s = Vector3::Zero();  // at 10 m
  double wave_elevation_m = 0.0;           // at the CO
};

struct StepResult {
  bool ok = true;
  std::string error;
};

class Plant {
 public:
  explicit Plant(PlantConfig config);

  // Advances by dt in sub-steps no longer than the configured step. After an error (theta at
  // +-90 deg) the plant stays faulted and refuses further steps.
  StepResult step(double dt_s);

  std::size_t thruster_count() const { return thrusters_.size(); }
  const Thruster& thruster(std::size_t index) const { return thrusters_.at(index); }
  void set_thruster_demand(std::size_t index, const ThrusterDemand& demand);
  // One demand per thruster, in layout order; returns false on a size mismatch.
  bool set_thruster_demands(std::span<const ThrusterDemand> demands);
  // stuck_thrust_N: see Thruster::set_fault.
  void set_thruster_fault(std::size_t index, ThrusterFault fault, double stuck_thrust_N = kNaN);
  std::vector<ThrusterFeedback> thruster_feedback() const;

  // A generalised force added to the thrusters' (ideal actuators, tests, external loads).
  void set_external_force(const Vector6& tau_N) { external_N_ = tau_N; }

  const VesselTruth& truth() const;
  // Samples produced during the last step() call.
  const SensorSamples& sensor_samples() const { return samples_; }

  double time_s() const { return time_s_; }
  const PlantConfig& config() const { return config_; }
  const VesselDynamics& dynamics() const { return dynamics_; }
  const WaveField& waves() const { return waves_; }
  const Eigen::VectorXd& state() const { return state_; }
  // Resets the memory and velocity states (e.g. for a test); eta and nu in body frame.
  void reset_state(const InitialState& initial);

 private:
  void substep(double h);
  void update_truth() const;
  void advance_low_frequency_filter(double h);
  void fill_low_frequency_inputs(const Vector3& current, const Vector3& wind,
                                 StageInputs& in) const;

  PlantConfig config_;
  VesselDynamics dynamics_;
  WindField wind_;
  WaveField waves_;
  CurrentField current_;
  SensorSuite sensors_;
  std::vector<Thruster> thrusters_;
  Vector6 external_N_ = Vector6::Zero();
  Vector6 thrusters_N_ = Vector6::Zero();
  // LF filter (two-time-scale options): [north east heading(unwrapped)] and its rate, and the
  // low-passed body velocity [u v r] and its rate.
  Vector3 lf_pose_ = Vector3::Zero(), lf_pose_rate_ = Vector3::Zero();
  Vector3 lf_nu_ = Vector3::Zero(), lf_nu_rate_ = Vector3::Zero();
  double unwrapped_heading_ = 0.0;

  Eigen::VectorXd state_, k1_, k2_, k3_, k4_, tmp_;
  double time_s_ = 0.0;
  WaveStepLoads wave_loads_;
  std::array<StageInputs, 3> stage_{};
  SensorSamples samples_;
  std::string fault_;

  mutable VesselTruth truth_;
  mutable bool truth_dirty_ = true;
};

}  // namespace dp::plant
