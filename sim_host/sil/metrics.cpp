#include "sim_host/sil/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace dp::sil {
namespace {

void check_sizes(std::span<const double> t, std::span<const double> y) {
  if (t.size() != y.size()) {
    throw std::invalid_argument("metrics: time and signal sizes differ");
  }
}

// Linear interpolation of the time where the segment k..k+1 of f crosses level.
double crossing_time(std::span<const double> t, std::span<const double> f, std::size_t k,
                     double level) {
  const double f0 = f[k];
  const double f1 = f[k + 1];
  if (f1 == f0) {
    return t[k + 1];
  }
  const double a = std::clamp((level - f0) / (f1 - f0), 0.0, 1.0);
  return t[k] + a * (t[k + 1] - t[k]);
}

}  // namespace

StepMetrics step_metrics(std::span<const double> t, std::span<const double> y, double y_target,
                         double t_step, double band_fraction, double min_band) {
  check_sizes(t, y);
  StepMetrics m;
  if (t.empty()) {
    return m;
  }
  // Value at the step time (interpolated; clamped to the record).
  std::size_t k0 = 0;
  while (k0 + 1 < t.size() && t[k0 + 1] <= t_step) {
    ++k0;
  }
  double y0 = y[k0];
  if (k0 + 1 < t.size() && t[k0] < t_step && t[k0 + 1] > t[k0]) {
    const double a = (t_step - t[k0]) / (t[k0 + 1] - t[k0]);
    y0 = y[k0] + a * (y[k0 + 1] - y[k0]);
  }
  m.step = y_target - y0;
  m.band = std::max(band_fraction * std::abs(m.step), min_band);
  m.final_error = y[y.size() - 1] - y_target;

  const double dir = m.step >= 0.0 ? 1.0 : -1.0;
  for (std::size_t k = k0; k < y.size(); ++k) {
    m.overshoot = std::max(m.overshoot, (y[k] - y_target) * dir);
  }
  if (m.step != 0.0) {
    m.overshoot_percent = 100.0 * m.overshoot / std::abs(m.step);
  }

  if (m.step != 0.0) {
    std::vector<double> p(y.size());
    for (std::size_t k = 0; k < y.size(); ++k) {
      p[k] = (y[k] - y0) / m.step;
    }
    for (std::size_t k = k0; k + 1 < p.size(); ++k) {
      if (!m.t10_s && p[k + 1] >= 0.1) {
        m.t10_s = p[k] >= 0.1 ? t[k] : crossing_time(t, p, k, 0.1);
      }
      if (!m.t90_s && p[k + 1] >= 0.9) {
        m.t90_s = p[k] >= 0.9 ? t[k] : crossing_time(t, p, k, 0.9);
        break;
      }
    }
    if (m.t10_s && m.t90_s) {
      m.rise_time_s = *m.t90_s - *m.t10_s;
    }
  }

  // Settling: the last sample outside the band.
  std::vector<double> e(y.size());
  for (std::size_t k = 0; k < y.size(); ++k) {
    e[k] = std::abs(y[k] - y_target);
  }
  if (std::abs(m.final_error) > m.band) {
    return m;  // not settled at the end
  }
  std::size_t last_out = y.size();
  for (std::size_t k = y.size(); k-- > k0;) {
    if (e[k] > m.band) {
      last_out = k;
      break;
    }
  }
  if (last_out == y.size()) {
    m.settling_time_s = 0.0;
  } else {
    m.settling_time_s = crossing_time(t, e, last_out, m.band) - t_step;
  }
  return m;
}

double integrate(std::span<const double> t, std::span<const double> y) {
  check_sizes(t, y);
  double s = 0.0;
  for (std::size_t k = 0; k + 1 < t.size(); ++k) {
    s += 0.5 * (y[k] + y[k + 1]) * (t[k + 1] - t[k]);
  }
  return s;
}

double iae(std::span<const double> t, std::span<const double> y, double target) {
  check_sizes(t, y);
  std::vector<double> e(y.size());
  for (std::size_t k = 0; k < y.size(); ++k) {
    e[k] = std::abs(y[k] - target);
  }
  return integrate(t, e);
}

double total_variation(std::span<const double> y) {
  double s = 0.0;
  for (std::size_t k = 0; k + 1 < y.size(); ++k) {
    s += std::abs(y[k + 1] - y[k]);
  }
  return s;
}

double max_step_change(std::span<const double> y) {
  double m = 0.0;
  for (std::size_t k = 0; k + 1 < y.size(); ++k) {
    m = std::max(m, std::abs(y[k + 1] - y[k]));
  }
  return m;
}

double peak_abs(std::span<const double> y) {
  double m = 0.0;
  for (double v : y) {
    m = std::max(m, std::abs(v));
  }
  return m;
}

double fraction_at_or_above(std::span<const double> y, double threshold) {
  if (y.empty()) {
    return 0.0;
  }
  std::size_t n = 0;
  for (double v : y) {
    n += std::abs(v) >= threshold ? 1U : 0U;
  }
  return static_cast<double>(n) / static_cast<double>(y.size());
}

double quantile(std::span<const double> values, double q) {
  if (values.empty()) {
    return 0.0;
  }
  std::vector<double> v(values.begin(), values.end());
  std::sort(v.begin(), v.end());
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  const double a = pos - static_cast<double>(lo);
  return v[lo] + a * (v[hi] - v[lo]);
}

}  // namespace dp::sil
