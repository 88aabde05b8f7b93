// PID baseline behind the Controller interface, and the Sec. 4 stability tooling.
#include <gtest/gtest.h>

#include <cstdio>
#include <limits>

#include "firmware/app/dp_node.hpp"
#include "firmware/app/setpoint_reference.hpp"
#include "firmware/control/pid_controller.hpp"
#include "firmware/control/stability.hpp"
#include "firmware/vessel/default_vessel.hpp"
#include "sim_host/tools/model3dof_sim.hpp"
#include "tests/unit/control/table2_vessel.hpp"

namespace dp::control {
namespace {

using test::deg;

// The firmware/config/controller_pid.json settings.
PidParams pid_params() {
  PidParams p;
  p.natural_frequency_radps = Vector3{0.06, 0.06, 0.15};
  p.damping_ratio = Vector3{1.0, 1.0, 1.0};
  p.ki_ratio = 0.1;
  return p;
}

// The PID as DpNode runs it: behind the node's one reference model (app::SetpointReference with
// the firmware's setpoint_* settings), which turns the step into eta_d and eta_d_dot.
class BehindReferenceModel final : public Controller {
 public:
  BehindReferenceModel(Controller& inner, const app::SetpointConfig& cfg, double dt_s)
      : inner_(inner), ok_(reference_.init(cfg, dt_s) == Status::kOk) {}
  [[nodiscard]] bool ok() const noexcept { return ok_; }
  void reset() noexcept override { started_ = false; }
  [[nodiscard]] Status step(const ControllerInput& in, double dt_s,
                            ControllerOutput& out) noexcept override {
    if (!started_) {
      reference_.reset(in.eta);  // engage: at rest at the present position
      started_ = true;
    }
    reference_.set_target(in.eta_d);
    ControllerInput tracked = in;
    tracked.eta_d = reference_.step();
    tracked.eta_d_dot = reference_.velocity();
    return inner_.step(tracked, dt_s, out);
  }

 private:
  Controller& inner_;
  app::SetpointReference reference_{};
  bool ok_{false};
  bool started_{false};
};

TEST(Pid, ReachesAndHoldsTargetThroughTheControllerInterface) {
  PidController pid;
  ASSERT_EQ(pid.configure(test::table2_model(), pid_params(), test::table3_limits()), Status::kOk);
  app::DpNodeConfig node;
  ASSERT_EQ(vessel::default_vessel_node_config(node), Status::kOk);
  ASSERT_FALSE(node.setpoint.raw_step);
  sim::MoveScenario sc;
  BehindReferenceModel ctl(pid, node.setpoint, sc.control_period_s);  // the NMPC's interface
  ASSERT_TRUE(ctl.ok());
  sc.eta_d = Vector3{100.0, 100.0, deg(30.0)};
  sc.duration_s = 700.0;
  sc.hold_from_s = 450.0;
  const sim::Model3DofSim plant(test::table2_mass(), test::table2_damping());
  const auto m = sim::run_move(ctl, plant, sc, test::table3_limits().max_abs);
  std::printf(
      "PID: rise %.1f/%.1f/%.1f s settle %.1f/%.1f/%.1f s overshoot %.2f m/%.2f m/%.2f deg\n",
      m.rise_time_s.x(), m.rise_time_s.y(), m.rise_time_s.z(), m.settling_time_s.x(),
      m.settling_time_s.y(), m.settling_time_s.z(), m.overshoot.x(), m.overshoot.y(),
      m.overshoot.z() * dp::kDegPerRad);
  EXPECT_EQ(m.failed_steps, 0);
  EXPECT_LT(m.max_error_after_hold.head<2>().maxCoeff(), 0.5);
  EXPECT_LT(m.max_error_after_hold.z(), deg(0.2));
}

TEST(Pid, RefusesBadParametersAndNonFiniteInput) {
  PidController pid;
  PidParams bad = pid_params();
  bad.natural_frequency_radps.x() = 0.0;
  EXPECT_EQ(pid.configure(test::table2_model(), bad, test::table3_limits()),
            Status::kInvalidArgument);
  EXPECT_EQ(pid.counters().rejected_params.value(), 1U);
  ControllerInput in;
  ControllerOutput out;
  EXPECT_EQ(pid.step(in, 0.1, out), Status::kNotInitialised);
  ASSERT_EQ(pid.configure(test::table2_model(), pid_params(), test::table3_limits()), Status::kOk);
  in.nu.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(pid.step(in, 0.1, out), Status::kNotFinite);
  EXPECT_TRUE(out.tau.isZero());
  in.nu.y() = 0.0;
  EXPECT_EQ(pid.step(in, 0.0, out), Status::kNotFinite);  // dt must be > 0
  EXPECT_EQ(pid.counters().non_finite_input.value(), 2U);
  EXPECT_EQ(pid.step(in, 0.1, out), Status::kOk);
}

TEST(Stability, TheoremMatricesForPaperSettings) {
  const double m11 = 5.3122e6;
  const double d11 = 5.0242e4;
  for (const double t : {7.5, 9.0, 11.0}) {
    const TaylorWeights<3> w = taylor_weights<3>(t, 1.0, 0.0005);
    TheoremAnalysis a;
    ASSERT_EQ(analyse_theorems<3>(w, t, 0.0, 1.0 / m11, d11 / (m11 * m11), a), Status::kOk);
    EXPECT_TRUE(a.condition55) << t;
    EXPECT_TRUE(a.has_a2);
    EXPECT_TRUE(a.condition67) << t;
    EXPECT_EQ(a.condition53_lambda3_ratio, 0.0);  // lambda3 = 0, as Sec. 4.3 advises
    // For lambda1 = 1, lambda2 -> 0, A1 -> [[0,1],[-2/T^2, -2/T]]: poles -1/T (1 +- i).
    EXPECT_NEAR(a.a1(1, 0), -2.0 / (t * t), 0.01 * 2.0 / (t * t));
    EXPECT_NEAR(a.a1(1, 1), -2.0 / t, 0.01 * 2.0 / t);
    std::printf("T=%.1f: max Re A1 %.4f, A2 %.4f; (53) T-ratio %.3g, (65) T-ratio %.3g\n", t,
                a.a1_max_real, a.a2_max_real, a.condition53_horizon_ratio,
                a.condition65_horizon_ratio);
  }
  TheoremAnalysis a;
  EXPECT_EQ(analyse_theorems<3>(taylor_weights<3>(9.0, 1.0, 5e-4), -1.0, 0.0, 1.0, 1.0, a),
            Status::kInvalidArgument);
}

TEST(Stability, ClosedLoopLinearisationIsHurwitzAndMarginShrinksWithT) {
  double prev = -1e9;
  for (const double t : {7.5, 9.0, 11.0, 15.0}) {
    NmpcController<3> c;
    ASSERT_EQ(c.configure(test::table2_model(), test::paper_params(t), test::table3_limits()),
              Status::kOk);
    ClosedLoopLinearisation lin;
    ASSERT_EQ(linearise_closed_loop<3>(c, Vector3{100.0, 100.0, deg(30.0)}, lin), Status::kOk);
    EXPECT_LT(lin.max_real, 0.0) << t;
    EXPECT_GT(lin.max_real, prev) << t;  // a longer horizon is a slower loop
    prev = lin.max_real;
  }
  NmpcController<3> disabled;
  ClosedLoopLinearisation lin;
  EXPECT_EQ(linearise_closed_loop<3>(disabled, Vector3::Zero(), lin), Status::kNotInitialised);
}

}  // namespace
}  // namespace dp::control
