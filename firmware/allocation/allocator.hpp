// Thrust allocation: generalised demand tau = [X_N, Y_N, N_Nm] (body frame) -> per-thruster
// thrust and direction, every control period. Method, equations and policies: README.md.
//
// - Minimum-power (quadratic proxy w_i T_i^2, w_i = P_i / Tmax_i^2) weighted solution with box
//   limits, exact (relative residual < attainable_relative_residual) whenever the demand is
//   attainable within this period's limits (power_qp.hpp).
// - Azimuths: extended-thrust formulation in a local frame rotated to the present angle
//   (radial/tangential components, Sordalen 1997; Fossen 2021 Sec. 11.2), boxed so that one
//   period's slew, thrust rate and forbidden sectors hold; the command is then projected back
//   onto (thrust, angle) and clamped, so limits hold exactly.
// - Unattainable demand: heading first (residual weights 1/eps, yaw eps 1000x smaller than
//   surge/sway on Table-3-normalised rows), then surge and sway equally.
// - A thruster marked unavailable is commanded to 0 N in the same step() and removed from the
//   problem (rate limit not applied to a stop of a failed unit).
// - Consequence analysis: each step analyses ceil(n * period / consequence_period) single-
//   failure cases round-robin, so every case is refreshed at least once per consequence_period.
//   The case of a unit in a failure group (ThrusterConfig::failure_group: one switchboard or
//   bus segment) loses the whole group: the worst-case failure, not the unit alone.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/allocation/power_qp.hpp"
#include "firmware/allocation/thruster_config.hpp"
#include "hal/base/event_counter.hpp"
#include "hal/base/status.hpp"

namespace dp::allocation {

/// One thruster's command in physical units. DpNode turns it into app::ThrusterCommand, the
/// bus frame's ratio of rated thrust.
struct ThrusterForceCommand {
  double thrust_N{0.0};
  double direction_rad{0.0};  ///< azimuths: commanded angle in (-pi, pi]; fixed: config angle
};

struct AllocationOutput {
  std::array<ThrusterForceCommand, kMaxThrusters> commands{};
  Vector3 achieved{Vector3::Zero()};  ///< tau produced by the commands, body frame
  double relative_residual{0.0};      ///< |S (tau - achieved)| / |S tau|, S = normalisation^-1
  bool attainable{false};             ///< relative_residual < attainable_relative_residual
  int iterations{0};                  ///< Newton iterations of this step's solve
};

/// A steady-state allocation (no rate or slew limits, azimuths turned to their best angles): what
/// the layout can hold for a constant demand (consequence analysis, capability analysis).
struct SteadyStateAllocation {
  std::array<ThrusterForceCommand, kMaxThrusters> commands{};  ///< 0 N for units not used
  Vector3 achieved{Vector3::Zero()};  ///< tau produced by the commands, body frame
  double relative_residual{0.0};      ///< |S (tau - achieved)| / max(|S tau|, 1e-9)
};

struct AllocatorCounters {
  EventCounter rejected_demands;      ///< non-finite tau: previous commands held
  EventCounter unattainable_steps;    ///< priority policy applied
  EventCounter iteration_limit;       ///< solve stopped at max_iterations (output still admissible)
  EventCounter thruster_removals;     ///< available -> unavailable transitions
  EventCounter consequence_alarms;    ///< consequence alarm raised (rising edges)
  EventCounter consequence_failures;  ///< single-failure cases found unattainable
  EventCounter azimuth_held_steps;    ///< steps in which a barely used azimuth kept its angle
  EventCounter azimuth_hold_refused;  ///< steps in which holding one would have cost attainability
};

class ThrustAllocator {
 public:
  /// Validates the config (counts, finite values, limits ordered, azimuth min thrust 0, slew
  /// > 0, sectors inside [-pi, pi] of width < 2 pi, initial azimuth angles outside their
  /// sectors, consequence period reachable) and resets all state. On failure nothing changes
  /// and kInvalidArgument is returned. O(n).
  [[nodiscard]] Status init(const AllocatorConfig& config) noexcept;

  /// Marks a thruster failed/deselected (false) or available (true). Takes effect in the next
  /// step(): the unit is commanded to 0 N and leaves the problem. O(1).
  [[nodiscard]] Status set_available(std::size_t index, bool available) noexcept;

  /// One control period: allocates tau_N (body frame). Non-finite input: commands held, counted,
  /// kNotFinite. O(max_iterations * n) for the allocation plus O(cases_per_step *
  /// (1 + kConsequenceRetries) * kConsequenceSolves * max_iterations * n) for the consequence
  /// analysis (the retries only for a case found short).
  [[nodiscard]] Status step(const Vector3& tau, AllocationOutput& out) noexcept;
  /// Makes thruster `index`'s present thrust and (azimuths) angle the given ones, as if this
  /// allocator had commanded them: the next step() starts there. A redundant pair's standby
  /// seeds its allocator with the active one's commands, so that its first command after a
  /// takeover continues them (the azimuth hold's angles depend on the path). Thrust clamped to
  /// the unit's limits; an angle inside a forbidden sector is not taken. kInvalidArgument for
  /// an index beyond the thrusters or a non-finite value. O(sectors).
  [[nodiscard]] Status seed(std::size_t index, double thrust_N, double angle_rad) noexcept;

  /// Steady-state capability for a demand (no rate/slew limits, azimuths at their best angles)
  /// with thruster `excluded` removed (kMaxThrusters = none). Returns the relative residual.
  /// O(kConsequenceSolves * max_iterations * n).
  [[nodiscard]] double steady_state_residual(const Vector3& tau,
                                             std::size_t excluded) const noexcept;

  /// The same solve with every thruster marked in `excluded` removed (a failure group), giving
  /// the commands too. The azimuths start from their present angles.
  /// O(kConsequenceSolves * max_iterations * n).
  [[nodiscard]] SteadyStateAllocation steady_state(
      const Vector3& tau, const std::array<bool, kMaxThrusters>& excluded) const noexcept;

  /// The same from given azimuth start angles (index i used for azimuths only; a start inside a
  /// forbidden sector is moved out by the first solve's window). The refinement is local (up
  /// to 180 deg from the start), so a capability analysis tries several starts.
  /// O(kConsequenceSolves * max_iterations * n).
  [[nodiscard]] SteadyStateAllocation steady_state_from(
      const Vector3& tau, const std::array<bool, kMaxThrusters>& excluded,
      const std::array<double, kMaxThrusters>& start_angle_rad) const noexcept;

  [[nodiscard]] bool consequence_alarm() const noexcept { return consequence_alarm_; }
  /// True once every single-failure case has been analysed for the present demand's sweep.
  [[nodiscard]] bool consequence_sweep_complete() const noexcept { return sweep_complete_; }
  [[nodiscard]] bool case_attainable(std::size_t index) const noexcept {
    return index < count_ && case_ok_[index];
  }
  [[nodiscard]] std::size_t cases_per_step() const noexcept { return cases_per_step_; }
  [[nodiscard]] bool available(std::size_t index) const noexcept {
    return index < count_ && available_[index];
  }
  /// Generalised force (surge N, sway N, yaw N m about the body origin) of thruster i producing
  /// thrust_N along angle_rad (body frame, from x towards starboard). i < thruster count. O(1).
  [[nodiscard]] Vector3 force_of(std::size_t i, double thrust_N, double angle_rad) const noexcept;
  [[nodiscard]] const AllocatorCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const AllocatorConfig& config() const noexcept { return config_; }
  [[nodiscard]] bool initialised() const noexcept { return initialised_; }

  /// Number of refinement solves per steady-state (consequence) case.
  static constexpr int kConsequenceSolves = 6;
  /// Start-angle retries of a consequence case found short from the present angles while an
  /// azimuth it keeps idles (the azimuths all started at s * 2 pi / kConsequenceRetries).
  static constexpr std::size_t kConsequenceRetries = 3;

 private:
  struct Layout {
    std::array<std::size_t, kMaxThrusters> first_var{};
    std::array<std::size_t, kMaxThrusters> var_count{};
  };
  /// Builds the problem for the given angles; per_period = true applies rate/slew/sector limits
  /// around the previous command, false gives steady-state limits with the given angle step.
  void build(const Vector3& tau_scaled, const std::array<double, kMaxThrusters>& angle_rad,
             const std::array<double, kMaxThrusters>& thrust_prev_N,
             const std::array<bool, kMaxThrusters>& use, bool per_period, double steady_step_rad,
             PowerQpProblem& p, std::array<double, kMaxThrusters>& dlo,
             std::array<double, kMaxThrusters>& dhi) const noexcept;
  /// Angle increment window [dlo, dhi] within +-max_step that avoids the forbidden sectors.
  void angle_window(std::size_t i, double angle_rad, double max_step_rad, double& dlo,
                    double& dhi) const noexcept;
  void run_consequence(const Vector3& tau) noexcept;
  void hold_idle_azimuths(PowerQpProblem& p, PowerQpResult& r,
                          std::array<double, kMaxThrusters>& dlo,
                          std::array<double, kMaxThrusters>& dhi) noexcept;

  AllocatorConfig config_{};
  std::size_t count_{0};
  Layout layout_{};
  std::array<double, kMaxThrusters> thrust_N_{};
  std::array<double, kMaxThrusters> angle_rad_{};
  std::array<bool, kMaxThrusters> available_{};
  std::array<bool, kMaxThrusters> case_ok_{};
  std::array<double, kMaxThrusters> weight_{};  ///< normalised power weight per thruster
  std::size_t next_case_{0};
  std::size_t cases_done_{0};
  std::size_t cases_per_step_{1};
  bool sweep_complete_{false};
  bool consequence_alarm_{false};
  bool initialised_{false};
  AllocatorCounters counters_{};
};

}  // namespace dp::allocation
