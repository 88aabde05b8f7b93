// Step-response metrics on analytic signals with known rise, settling and overshoot.
#include "sim_host/sil/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace dp::sil {
namespace {

struct Signal {
  std::vector<double> t, y;
};

template <class F>
Signal sample(F f, double t_end, double dt, double t0 = 0.0) {
  Signal s;
  for (double t = t0; t <= t_end + 1e-12; t += dt) {
    s.t.push_back(t);
    s.y.push_back(f(t));
  }
  return s;
}

TEST(StepMetricsTest, FirstOrderResponse) {
  // y = A (1 - exp(-t / tau)): rise 10-90 % = tau ln 9, 2 % settling = tau ln 50, no overshoot.
  const double tau = 20.0, a = 100.0;
  const Signal s = sample([&](double t) { return a * (1.0 - std::exp(-t / tau)); }, 400.0, 0.1);
  const StepMetrics m = step_metrics(s.t, s.y, a, 0.0, 0.02, 0.0);
  ASSERT_TRUE(m.rise_time_s.has_value());
  EXPECT_NEAR(*m.rise_time_s, tau * std::log(9.0), 1e-3);
  EXPECT_NEAR(*m.t10_s, tau * std::log(10.0 / 9.0), 1e-3);
  ASSERT_TRUE(m.settling_time_s.has_value());
  EXPECT_NEAR(*m.settling_time_s, tau * std::log(50.0), 1e-2);
  EXPECT_DOUBLE_EQ(m.overshoot, 0.0);
  EXPECT_NEAR(m.final_error, -a * std::exp(-s.t.back() / tau), 1e-12);
  EXPECT_DOUBLE_EQ(m.band, 2.0);
  EXPECT_DOUBLE_EQ(m.step, a);
}

TEST(StepMetricsTest, NegativeStepAndStepTimeOffset) {
  // A step down at t = 10 s from 5 to -45: same first-order figures, shifted.
  const double tau = 8.0;
  const Signal s = sample(
      [&](double t) { return t < 10.0 ? 5.0 : 5.0 - 50.0 * (1.0 - std::exp(-(t - 10.0) / tau)); },
      200.0, 0.05);
  const StepMetrics m = step_metrics(s.t, s.y, -45.0, 10.0, 0.02, 0.0);
  EXPECT_NEAR(m.step, -50.0, 1e-9);
  EXPECT_NEAR(*m.rise_time_s, tau * std::log(9.0), 1e-3);
  EXPECT_NEAR(*m.settling_time_s, tau * std::log(50.0), 1e-2);
  EXPECT_NEAR(m.overshoot, 0.0, 1e-12);
}

TEST(StepMetricsTest, UnderdampedSecondOrderResponse) {
  // y = 1 - exp(-z w t) (cos(wd t) + z / sqrt(1 - z^2) sin(wd t)).
  const double z = 0.3, w = 0.5;
  const double wd = w * std::sqrt(1.0 - z * z);
  auto f = [&](double t) {
    return 1.0 - std::exp(-z * w * t) *
                     (std::cos(wd * t) + z / std::sqrt(1.0 - z * z) * std::sin(wd * t));
  };
  const Signal s = sample(f, 200.0, 0.01);
  const StepMetrics m = step_metrics(s.t, s.y, 1.0, 0.0, 0.02, 0.0);
  // Overshoot exp(-z pi / sqrt(1 - z^2)) at the first peak t = pi / wd.
  EXPECT_NEAR(m.overshoot, std::exp(-z * std::numbers::pi / std::sqrt(1.0 - z * z)), 1e-5);
  EXPECT_NEAR(m.overshoot_percent, 100.0 * m.overshoot, 1e-9);
  // Rise and settling against an independent fine scan of the analytic function (1e-5 s).
  double t10 = -1, t90 = -1, last_out = 0.0;
  for (double t = 0.0; t <= 200.0; t += 1e-5) {
    const double y = f(t);
    if (t10 < 0 && y >= 0.1) t10 = t;
    if (t90 < 0 && y >= 0.9) t90 = t;
    if (std::abs(y - 1.0) > 0.02) last_out = t;
  }
  EXPECT_NEAR(*m.rise_time_s, t90 - t10, 1e-3);
  EXPECT_NEAR(*m.settling_time_s, last_out, 1e-3);
  // Textbook 2 % settling estimate 4 / (z w) = 26.7 s is the envelope bound: above it is wrong.
  EXPECT_LT(*m.settling_time_s, 4.0 / (z * w) + 1.0);
}

TEST(StepMetricsTest, NotReachedAndNotSettled) {
  const Signal s = sample([](double t) { return 0.5 * t; }, 100.0, 1.0);  // ends at 50 of 100
  const StepMetrics m = step_metrics(s.t, s.y, 100.0, 0.0, 0.02, 0.0);
  EXPECT_TRUE(m.t10_s.has_value());
  EXPECT_FALSE(m.t90_s.has_value());
  EXPECT_FALSE(m.rise_time_s.has_value());
  EXPECT_FALSE(m.settling_time_s.has_value());
  EXPECT_DOUBLE_EQ(m.final_error, -50.0);
}

TEST(StepMetricsTest, ZeroStepUsesTheMinimumBand) {
  // Station keeping: target = start = 0, a disturbance 3 (t/10) exp(1 - t/10) peaking at 3.
  auto f = [](double t) { return 3.0 * (t / 10.0) * std::exp(1.0 - t / 10.0); };
  const Signal s = sample(f, 200.0, 0.1);
  const StepMetrics m = step_metrics(s.t, s.y, 0.0, 0.0, 0.02, 0.5);
  EXPECT_DOUBLE_EQ(m.step, 0.0);
  EXPECT_DOUBLE_EQ(m.band, 0.5);
  double last_out = 0.0;
  for (double t = 0.0; t <= 200.0; t += 1e-4) {
    if (f(t) > 0.5) last_out = t;
  }
  EXPECT_NEAR(*m.settling_time_s, last_out, 1e-2);
  EXPECT_FALSE(m.rise_time_s.has_value());
  EXPECT_DOUBLE_EQ(m.overshoot_percent, 0.0);
}

TEST(SignalStatsTest, IntegralsVariationPeaksQuantiles) {
  const std::vector<double> t{0, 1, 2, 3, 4};
  const std::vector<double> y{0, 2, -1, 3, 3};
  EXPECT_DOUBLE_EQ(integrate(t, y), 1.0 + 0.5 + 1.0 + 3.0);
  EXPECT_DOUBLE_EQ(total_variation(y), 2.0 + 3.0 + 4.0 + 0.0);
  EXPECT_DOUBLE_EQ(max_step_change(y), 4.0);
  EXPECT_DOUBLE_EQ(peak_abs(y), 3.0);
  EXPECT_DOUBLE_EQ(fraction_at_or_above(y, 3.0), 0.4);
  // IAE of a ramp 0..4 against 2: two triangles of area 2.
  const std::vector<double> r{0, 1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(iae(t, r, 2.0), 4.0);
  const std::vector<double> q{5, 1, 4, 2, 3};
  EXPECT_DOUBLE_EQ(quantile(q, 0.5), 3.0);
  EXPECT_DOUBLE_EQ(quantile(q, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile(q, 1.0), 5.0);
  EXPECT_DOUBLE_EQ(quantile(q, 0.99), 4.96);  // NumPy linear: 4 + 0.96 * (5 - 4)
  EXPECT_DOUBLE_EQ(quantile(std::vector<double>{}, 0.5), 0.0);
  EXPECT_NEAR(wrap_to_pi(3.0 * std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(wrap_to_pi(-0.5), -0.5, 1e-15);
}

}  // namespace
}  // namespace dp::sil
