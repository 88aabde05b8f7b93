// Ocean current: irrotational, uniform over the hull, speed and direction constant or slowly
// varying as first-order Gauss-Markov processes (Fossen 2021, Sec. 10.3), seeded.
#pragma once

#include <cstdint>
#include <random>

#include "sim_host/plant/core/types.hpp"

namespace dp::plant {

enum class CurrentVariation { kConstant, kGaussMarkov };

struct CurrentConditions {
  double speed_m_s = 0.0;
  double to_direction_rad = 0.0;  // NED, clockwise from north, where the current flows TO
  CurrentVariation variation = CurrentVariation::kConstant;
  double time_constant_s = 600.0;   // Gauss-Markov correlation time
  double speed_std_m_s = 0.05;      // stationary standard deviation of the speed
  double direction_std_rad = 0.05;  // stationary standard deviation of the direction
};

class CurrentField {
 public:
  CurrentField() = default;
  CurrentField(const CurrentConditions& conditions, std::uint64_t seed);

  // Advances the slowly varying part by dt (exact discretisation of x' = -x/T + w).
  void advance(double dt_s);
  // Current velocity in NED (z component zero).
  Vector3 velocity_ned() const;
  double speed_m_s() const;
  double to_direction_rad() const;

 private:
  CurrentConditions conditions_;
  std::mt19937_64 rng_;
  double speed_deviation_m_s_ = 0.0;
  double direction_deviation_rad_ = 0.0;
};

}  // namespace dp::plant
