// Typed outputs of one control cycle, before encoding (see frame_encoder.hpp).
#pragma once

#include <array>
#include <cstdint>

#include "firmware/protocol/message_spec.hpp"

namespace dp::app {

struct ThrusterCommand {
  bool enable{false};
  double demand_ratio{0.0};  ///< thrust over rated thrust, -1..1
  double azimuth_rad{0.0};   ///< [0, 2 pi); ignored by fixed thrusters
};

enum class DpMode : std::uint8_t { kStandby = 0, kDynamicPositioning = 1, kDpDegraded = 2 };

enum class ConsequenceState : std::uint8_t { kNotEvaluated = 0, kOk = 1, kAlarm = 2 };

struct DpStatus {
  DpMode mode{DpMode::kStandby};
  std::uint32_t active_alarms{0U};  ///< bit field, see firmware/app/alarms.hpp
  bool saturated_surge{false};
  bool saturated_sway{false};
  bool saturated_yaw{false};
  ConsequenceState consequence{ConsequenceState::kNotEvaluated};
  bool alarm_unacknowledged{false};    ///< an alert of priority alarm awaits acknowledgement
  bool warning_unacknowledged{false};  ///< an alert of priority warning awaits acknowledgement
};

struct EstimateReport {
  double north_m{0.0};
  double east_m{0.0};
  double heading_rad{0.0};
  double surge_m_s{0.0};
  double sway_m_s{0.0};
};

struct CycleStatsReport {
  double cycle_time_p99_us{0.0};
  double lateness_p99_us{0.0};
  std::uint32_t overruns{0U};
};

struct Outputs {
  std::array<ThrusterCommand, dp::kMaxThrusters> thruster{};
  DpStatus status{};
  EstimateReport estimate{};
  CycleStatsReport cycle{};
};

}  // namespace dp::app
