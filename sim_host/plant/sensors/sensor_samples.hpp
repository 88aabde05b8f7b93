// Typed, timestamped sensor samples the plant emits (SIL reads them in-process; a HIL plant
// process encodes them as NMEA 2000 / CAN frames).
#pragma once

#include <vector>

namespace dp::plant {

struct GnssSample {
  double time_s;
  int receiver;  // index into the sensor configuration
  double latitude_deg;
  double longitude_deg;
};

struct GyroSample {
  double time_s;
  int gyro;
  double heading_rad;  // true heading, [0, 2 pi)
};

struct RateOfTurnSample {
  double time_s;
  double rate_rad_s;  // psi_dot
};

struct MruSample {
  double time_s;
  int mru;
  double roll_rad;
  double pitch_rad;
};

struct AnemometerSample {
  double time_s;
  double apparent_speed_m_s;
  double apparent_angle_rad;  // where the apparent wind comes FROM, relative to the bow,
                              // clockwise (to starboard) positive, [0, 2 pi)
};

// All samples produced during one Plant::step, in time order per type.
struct SensorSamples {
  std::vector<GnssSample> gnss;
  std::vector<GyroSample> gyro;
  std::vector<RateOfTurnSample> rate_of_turn;
  std::vector<MruSample> mru;
  std::vector<AnemometerSample> anemometer;

  void clear() {
    gnss.clear();
    gyro.clear();
    rate_of_turn.clear();
    mru.clear();
    anemometer.clear();
  }
};

}  // namespace dp::plant
