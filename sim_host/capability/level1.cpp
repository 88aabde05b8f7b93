#include "sim_host/capability/level1.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace dp::capability {

Level1Analysis::Level1Analysis(plant::VesselModel hydrodynamics,
                               const allocation::AllocatorConfig& allocator, CapabilityStudy study,
                               const Vector3& controller_limits)
    : hydro_(std::move(hydrodynamics)),
      study_(std::move(study)),
      limits_(controller_limits),
      criterion_(study_.max_relative_residual > 0.0 ? study_.max_relative_residual
                                                    : allocator.consequence_relative_residual),
      ok_(allocator_.init(allocator) == Status::kOk) {}

plant::MeanLoads Level1Analysis::loads(double dp_number, double direction_deg) const {
  const DpEnvironment e = dp_environment(dp_number);
  const double from = direction_deg * kRadPerDeg;  // heading 0: relative == NED
  plant::WindConditions wind;
  wind.mean_speed_m_s = e.wind_m_s;
  wind.from_direction_rad = from;
  plant::SeaState sea;
  sea.spectrum = study_.spectrum;
  sea.spectrum.significant_height_m = e.hs_m;
  sea.spectrum.peak_period_s = e.period_s;
  sea.from_direction_rad = from;
  sea.min_frequency_factor = study_.min_frequency_factor;
  sea.max_frequency_factor = study_.max_frequency_factor;
  sea.drift = plant::WaveDriftMode::kMean;
  plant::CurrentConditions current;
  current.speed_m_s = e.current_m_s;
  current.to_direction_rad = from + kPi;  // co-linear: flows from the same side
  return plant::mean_environment_loads(hydro_, wind, sea, current, 0.0);
}

Vector3 Level1Analysis::demand(double dp_number, double direction_deg) const {
  const plant::Vector6 t = loads(dp_number, direction_deg).total();
  return Vector3(-t[plant::kSurge], -t[plant::kSway], -t[plant::kYaw]);
}

allocation::SteadyStateAllocation Level1Analysis::best_allocation(
    const Vector3& demand, const FailureCase& failure) const {
  allocation::SteadyStateAllocation best = allocator_.steady_state(demand, failure.excluded);
  for (int k = 0; k < 12 && best.relative_residual >= criterion_; ++k) {
    std::array<double, kMaxThrusters> start{};
    start.fill(k * kPi / 6.0);
    const allocation::SteadyStateAllocation s =
        allocator_.steady_state_from(demand, failure.excluded, start);
    if (s.relative_residual < best.relative_residual) {
      best = s;
    }
  }
  return best;
}

bool Level1Analysis::balanced(const Vector3& demand, const FailureCase& failure) const {
  return best_allocation(demand, failure).relative_residual < criterion_;
}

template <class Held>
void Level1Analysis::search(double direction_deg, Held held, int& number, double& continuous,
                            bool& monotone) const {
  number = 0;
  monotone = true;
  bool broken = false;
  for (int n = 1; n <= kMaxDpNumber; ++n) {
    const bool ok = held(demand(n, direction_deg));
    if (ok && !broken) {
      number = n;
    } else if (ok && broken) {
      monotone = false;
    } else {
      broken = true;
    }
  }
  double lo = number;
  double hi = std::min<double>(number + 1, kMaxDpNumber);
  if (number < kMaxDpNumber) {
    while (hi - lo > study_.resolution) {
      const double mid = 0.5 * (lo + hi);
      (held(demand(mid, direction_deg)) ? lo : hi) = mid;
    }
  }
  continuous = lo;
}

Level1Point Level1Analysis::evaluate(const FailureCase& failure, double direction_deg) const {
  Level1Point p;
  p.direction_deg = direction_deg;
  search(
      direction_deg, [&](const Vector3& d) { return balanced(d, failure); }, p.dp_number,
      p.dp_number_continuous, p.monotone);
  if (limits_.isZero()) {
    p.dp_number_within_limits = p.dp_number;
    p.dp_number_within_limits_continuous = p.dp_number_continuous;
  } else {
    bool mono = true;
    search(
        direction_deg,
        [&](const Vector3& d) {
          return (d.cwiseAbs().array() <= limits_.array()).all() && balanced(d, failure);
        },
        p.dp_number_within_limits, p.dp_number_within_limits_continuous, mono);
  }
  p.environment = dp_environment(p.dp_number);
  p.demand_N = demand(p.dp_number, direction_deg);
  const allocation::SteadyStateAllocation s = best_allocation(p.demand_N, failure);
  p.relative_residual = s.relative_residual;
  const allocation::AllocatorConfig& cfg = allocator_.config();
  for (std::size_t i = 0; i < cfg.thruster_count; ++i) {
    const double t = s.commands[i].thrust_N;
    const double limit = t >= 0.0 ? cfg.thrusters[i].max_thrust_N : -cfg.thrusters[i].min_thrust_N;
    p.utilisation[i] = limit > 0.0 ? std::abs(t) / limit : 0.0;
    p.max_utilisation = std::max(p.max_utilisation, p.utilisation[i]);
  }
  return p;
}

Level1Result Level1Analysis::run(const FailureCase& failure) const {
  Level1Result r;
  r.failure = failure;
  for (const double d : study_.directions_deg) {
    r.points.push_back(evaluate(failure, d));
  }
  return r;
}

}  // namespace dp::capability
