// Closed-loop metrics of a SIL run (host code): step-response figures per axis, thrust
// statistics, smoothness, accumulated costs and compute-time percentiles. Pure functions on
// sampled signals (time ascending, same length), so they are unit-tested on analytic responses.
//
// Definitions (also in sim_host/scenarios/README.md):
// - step from y0 to y_target starting at t_step; progress p(t) = (y(t) - y0) / (y_target - y0).
// - rise time: t(p first reaches 0.9) - t(p first reaches 0.1), crossings linearly interpolated.
// - settling time: from t_step to the last time |y - y_target| leaves the band (band =
//   band_fraction * |step|, at least min_band), interpolated; 0 if always inside.
// - overshoot: max over the run of (y - y_target) * sign(step), >= 0, in the signal's units, and
//   as a percentage of |step|.
// - final error: y(end) - y_target.
#pragma once

#include "firmware/math/angles.hpp"

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

namespace dp::sil {

struct StepMetrics {
  double step{0.0};                       ///< y_target - y0
  std::optional<double> rise_time_s;      ///< 10-90 %; empty if 90 % is never reached
  std::optional<double> t10_s, t90_s;     ///< crossing times (absolute)
  std::optional<double> settling_time_s;  ///< from t_step; empty if not settled at the end
  double overshoot{0.0};                  ///< beyond the target in the step direction, >= 0
  double overshoot_percent{0.0};          ///< of |step| (0 if the step is 0)
  double final_error{0.0};                ///< y(end) - y_target
  double band{0.0};                       ///< settling band used
};

/// Step-response metrics of y (time t) for a step to y_target at t_step from y0 = value at
/// t_step (interpolated). band = max(band_fraction * |step|, min_band). O(n).
[[nodiscard]] StepMetrics step_metrics(std::span<const double> t, std::span<const double> y,
                                       double y_target, double t_step, double band_fraction,
                                       double min_band);

/// Trapezoidal integral of y over t. O(n).
[[nodiscard]] double integrate(std::span<const double> t, std::span<const double> y);

/// Integral of |y - target| (IAE). O(n).
[[nodiscard]] double iae(std::span<const double> t, std::span<const double> y, double target);

/// Total variation sum |y[k+1] - y[k]|. O(n).
[[nodiscard]] double total_variation(std::span<const double> y);

/// Largest |y[k+1] - y[k]| (0 for fewer than two samples). O(n).
[[nodiscard]] double max_step_change(std::span<const double> y);

/// Largest |y|. O(n).
[[nodiscard]] double peak_abs(std::span<const double> y);

/// Fraction of samples with |y| >= threshold. O(n).
[[nodiscard]] double fraction_at_or_above(std::span<const double> y, double threshold);

/// q-quantile (0..1) with linear interpolation between order statistics (NumPy's default).
/// Empty input gives 0. O(n log n) (copies).
[[nodiscard]] double quantile(std::span<const double> values, double q);

}  // namespace dp::sil
