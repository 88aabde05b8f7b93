// Plant-in-the-loop harness for the firmware estimator: the sim_host 6-DOF plant in-process
// (paper environment condition 1 from sim_host/data/scenarios/paper_condition1_fixed_thrust.toml,
// the shared thruster layout, the default sensor suite) closed by the firmware Estimator, the
// firmware PID (firmware/config/vessels/paper_ship_76m/pid.json) and the firmware ThrustAllocator.
//
// One control period (0.1 s):
//   plant.step(0.1) with the previous thruster demands
//   -> EstimatorInput from plant.sensor_samples() (GNSS 1 Hz, gyros, rate of turn, MRU 10 Hz,
//      anemometer 1 Hz held for 3 s), thrust = the generalised force of the thruster feedback
//      computed with the allocator's geometry (what the firmware knows)
//   -> fault hook (mutates the input between the plant's samples and the estimator)
//   -> Estimator::step
//   -> PID on the estimate (use_filter) or on the raw measured motion (truth eta, nu including
//      the wave-frequency motion, noise-free: the most favourable raw feedback), always with the
//      estimator's tau_env and mu_hat feed-forward
//   -> ThrustAllocator::step -> plant demands (index k == plant thruster k)
// Frames: the plant's and the estimator's NED share the origin (the estimator's origin is the
// plant's datum, checked by data_agreement_test); truth loads are body [X Y Z K M N].
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "firmware/allocation/allocator.hpp"
#include "firmware/control/pid_controller.hpp"
#include "firmware/estimation/estimator.hpp"
#include "sim_host/plant/plant.hpp"

namespace dp::estimation::plant_test {

inline constexpr double kPeriodS = 0.1;

/// Fault injection between the plant's samples and the estimator: (time s, input).
using FaultHook = std::function<void(double, EstimatorInput&)>;

struct LoopOptions {
  bool use_filter{true};     ///< controller on the estimate (true) or on raw measurements
  bool gusts{false};         ///< false: wind held constant (NORSOK gusts off)
  bool no_waves{false};      ///< true: sea state off (wind and current only)
  bool anemometer{true};     ///< wind feed-forward from the anemometer
  double heading_deg{30.0};  ///< station-keeping heading (the paper's target heading)
  std::uint64_t seed{1};
  FaultHook fault{};
  std::function<void(EstimatorConfig&)> configure{};  ///< edits the paper config before init
};

/// One period's record.
struct Sample {
  double t_s{0.0};
  Vector3 eta_true{Vector3::Zero()};      ///< total motion of the CO, NED [m m rad]
  Vector3 nu_true{Vector3::Zero()};       ///< total body velocity [m/s m/s rad/s]
  Vector3 env_body{Vector3::Zero()};      ///< applied environmental load, body [X Y N]
  Vector3 wave1_body{Vector3::Zero()};    ///< its first-order wave part (zero-mean), body
  Vector3 thrust_body{Vector3::Zero()};   ///< thrusters' load on the hull (plant truth), body
  Vector3 memory_body{Vector3::Zero()};   ///< fluid memory mu (plant truth), body
  Vector3 damping_body{Vector3::Zero()};  ///< hull damping D(nu) nu at the absolute velocity
  Vector3 eta_hat{Vector3::Zero()};       ///< estimator outputs
  Vector3 nu_hat{Vector3::Zero()};
  Vector3 bias_ned{Vector3::Zero()};
  Vector3 tau_wind_hat{Vector3::Zero()};  ///< body
  Vector3 tau_cmd{Vector3::Zero()};       ///< controller output, body
  bool dead_reckoning{false};
  bool position_measured{false};  ///< a fix entered the observer this period
  bool innovation_held{false};    ///< no fix: the last innovation was injected
  std::array<bool, kMaxReferences> position_alarm{};
  std::array<bool, kMaxReferences> heading_alarm{};
};

class PlantLoop {
 public:
  explicit PlantLoop(const LoopOptions& options);

  /// Runs until t_end_s (plant time), appending one Sample per period.
  void run_until(double t_end_s);

  [[nodiscard]] const std::vector<Sample>& samples() const { return samples_; }
  [[nodiscard]] const Estimator& estimator() const { return estimator_; }
  [[nodiscard]] const plant::Plant& plant() const { return plant_; }
  [[nodiscard]] const EstimatorConfig& estimator_config() const { return est_cfg_; }
  [[nodiscard]] int estimator_failures() const { return estimator_failures_; }

 private:
  void build_input(EstimatorInput& in);
  [[nodiscard]] Vector3 environment_load_body() const;

  LoopOptions opt_;
  plant::Plant plant_;
  EstimatorConfig est_cfg_{};
  Estimator estimator_{};
  allocation::AllocatorConfig alloc_cfg_{};
  allocation::ThrustAllocator allocator_{};
  control::PidController pid_{};
  Vector3 setpoint_{Vector3::Zero()};
  Vector3 tau_cmd_{Vector3::Zero()};
  EstimatorOutput out_{};
  double wind_time_s_{-1.0e9};
  double wind_speed_{0.0};
  double wind_angle_{0.0};
  double roll_{0.0};
  double pitch_{0.0};
  bool attitude_{false};
  double rot_{0.0};
  bool rot_valid_{false};
  int estimator_failures_{0};
  std::vector<Sample> samples_;
};

/// Zero-phase low-pass (2nd-order Butterworth, forward and backward) of one column of a series,
/// for the low-frequency truth. O(n).
[[nodiscard]] std::vector<double> zero_phase_lowpass(const std::vector<double>& x, double dt_s,
                                                     double cutoff_rad_s);

/// Power of x (mean removed, Hann window) in the band [w_lo, w_hi] rad/s by a direct DFT on the
/// bins of the record. O(n * bins).
[[nodiscard]] double band_power(const std::vector<double>& x, double dt_s, double w_lo,
                                double w_hi);

}  // namespace dp::estimation::plant_test
