// Closed loop on the paper's Table 2 model (no environment), from rest at (0, 0, 0) to
// (100 m, 100 m, 30 deg), Table 3 limits, 0.1 s control period, RK4 plant (sim_host/tools).
#include <gtest/gtest.h>

#include <cstdio>

#include "firmware/control/nmpc_controller.hpp"
#include "firmware/control/pid_controller.hpp"
#include "sim_host/tools/model3dof_sim.hpp"
#include "tests/unit/control/table2_vessel.hpp"

namespace dp::control {
namespace {

using test::deg;

sim::MoveScenario paper_move() {
  sim::MoveScenario sc;
  sc.eta_d = Vector3{100.0, 100.0, deg(30.0)};
  sc.control_period_s = 0.1;
  sc.duration_s = 600.0;
  sc.hold_from_s = 300.0;
  return sc;
}

sim::MoveMetrics run_nmpc(double horizon_s, NmpcMode mode, const Vector3& weights) {
  NmpcController<3> c;
  NmpcParams p = test::paper_params(horizon_s, mode);
  p.output_weight = weights;
  if (c.configure(test::table2_model(), p, test::table3_limits()) != Status::kOk) {
    ADD_FAILURE() << "configure";
  }
  const sim::Model3DofSim plant(test::table2_mass(), test::table2_damping());
  Vector3 max_tau = Vector3::Zero();
  const auto m = sim::run_move(c, plant, paper_move(), test::table3_limits().max_abs,
                               [&](double, const sim::State6&, const ControllerOutput& out) {
                                 max_tau = max_tau.cwiseMax(out.tau.cwiseAbs());
                               });
  EXPECT_TRUE((max_tau.array() <= test::table3_limits().max_abs.array()).all());
  EXPECT_EQ(m.failed_steps, 0);
  return m;
}

void print(const char* label, const sim::MoveMetrics& m) {
  std::printf(
      "%s: rise %.1f/%.1f/%.1f s, settle(2%%) %.1f/%.1f/%.1f s, overshoot %.2f m/%.2f m/%.2f deg, "
      "final |e| %.2e m/%.2e m/%.2e deg\n",
      label, m.rise_time_s.x(), m.rise_time_s.y(), m.rise_time_s.z(), m.settling_time_s.x(),
      m.settling_time_s.y(), m.settling_time_s.z(), m.overshoot.x(), m.overshoot.y(),
      m.overshoot.z() * dp::kDegPerRad, std::abs(m.final_error.x()), std::abs(m.final_error.y()),
      std::abs(m.final_error.z()) * dp::kDegPerRad);
}

TEST(ClosedLoop, PaperLawT9ReachesAndHoldsTarget) {
  const auto m = run_nmpc(9.0, NmpcMode::kPaper, Vector3::Ones());
  print("paper T=9", m);
  EXPECT_LT(m.max_error_after_hold.x(), 0.5);
  EXPECT_LT(m.max_error_after_hold.y(), 0.5);
  EXPECT_LT(m.max_error_after_hold.z(), deg(0.2));
  EXPECT_GT(m.settling_time_s.minCoeff(), 0.0);
}

// Paper Sec. 5, Figs. 2-4: response time grows with T, north overshoot shrinks. Measured on
// this model (see README): rise(north) 33.8 / 42.3 / 63.1 s, overshoot 17.3 / 12.3 / 8.1 m.
TEST(ClosedLoop, PaperTrendOnHorizon) {
  const auto m75 = run_nmpc(7.5, NmpcMode::kPaper, Vector3::Ones());
  const auto m90 = run_nmpc(9.0, NmpcMode::kPaper, Vector3::Ones());
  const auto m110 = run_nmpc(11.0, NmpcMode::kPaper, Vector3::Ones());
  print("paper T=7.5", m75);
  print("paper T=9.0", m90);
  print("paper T=11 ", m110);
  EXPECT_LT(m75.rise_time_s.x(), m90.rise_time_s.x());
  EXPECT_LT(m90.rise_time_s.x(), m110.rise_time_s.x());
  EXPECT_LT(m75.rise_time_s.y(), m90.rise_time_s.y());
  EXPECT_LT(m90.rise_time_s.y(), m110.rise_time_s.y());
  EXPECT_GT(m75.overshoot.x(), m90.overshoot.x());
  EXPECT_GT(m90.overshoot.x(), m110.overshoot.x());
  // All reach the target.
  for (const auto* m : {&m75, &m90, &m110}) {
    EXPECT_LT(m->max_error_after_hold.head<2>().maxCoeff(), 0.5);
    EXPECT_LT(m->max_error_after_hold.z(), deg(0.2));
  }
}

TEST(ClosedLoop, ConstrainedModeReachesAndHoldsTarget) {
  // Paper weights, and heading weighted 1e5 / rad^2 (the documented constrained settings).
  for (const double w_psi : {1.0, 1e5}) {
    const auto m = run_nmpc(9.0, NmpcMode::kConstrained, Vector3{1.0, 1.0, w_psi});
    print(w_psi > 1.0 ? "constrained T=9 w_psi=1e5" : "constrained T=9 w_psi=1", m);
    EXPECT_LT(m.max_error_after_hold.head<2>().maxCoeff(), 0.5);
    EXPECT_LT(m.max_error_after_hold.z(), deg(0.2));
  }
}

TEST(ClosedLoop, OtherOrdersAlsoReachTarget) {
  const sim::Model3DofSim plant(test::table2_mass(), test::table2_damping());
  NmpcController<2> c2;
  NmpcController<4> c4;
  ASSERT_EQ(c2.configure(test::table2_model(), test::paper_params(9.0), test::table3_limits()),
            Status::kOk);
  ASSERT_EQ(c4.configure(test::table2_model(), test::paper_params(9.0), test::table3_limits()),
            Status::kOk);
  const auto m2 = sim::run_move(c2, plant, paper_move(), test::table3_limits().max_abs);
  const auto m4 = sim::run_move(c4, plant, paper_move(), test::table3_limits().max_abs);
  print("paper N=2 T=9", m2);
  print("paper N=4 T=9", m4);
  EXPECT_LT(m2.max_error_after_hold.head<2>().maxCoeff(), 0.5);
  EXPECT_LT(m4.max_error_after_hold.head<2>().maxCoeff(), 0.5);
  EXPECT_LT(m4.max_error_after_hold.z(), deg(0.2));
}

}  // namespace
}  // namespace dp::control
