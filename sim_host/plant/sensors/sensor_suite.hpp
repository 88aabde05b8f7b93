// Samples the vessel's truth into sensor readings at each sensor's rate: GNSS antenna positions
// with lever arms (so roll and pitch move the antenna), gyro headings, rate of turn, MRU
// roll/pitch and the masthead anemometer's apparent wind. White noise and constant bias per
// sensor; each sensor has its own engine seeded from (seed, sensor), so results do not depend
// on which other sensors are configured.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "sim_host/plant/core/types.hpp"
#include "sim_host/plant/environment/wind_field.hpp"
#include "sim_host/plant/sensors/sensor_config.hpp"
#include "sim_host/plant/sensors/sensor_samples.hpp"

namespace dp::plant {

class SensorSuite {
 public:
  SensorSuite() = default;
  SensorSuite(const SensorSuiteConfig& config, std::uint64_t seed);

  // Emits the samples due at time t (those whose next sample time is <= t + epsilon).
  void sample(double time_s, const Vector6& eta, const Vector6& nu, const WindField& wind,
              SensorSamples& out);

  const SensorSuiteConfig& config() const { return config_; }

 private:
  struct Channel {
    double period_s;
    double next_time_s;
    std::mt19937_64 rng;
    bool due(double t) const { return t + 1e-9 >= next_time_s; }
    void advance(double t) {
      while (next_time_s <= t + 1e-9) {
        next_time_s += period_s;
      }
    }
  };
  static Channel make_channel(double rate_hz, std::uint64_t seed, std::uint64_t salt);

  SensorSuiteConfig config_;
  std::vector<Channel> gnss_;
  std::vector<Channel> gyro_;
  Channel rot_{};
  std::vector<Channel> mru_;
  Channel anemometer_{};
};

}  // namespace dp::plant
