#include <gtest/gtest.h>

#include <Eigen/LU>

#include "firmware/estimation/fluid_memory.hpp"
#include "firmware/estimation/wind_model.hpp"
#include "firmware/vessel/default_vessel.hpp"

namespace {

using dp::kPi;
using dp::Status;
using dp::Vector3;
using dp::estimation::FluidMemory;
using dp::estimation::WindModel;

dp::estimation::EstimatorConfig cfg() {
  dp::estimation::EstimatorConfig c;
  EXPECT_EQ(dp::vessel::default_vessel_estimator_config(c), Status::kOk);
  return c;
}

// Constant velocity: the discretised memory settles at the continuous DC gain
// mu = (Dr - Cr Ar^-1 Br) nu for every pair (exact ZOH discretisation).
TEST(FluidMemory, SettlesAtContinuousDcGain) {
  const auto c = cfg();
  FluidMemory m;
  ASSERT_EQ(m.init(c.memory), Status::kOk);
  const Vector3 nu{0.5, 0.3, 0.01};
  Vector3 mu = Vector3::Zero();
  for (int k = 0; k < 2000; ++k) {
    mu = m.step(nu);
  }
  Vector3 expect = Vector3::Zero();
  for (std::size_t k = 0; k < c.memory.pair_count; ++k) {
    const auto& p = c.memory.pairs[k];
    const auto n = static_cast<Eigen::Index>(p.order);
    const Eigen::MatrixXd a = p.a.topLeftCorner(n, n);
    const double gain = p.d - (p.c.leftCols(n) * a.inverse() * p.b.head(n)).value();
    expect(static_cast<Eigen::Index>(p.output_dof)) +=
        gain * nu(static_cast<Eigen::Index>(p.input_dof));
  }
  for (Eigen::Index i = 0; i < 3; ++i) {
    EXPECT_NEAR(mu(i), expect(i), 1e-6 * std::fabs(expect(i)) + 1e-6) << i;
  }
  // Zero-velocity start gives zero memory force.
  m.reset();
  EXPECT_EQ(m.step(Vector3::Zero()).norm(), 0.0);
}

TEST(FluidMemory, RejectsUnstableModel) {
  auto c = cfg();
  c.memory.pairs[0].a(0, 3) = +5.0;  // destabilise
  FluidMemory m;
  EXPECT_EQ(m.init(c.memory), Status::kInvalidArgument);
}

// Blendermann signs and symmetry: head wind pushes aft, wind from starboard pushes to port,
// mirror images are equal and opposite in sway and yaw.
TEST(WindModel, SignsAndMagnitudes) {
  const auto c = cfg();
  WindModel w;
  ASSERT_EQ(w.init(c.wind), Status::kOk);
  const Vector3 head = w.force(10.0, 0.0);
  // X = -q A_F CD_lAF(bow) = -0.5 * 1.224 * 100 * 169.2 * 0.55 = -5695 N.
  EXPECT_NEAR(head.x(), -0.5 * 1.224 * 100.0 * c.wind.frontal_area_m2 * 0.55, 1.0);
  EXPECT_NEAR(head.y(), 0.0, 1e-9);
  const Vector3 beam = w.force(10.0, kPi / 2.0);
  EXPECT_NEAR(beam.y(), -0.5 * 1.224 * 100.0 * c.wind.lateral_area_m2 * 0.9, 1.0);
  EXPECT_NEAR(beam.z(), beam.y() * c.wind.lateral_centroid_x_m, 1.0);
  const Vector3 port = w.force(10.0, -kPi / 3.0);
  const Vector3 stbd = w.force(10.0, kPi / 3.0);
  EXPECT_NEAR(port.x(), stbd.x(), 1e-9);
  EXPECT_NEAR(port.y(), -stbd.y(), 1e-9);
  EXPECT_NEAR(port.z(), -stbd.z(), 1e-9);
  EXPECT_GT(w.force(10.0, kPi).x(), 0.0);  // from astern pushes ahead
}

}  // namespace
