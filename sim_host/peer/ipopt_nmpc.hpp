// Numerical NMPC peer (issue 8, comparison item d): the same 3-DOF control model as the firmware
// (firmware/control/control_model.hpp: eta_dot = R(psi) nu, M nu_dot + D nu = u; the control
// model has no Coriolis term, C(nu) = 0) with the thrust box |tau_i| <= limit_i, solved on the
// host by IPOPT (Debian coinor-libipopt-dev, MUMPS) with multiple shooting: one RK4 integration
// per shooting interval (optionally sub-stepped), exact first and second derivatives by
// second-order forward-mode AD (jet2.hpp; no finite differences), warm start from the previous
// solution (inputs shifted by dt, states re-simulated from the new measurement).
//
// Decision variables: input blocks v_b (scaled by the limits) and the states x_1..x_K at the
// interval ends (x_0 = the measured state); constraints x_{k+1} = RK4(x_k, u_b(k)).
// Cost (both kinds):
//   J = 1/2 e_K^T P e_K + 1/2 nu_K^T P_v nu_K + sum_k int_k [1/2 e^T Q e + 1/2 u^T R u] dt,
//   e = eta - eta_d (heading error wrapped to (-pi, pi] at the start, continuous over the
//   horizon), u the model input (tau_total); the thrust is tau = u + mu_hat - tau_env_hat
//   (paper eq. 49) and the box is imposed on tau, i.e. on u shifted by the feed-forward.
//
// Kinds (`make_ipopt_controller`):
//   kPaperCost   "ipopt_paper_cost":   the paper's own problem (eq. 20 with the integrand typo
//                fixed, eq. 24): one input held constant over T, P = lambda1 W, Q = lambda2 W,
//                R = lambda3 I, P_v = 0, from the firmware's NmpcParams (nmpc_paper.json);
//                K = 15 intervals. The gap to the firmware's analytic law measures the Taylor
//                approximation and the clipping.
//   kLongHorizon "ipopt_long_horizon": piecewise-constant inputs on 30 intervals over 60 s,
//                stage cost = the common closed-loop cost of sim_host/scenarios/README.md
//                (Q = diag(1, 1, (180/pi)^2), R = 100 / limit^2 on the thrust tau), terminal
//                P = 20 s * Q and P_v on the velocities; the feed-forward low-passed (20 s) and
//                a disturbance observer (30 s) for the force the model misses (integral action;
//                long_horizon_params(), why: README.md, issue 12).
//
// step(in, dt, out): out.u_law = the optimal first input u, out.tau = u + ff (clipped to the box
// against round-off), ff = mu_hat - tau_env_hat (paper kind; eq. 49) or, long-horizon kind, its
// low-pass minus the disturbance estimate, out.saturated = a bound is active. Solver failure
// (IPOPT status other than solved / solved to acceptable level), non-finite input or a
// non-finite result: zero demand, a non-ok Status (kTimeout: iteration or time limit,
// kNotFinite: anything else) and the warm start is dropped. Statistics per step (IPOPT
// iterations and status, wall time of the solve measured with std::chrono::steady_clock) in
// last_stats(); all solve times in solve_times_s(), median/p99 in summary().
//
// How to call (SIL, dp-sim choice "ipopt_paper_cost" / "ipopt_long_horizon"; CMake: link
// dp_ipopt_peer; nmpc_params = the firmware's paper settings, e.g. dp::tools::load_nmpc_config
// of nmpc_paper.json: T, lambdas and output_weight are used, the mode and order are not):
//   auto ctl = dp::peer::make_ipopt_controller(dp::peer::parse_ipopt_kind("ipopt_paper_cost"),
//                                              model, nmpc_params, limits);  // throws if invalid
//   dp::control::Controller& c = *ctl;                   // or keep the IpoptNmpc for stats
//   Status st = c.step(in, 0.1, out);  ...  ctl->summary().median_solve_s
// Host code: allocates, throws std::invalid_argument from the constructor/factory; step() is
// noexcept (not real-time: one IPOPT solve, ~5-50 ms here; measured numbers in README.md).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "firmware/control/control_model.hpp"
#include "firmware/control/controller.hpp"
#include "firmware/control/nmpc_controller.hpp"

namespace dp::peer {

enum class IpoptNmpcKind : std::uint8_t {
  kPaperCost,    ///< "ipopt_paper_cost": eq. (20), one constant input over T
  kLongHorizon,  ///< "ipopt_long_horizon": piecewise-constant inputs, long horizon
};

/// "ipopt_paper_cost" | "ipopt_long_horizon" (also "paper_cost" | "long_horizon"); throws
/// std::invalid_argument naming the accepted values otherwise.
[[nodiscard]] IpoptNmpcKind parse_ipopt_kind(std::string_view name);
[[nodiscard]] const char* to_string(IpoptNmpcKind kind) noexcept;

struct IpoptNmpcParams {
  double horizon_s{9.0};  ///< T (s), > 0
  int intervals{15};      ///< shooting intervals K, 1..200
  int rk4_substeps{1};    ///< RK4 steps per interval, 1..50
  /// 1: one input over the whole horizon (paper eq. 24); K: one per interval. Must be 1 or K.
  int input_blocks{1};
  dp::Vector3 q_output{dp::Vector3::Zero()};    ///< Q [1/(m^2 s), 1/(m^2 s), 1/(rad^2 s)]
  dp::Vector3 r_input{dp::Vector3::Zero()};     ///< R [1/(N^2 s), 1/(N^2 s), 1/(N^2 m^2 s)]
  dp::Vector3 p_terminal{dp::Vector3::Zero()};  ///< P on e(T) [1/m^2, 1/m^2, 1/rad^2]
  dp::Vector3 p_velocity{dp::Vector3::Zero()};  ///< P_v on nu(T) [s^2/m^2, .., s^2/rad^2]
  /// true: R weighs the thrust tau = u + mu_hat - tau_env_hat (as the common closed-loop cost
  /// does); false: the model input u (paper eq. 20).
  bool cost_on_thrust{false};
  /// |d tau_i / dt| <= rate_i [N/s, N/s, N m/s]; 0: no limit on that axis. The first block stays
  /// within rate * dt of the last command, consecutive blocks within rate * h of each other.
  dp::Vector3 thrust_rate_limit{dp::Vector3::Zero()};
  /// Time constant (s) of a first-order low-pass on the feed-forward mu_hat - tau_env_hat before
  /// it is held over the horizon and added to the thrust; 0: used as measured (paper eq. 49).
  double feed_forward_time_constant_s{0.0};
  /// Time constant (s) of the disturbance observer: a constant force the model misses (model
  /// error, environment-estimate error) is estimated from the one-step velocity prediction error
  /// and added to the feed-forward (integral action); 0: off (paper kind).
  double disturbance_time_constant_s{0.0};
  // Solver.
  int max_iterations{200};      ///< IPOPT max_iter, >= 1
  double tolerance{1e-9};       ///< IPOPT tol (scaled NLP), > 0
  double max_cpu_time_s{10.0};  ///< IPOPT max_cpu_time per step, > 0
  bool exact_hessian{true};     ///< false: IPOPT limited-memory (L-BFGS) Hessian
  bool warm_start{true};        ///< start from the previous solution (shifted by dt)
  /// Also pass the previous multipliers (IPOPT warm_start_init_point); else IPOPT estimates them.
  bool warm_start_multipliers{true};
};

/// The paper-cost problem from the firmware's parameters: T, P = lambda1 W, Q = lambda2 W,
/// R = lambda3 I, one input block, `intervals` shooting intervals. Validates like
/// NmpcController::configure (T > 0, lambda2 > 0, lambda1, lambda3 >= 0, weights > 0).
[[nodiscard]] IpoptNmpcParams paper_cost_params(const control::NmpcParams& paper,
                                                int intervals = 15);
/// The long-horizon defaults (60 s, 30 intervals of 2 s, one RK4 step each; see the header top).
[[nodiscard]] IpoptNmpcParams long_horizon_params(const control::ThrustLimits& limits);

struct IpoptSolveStats {
  int iterations{0};
  int ipopt_status{0};       ///< Ipopt::ApplicationReturnStatus (0 = Solve_Succeeded)
  std::string status_name;   ///< e.g. "Solve_Succeeded", "Maximum_Iterations_Exceeded"
  double solve_time_s{0.0};  ///< wall time of the whole step (set-up + IPOPT), steady_clock
  double objective{0.0};     ///< optimal cost J (physical units)
  bool ok{false};
  bool warm_started{false};
};

struct IpoptSummary {
  std::size_t steps{0};
  std::size_t failures{0};
  double median_solve_s{0.0};
  double p99_solve_s{0.0};
  double max_solve_s{0.0};
  double mean_iterations{0.0};
};

class IpoptNmpc final : public control::Controller {
 public:
  /// Validates everything (model valid; T, K, substeps, blocks, weights >= 0 and not all zero,
  /// limits > 0, solver settings; all finite) and sets IPOPT up. Throws std::invalid_argument
  /// with the offending field.
  IpoptNmpc(const control::ControlModel& model, const IpoptNmpcParams& params,
            const control::ThrustLimits& limits);
  ~IpoptNmpc() override;
  IpoptNmpc(const IpoptNmpc&) = delete;
  IpoptNmpc& operator=(const IpoptNmpc&) = delete;
  IpoptNmpc(IpoptNmpc&&) = delete;
  IpoptNmpc& operator=(IpoptNmpc&&) = delete;

  /// One IPOPT solve from the measured state (dt_s > 0 shifts the warm start). See the header.
  [[nodiscard]] Status step(const control::ControllerInput& in, double dt_s,
                            control::ControllerOutput& out) noexcept override;

  /// Drops the warm start (the next step starts from zero input). O(1).
  void reset() noexcept override;

  [[nodiscard]] const IpoptNmpcParams& params() const noexcept { return params_; }
  /// The disturbance observer's estimate of the force the model misses [N, N, N m], body.
  [[nodiscard]] dp::Vector3 disturbance_estimate() const noexcept;
  [[nodiscard]] const IpoptSolveStats& last_stats() const noexcept { return last_; }
  [[nodiscard]] const std::vector<double>& solve_times_s() const noexcept { return times_; }
  [[nodiscard]] IpoptSummary summary() const;
  /// The optimal input blocks of the last successful solve (physical u, [N, N, N m]).
  [[nodiscard]] const std::vector<dp::Vector3>& input_plan() const noexcept { return plan_; }
  /// The predicted states at the interval ends of the last successful solve [x, y, psi, u, v, r].
  [[nodiscard]] const std::vector<Eigen::Matrix<double, 6, 1>>& state_plan() const noexcept {
    return state_plan_;
  }

  struct Impl;

 private:
  IpoptNmpcParams params_;
  std::unique_ptr<Impl> impl_;
  IpoptSolveStats last_;
  std::vector<double> times_;
  std::vector<int> iterations_;
  std::size_t failures_{0};
  std::vector<dp::Vector3> plan_;
  std::vector<Eigen::Matrix<double, 6, 1>> state_plan_;
};

/// The factory for the SIL runner. kPaperCost uses paper_cost_params(paper); kLongHorizon uses
/// long_horizon_params(limits) (paper is ignored). Throws std::invalid_argument if invalid.
[[nodiscard]] std::unique_ptr<IpoptNmpc> make_ipopt_controller(IpoptNmpcKind kind,
                                                               const control::ControlModel& model,
                                                               const control::NmpcParams& paper,
                                                               const control::ThrustLimits& limits);
/// With explicit parameters.
[[nodiscard]] std::unique_ptr<IpoptNmpc> make_ipopt_controller(const control::ControlModel& model,
                                                               const IpoptNmpcParams& params,
                                                               const control::ThrustLimits& limits);

}  // namespace dp::peer
