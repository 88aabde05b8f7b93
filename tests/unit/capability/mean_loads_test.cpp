// The plant's mean loads at rest (sim_host/plant/environment/mean_loads.hpp) against hand
// calculations written from the formulas, not from the code: Blendermann at beam wind, the drift
// integral by Simpson's rule on the table's own heading, the current through linear damping,
// cross-flow drag and the memory's zero-frequency gain.
#include <gtest/gtest.h>

#include <cmath>

#include "sim_host/plant/environment/mean_loads.hpp"
#include "sim_host/plant/environment/wave_spectrum.hpp"
#include "sim_host/plant/vessel/vessel_loader.hpp"

namespace dp::plant {
namespace {

const VesselModel& vessel() {
  static const VesselModel v = [] {
    auto r = load_vessel(std::string(DP_PLANT_DATA_DIR) + "/vessels/paper_ship_76m_6dof.json");
    if (!r.ok()) throw std::runtime_error(r.error().message());
    return std::move(r).value();
  }();
  return v;
}

TEST(MeanLoads, BeamWindIsBlendermannsTransverseDrag) {
  const WindLoadModel& w = vessel().wind;
  const double v = 17.1;  // DP number 7
  const Vector6 f = mean_wind_load(vessel(), v, 90.0 * kRadPerDeg, 0.0);
  // At gamma = 90 deg: sin(2 gamma) = 0, so the denominator is 1; CX = 0, CY = -CD_t (from
  // starboard pushes to port), CN = (s_L / L) CY (Fossen 2021, Sec. 10.1.2).
  const double q = 0.5 * w.air_density_kg_m3 * v * v;
  EXPECT_NEAR(f[kSurge], 0.0, 1e-9 * q * w.frontal_area_m2 + 1e-6);
  EXPECT_NEAR(f[kSway], -q * w.cd_transverse * w.lateral_area_m2, 1e-9 * std::abs(f[kSway]));
  EXPECT_NEAR(f[kYaw], -q * w.cd_transverse * w.lateral_area_m2 * w.lateral_centroid_x_m,
              1e-9 * std::abs(f[kYaw]) + 1e-6);
  // Heading turns the load with the relative wind: from 90 deg NED at heading 90 deg is head-on.
  const Vector6 head = mean_wind_load(vessel(), v, 90.0 * kRadPerDeg, 90.0 * kRadPerDeg);
  EXPECT_LT(head[kSurge], 0.0);
  EXPECT_NEAR(head[kSway], 0.0, 1e-6 * std::abs(head[kSurge]));
}

TEST(MeanLoads, DriftIsTheSpectrumWeightedTableIntegral) {
  const VesselModel& m = vessel();
  const WaveDriftTable& t = m.wave_drift;
  SeaState sea;
  sea.spectrum = {WaveSpectrumType::kJonswap, 4.2, 9.0, 3.3};
  sea.from_direction_rad = 90.0 * kRadPerDeg;  // beam sea from starboard: propagates to 270 deg
  // The table heading 270 deg (following sea 0): its index, found by value.
  std::size_t h = 0;
  while (h < t.headings_rad.size() && std::abs(t.headings_rad[h] - 1.5 * kPi) > 1e-6) ++h;
  ASSERT_LT(h, t.headings_rad.size());
  auto coefficient = [&](int dof, double w) {
    const auto& f = t.frequencies_rad_s;
    if (w <= f.front()) return t.coefficients[t.index(dof, 0, h)];
    if (w >= f.back()) return t.coefficients[t.index(dof, f.size() - 1, h)];
    std::size_t k = 0;
    while (f[k + 1] < w) ++k;
    const double a = (w - f[k]) / (f[k + 1] - f[k]);
    return (1 - a) * t.coefficients[t.index(dof, k, h)] +
           a * t.coefficients[t.index(dof, k + 1, h)];
  };
  const double wp = 2 * kPi / 9.0, lo = 0.4 * wp, hi = 3.5 * wp;
  const int n = 4000;  // Simpson, even
  const double dw = (hi - lo) / n;
  const Vector6 got = mean_drift_load(m, sea, 0.0);
  for (int dof : {kSurge, kSway, kYaw}) {
    double sum = 0.0;
    for (int k = 0; k <= n; ++k) {
      const double w = lo + k * dw;
      const double c = (k == 0 || k == n) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
      sum += c * 2.0 * wave_spectrum_density(sea.spectrum, w) * coefficient(dof, w);
    }
    const double hand = sum * dw / 3.0;
    EXPECT_NEAR(got[dof], hand, 2e-3 * std::abs(hand) + 1.0) << "dof " << dof;
  }
  EXPECT_LT(got[kSway], 0.0);  // a beam sea from starboard pushes to port
}

TEST(MeanLoads, BeamCurrentIsDampingCrossFlowAndMemory) {
  const VesselModel& m = vessel();
  const double vc = 0.75;
  // From starboard (flows to 270 deg): the water moves to port past the hull, nu_r = (0, +vc).
  const Vector6 f = mean_current_load(m, vc, 270.0 * kRadPerDeg, 0.0);
  double k22 = 0.0, k62 = 0.0;  // memory zero-frequency gain D - C A^-1 B, by hand
  for (const FluidMemoryPair& p : m.fluid_memory) {
    if (p.input_dof != kSway) continue;
    const double g = p.d - (p.c.transpose() * p.a.inverse() * p.b)(0, 0);
    if (p.output_dof == kSway) k22 += g;
    if (p.output_dof == kYaw) k62 += g;
  }
  const double cross_flow = 0.5 * m.water_density_kg_m3 * m.draught_m *
                            m.cross_flow.drag_coefficient * m.length_m * vc * vc;
  const double hand_y = -(m.linear_damping(kSway, kSway) * vc + cross_flow + k22 * vc);
  const double hand_n = -(m.linear_damping(kYaw, kSway) * vc + k62 * vc);  // strips symmetric
  EXPECT_NEAR(f[kSway], hand_y, 1e-6 * std::abs(hand_y));
  EXPECT_NEAR(f[kYaw], hand_n, 1e-6 * std::abs(hand_y) * m.length_m);
  EXPECT_LT(f[kSway], 0.0);
  // A current from ahead pushes aft.
  EXPECT_LT(mean_current_load(m, vc, kPi, 0.0)[kSurge], 0.0);
}

}  // namespace
}  // namespace dp::plant
