#include "sim_host/plant/environment/current_field.hpp"

#include <algorithm>
#include <cmath>

namespace dp::plant {

CurrentField::CurrentField(const CurrentConditions& c, std::uint64_t seed)
    : conditions_(c), rng_(seed) {}

void CurrentField::advance(double dt) {
  if (conditions_.variation != CurrentVariation::kGaussMarkov) {
    return;
  }
  const double phi = std::exp(-dt / conditions_.time_constant_s);
  const double gain = std::sqrt(1.0 - phi * phi);
  std::normal_distribution<double> n(0.0, 1.0);
  speed_deviation_m_s_ = phi * speed_deviation_m_s_ + gain * conditions_.speed_std_m_s * n(rng_);
  direction_deviation_rad_ =
      phi * direction_deviation_rad_ + gain * conditions_.direction_std_rad * n(rng_);
}

double CurrentField::speed_m_s() const {
  return std::max(0.0, conditions_.speed_m_s + speed_deviation_m_s_);
}

double CurrentField::to_direction_rad() const {
  return conditions_.to_direction_rad + direction_deviation_rad_;
}

Vector3 CurrentField::velocity_ned() const {
  const double u = speed_m_s();
  const double d = to_direction_rad();
  return Vector3(u * std::cos(d), u * std::sin(d), 0.0);
}

}  // namespace dp::plant
