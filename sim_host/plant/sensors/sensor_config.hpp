// Sensor configuration ("format": "dp-plant sensors 1"): rates, white-noise standard deviations
// and constant biases, antenna and masthead lever arms (body axes from the CO).
#pragma once

#include <string>
#include <vector>

#include "sim_host/plant/core/load_result.hpp"
#include "sim_host/plant/core/types.hpp"
#include "sim_host/plant/io/json_fields.hpp"
#include "sim_host/plant/sensors/flat_earth.hpp"

namespace dp::plant {

struct GnssConfig {
  std::string id;
  double rate_hz = 1.0;
  Vector3 lever_arm_m = Vector3::Zero();
  double noise_std_m = 0.0;
  double bias_north_m = 0.0;
  double bias_east_m = 0.0;
};

struct GyroConfig {
  std::string id;
  double rate_hz = 10.0;
  double noise_std_rad = 0.0;
  double bias_rad = 0.0;
};

struct RateOfTurnConfig {
  bool present = false;
  double rate_hz = 10.0;
  double noise_std_rad_s = 0.0;
  double bias_rad_s = 0.0;
};

struct MruConfig {
  std::string id;
  double rate_hz = 10.0;
  double noise_std_rad = 0.0;
  double roll_bias_rad = 0.0;
  double pitch_bias_rad = 0.0;
};

struct AnemometerConfig {
  bool present = false;
  double rate_hz = 1.0;
  Vector3 position_m = Vector3::Zero();  // masthead, body axes (z negative = above the CO)
  double speed_noise_std_m_s = 0.0;
  double angle_noise_std_rad = 0.0;
};

struct SensorSuiteConfig {
  GeodeticDatum datum;
  std::vector<GnssConfig> gnss;  // up to 3
  std::vector<GyroConfig> gyro;  // up to 3
  RateOfTurnConfig rate_of_turn;
  std::vector<MruConfig> mru;
  AnemometerConfig anemometer;
};

LoadResult<SensorSuiteConfig> load_sensor_config(const std::string& path);
LoadResult<SensorSuiteConfig> parse_sensor_config(const io::Json& doc, const std::string& file);

}  // namespace dp::plant
