// Irregular-sea realisation: a long record's spectrum recovers Hs = 4 sqrt(m0) and peaks at Tp;
// randomised bin frequencies leave no repeat-period artefact; drift and first-order loads
// behave as the tables say.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "plant_test_support.hpp"
#include "sim_host/plant/environment/wave_field.hpp"

namespace dp::plant {
namespace {

std::vector<double> record(const WaveField& field, double dt, double duration) {
  const auto n = static_cast<std::size_t>(duration / dt);
  std::vector<double> z(n);
  for (std::size_t k = 0; k < n; ++k) z[k] = field.elevation_m(static_cast<double>(k) * dt, 0, 0);
  const double mean = std::accumulate(z.begin(), z.end(), 0.0) / static_cast<double>(n);
  for (double& v : z) v -= mean;
  return z;
}

// Hs = 4 sqrt(m0) with m0 the variance of a 3 h record.
double estimate_hs_m(const WaveField& field) {
  const auto z = record(field, 0.5, 3.0 * 3600.0);
  double m0 = 0.0;
  for (const double v : z) m0 += v * v;
  return 4.0 * std::sqrt(m0 / static_cast<double>(z.size()));
}

// Tp from the peak of a Welch spectrum of the 3 h record: 600 s Hann-windowed segments with
// 50 % overlap, evaluated at the segments' exact DFT bins (0.0105 rad/s apart), then smoothed
// over three bins.
double estimate_tp_s(const WaveField& field) {
  const double dt = 0.5;
  const auto z = record(field, dt, 3.0 * 3600.0);
  const std::size_t seg = 1200, hop = 600;
  const double dw = 2.0 * kPi / (static_cast<double>(seg) * dt);
  std::vector<double> window(seg);
  for (std::size_t k = 0; k < seg; ++k) {
    window[k] = 0.5 - 0.5 * std::cos(2.0 * kPi * static_cast<double>(k) / static_cast<double>(seg));
  }
  const std::size_t k_lo = 15, k_hi = 200;  // 0.16 .. 2.1 rad/s
  std::vector<double> p(k_hi, 0.0);
  for (std::size_t start = 0; start + seg <= z.size(); start += hop) {
    for (std::size_t b = k_lo; b < k_hi; ++b) {
      const double om = dw * static_cast<double>(b);
      const double c1 = std::cos(om * dt), s1 = std::sin(om * dt);
      double c = 1.0, s = 0.0, re = 0.0, im = 0.0;
      for (std::size_t k = 0; k < seg; ++k) {
        const double v = z[start + k] * window[k];
        re += v * c;
        im -= v * s;
        const double cn = c * c1 - s * s1;
        s = s * c1 + c * s1;
        c = cn;
      }
      p[b] += re * re + im * im;
    }
  }
  std::size_t best = 0;
  double best_val = -1.0;
  for (std::size_t b = k_lo + 1; b + 1 < k_hi; ++b) {
    const double acc = p[b - 1] + p[b] + p[b + 1];
    if (acc > best_val) {
      best_val = acc;
      best = b;
    }
  }
  return 2.0 * kPi / (dw * static_cast<double>(best));
}

struct SpectrumCase {
  WaveSpectrumType type;
  double hs_m, tp_s, gamma;
  std::uint64_t seed;
};

class WaveSpectrumRecovery : public ::testing::TestWithParam<SpectrumCase> {};

TEST_P(WaveSpectrumRecovery, HsWithin5PercentAndPeakAtTp) {
  const auto c = GetParam();
  SeaState sea;
  sea.spectrum = {c.type, c.hs_m, c.tp_s, c.gamma};
  sea.components = 100;  // the default
  const double hs = estimate_hs_m(WaveField(sea, nullptr, c.seed));
  const double tp = estimate_tp_s(WaveField(sea, nullptr, c.seed));
  RecordProperty("hs_estimate_m", std::to_string(hs));
  RecordProperty("tp_estimate_s", std::to_string(tp));
  EXPECT_NEAR(hs, c.hs_m, 0.05 * c.hs_m);
  EXPECT_NEAR(tp, c.tp_s, 0.05 * c.tp_s);
}

INSTANTIATE_TEST_SUITE_P(
    Spectra, WaveSpectrumRecovery,
    ::testing::Values(SpectrumCase{WaveSpectrumType::kJonswap, 4.0, 10.0, 3.3, 11},
                      SpectrumCase{WaveSpectrumType::kJonswap, 3.0, 8.5, 2.0, 12},
                      SpectrumCase{WaveSpectrumType::kPiersonMoskowitz, 2.0, 7.0, 1.0, 13}));

// With equally spaced frequencies the record would repeat every 2 pi / dw (about 320 s here);
// with frequencies drawn inside their bins it decorrelates.
TEST(WaveField, NoRepeatPeriodArtefactOverAnHour) {
  SeaState sea;
  sea.spectrum = {WaveSpectrumType::kJonswap, 3.0, 10.0, 3.3};
  const WaveField field(sea, nullptr, 5);
  const double wp = 2.0 * kPi / 10.0;
  const double dw = (sea.max_frequency_factor - sea.min_frequency_factor) * wp / 100.0;
  const double t_rep = 2.0 * kPi / dw;
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (double t = 0.0; t < 3600.0; t += 0.5) {
    const double a = field.elevation_m(t, 0, 0), b = field.elevation_m(t + t_rep, 0, 0);
    sab += a * b;
    saa += a * a;
    sbb += b * b;
  }
  const double corr = sab / std::sqrt(saa * sbb);
  RecordProperty("correlation_at_repeat_period", std::to_string(corr));
  EXPECT_LT(std::abs(corr), 0.2);
}

TEST(WaveField, SameSeedSameSeaDifferentSeedDifferentSea) {
  SeaState sea;
  sea.spectrum = {WaveSpectrumType::kJonswap, 3.0, 9.0, 3.3};
  const WaveField a(sea, nullptr, 1), b(sea, nullptr, 1), c(sea, nullptr, 2);
  EXPECT_EQ(a.elevation_m(123.4, 5.0, 6.0), b.elevation_m(123.4, 5.0, 6.0));
  EXPECT_NE(a.elevation_m(123.4, 5.0, 6.0), c.elevation_m(123.4, 5.0, 6.0));
}

// Beam sea from port (waves propagate to starboard): mean drift pushes the vessel to starboard;
// head sea: drift pushes aft; first-order sway in head seas is (by symmetry) small.
TEST(WaveField, DriftAndFirstOrderLoadsFollowHeading) {
  const auto& v = test::default_vessel();
  SeaState sea;
  sea.spectrum = {WaveSpectrumType::kJonswap, 3.0, 8.5, 3.3};
  sea.from_direction_rad = 270.0 * kRadPerDeg;  // from the west
  const WaveField field(sea, &v, 9);
  WaveStepLoads beam, head;
  field.step_loads(100.0, 0.05, 0.0, 0.0, 0.0, beam);                 // heading north: beam sea
  field.step_loads(100.0, 0.05, 0.0, 0.0, 270.0 * kRadPerDeg, head);  // heading west: head sea
  EXPECT_GT(beam.drift_N[0][kSway], 1e3);
  EXPECT_LT(head.drift_N[0][kSurge], 0.0);
  EXPECT_GT(std::abs(head.drift_N[0][kSurge]), 10.0 * std::abs(head.drift_N[0][kSway]));
  double rms_beam = 0.0, rms_head = 0.0;
  for (double t = 0.0; t < 600.0; t += 0.5) {
    field.step_loads(t, 0.05, 0.0, 0.0, 0.0, beam);
    field.step_loads(t, 0.05, 0.0, 0.0, 270.0 * kRadPerDeg, head);
    rms_beam += beam.first_order_N[0][kSway] * beam.first_order_N[0][kSway];
    rms_head += head.first_order_N[0][kSway] * head.first_order_N[0][kSway];
  }
  EXPECT_GT(rms_beam, 100.0 * rms_head);
}

}  // namespace
}  // namespace dp::plant
