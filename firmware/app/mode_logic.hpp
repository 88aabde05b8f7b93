// DP mode logic: STANDBY, DP and DP degraded, with the reaction to each loss. The full table is
// in firmware/app/README.md ("Modes and loss reactions"). Pure logic on health flags: no I/O,
// no heap, O(1) per call.
#pragma once

#include <cstddef>

#include "firmware/app/inputs.hpp"
#include "firmware/app/outputs.hpp"
#include "hal/base/event_counter.hpp"
#include "hal/base/time.hpp"

namespace dp::app {

/// What the mode logic looks at, evaluated by DpNode every cycle.
struct Health {
  bool estimate_valid{false};          ///< estimator initialised and stepping
  bool dead_reckoning{false};          ///< every position reference lost
  bool heading_dead_reckoning{false};  ///< every heading lost
  std::size_t thrusters_configured{0U};
  std::size_t thrusters_available{0U};
  bool operator_alive{false};
  bool sensor_bus_up{true};
  bool control_bus_up{true};
  bool controller_ok{true};  ///< last controller and allocation steps succeeded
};

struct ModeCounters {
  EventCounter engage_accepted;
  EventCounter engage_refused;    ///< DP requested without a valid estimate/thrusters/bus
  EventCounter standby_requests;  ///< operator asked for STANDBY
  EventCounter auto_standby;      ///< the logic dropped DP (estimate invalid, no thrusters)
  EventCounter degraded_entries;  ///< DP -> DP degraded transitions
  EventCounter recoveries;        ///< DP degraded -> DP transitions
};

class ModeLogic {
 public:
  /// no_thruster_grace_ns: how long DP may have no available thruster (with the control bus up)
  /// before it falls to STANDBY (covers E2E re-synchronisation after a bus outage). O(1).
  void init(TimeNs no_thruster_grace_ns) noexcept;

  /// A fresh operator request. Returns true if the mode changed as asked (or already was).
  /// DP is refused (counted) unless the estimate is valid, the control bus is up and at least
  /// one thruster is available. O(1).
  bool request(ModeRequest r, const Health& h, TimeNs now_ns) noexcept;

  /// Once per cycle after request(): automatic transitions (see README). O(1).
  void update(const Health& h, TimeNs now_ns) noexcept;

  [[nodiscard]] DpMode mode() const noexcept { return mode_; }
  [[nodiscard]] bool engaged() const noexcept { return mode_ != DpMode::kStandby; }
  /// True for the one cycle in which DP was entered from STANDBY (restart filters). O(1).
  [[nodiscard]] bool just_engaged() const noexcept { return just_engaged_; }
  void clear_edge() noexcept { just_engaged_ = false; }
  [[nodiscard]] const ModeCounters& counters() const noexcept { return counters_; }
  /// The conditions of DP degraded: a reference in dead reckoning, a bus down, a thruster
  /// unavailable, a controller or allocation step failed. O(1).
  [[nodiscard]] static bool degraded(const Health& h) noexcept;

 private:
  DpMode mode_{DpMode::kStandby};
  TimeNs no_thruster_grace_ns_{2 * kNsPerS};
  TimeNs no_thruster_since_ns_{-1};
  bool just_engaged_{false};
  ModeCounters counters_{};
};

}  // namespace dp::app
