// Thruster command versus feedback (issue 13). A drive that stops following its command
// without knowing it (thrust stuck, drive-off, azimuth stuck, feedback frozen while the unit
// moves) still reports Ready and no Fault, so the reported state cannot find it. Per unit, the
// monitor runs the drive's expected response to what was sent to it (the thruster file's
// first-order lag, then its thrust rate limit; the azimuth slewed at its slew rate the short
// way round, as the drives and the plant do) and compares the feedback with it. A real drive's
// lag is known roughly, so the thrust is expected within the envelope of two responses, with
// the time constant divided and multiplied by time_constant_spread:
// - thrust: the feedback outside that envelope by more than thrust_tolerance_ratio (of the
//   rated thrust) for hold_ns;
// - azimuth (azimuth units): |feedback - expected| > azimuth_tolerance_rad for hold_ns;
// - frozen: the fed-back thrust is bit-identical for freeze_ns while it is further than
//   freeze_span_ratio from what the unit was sent all along (a drive away from its target
//   moves, and its feedback with it; a stuck drive and a frozen feedback look alike on the
//   bus). freeze_span_ratio must exceed the drive's own feedback resolution.
// A unit that fails a check is latched "mismatch": DpNode takes it out of the allocation and
// sends it Enable = 0 (the stop request) until the operator resets it (ModeRequest
// ResetThrusters, `dpctl reset-thrusters`). A unit is watched only while it is commanded
// (Enable = 1) and its feedback is valid, ready and not faulted; otherwise the expected response
// is re-seeded from the feedback. O(1) per unit and cycle, no heap.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/allocation/thruster_config.hpp"
#include "firmware/app/alarm_delay.hpp"
#include "firmware/app/inputs.hpp"
#include "firmware/app/outputs.hpp"
#include "firmware/common/capacity.hpp"
#include "hal/base/event_counter.hpp"
#include "hal/base/status.hpp"
#include "hal/base/time.hpp"

namespace dp::app {

struct ThrusterMonitorConfig {
  double thrust_tolerance_ratio{0.1};  ///< (0, 2]: of the rated (max forward) thrust
  double time_constant_spread{2.0};    ///< [1, 10]: the drive's lag is T/spread .. T x spread
  double azimuth_tolerance_rad{0.35};  ///< (0, pi]
  TimeNs hold_ns{2 * kNsPerS};         ///< >= 0: a mismatch must last this long
  TimeNs freeze_ns{3 * kNsPerS};       ///< > 0: identical feedback this long ...
  double freeze_span_ratio{0.01};      ///< (0, 2]: ... while this far from the command
};

/// Why a unit was latched.
/// kRestored: latched before a restart of dpfw (persisted state); only the operator's reset
/// clears it.
enum class ThrusterMismatch : std::uint8_t {
  kNone = 0,
  kThrust = 1,
  kAzimuth = 2,
  kFrozen = 3,
  kRestored = 4
};

struct ThrusterMonitorCounters {
  EventCounter detections;  ///< units latched (each latch once)
  EventCounter resets;      ///< operator resets that cleared a latch
};

class ThrusterMonitor {
 public:
  /// kInvalidArgument for a field out of range or a thruster without a positive rating, rate
  /// limit (and slew rate for azimuths) or with a negative time constant. O(thrusters).
  [[nodiscard]] Status init(const ThrusterMonitorConfig& cfg,
                            const allocation::AllocatorConfig& thrusters) noexcept;
  /// Unit k, once per cycle: `sent` is the command sent to it in the previous cycle (what the
  /// drive now follows), `usable` whether its feedback is valid, ready and not faulted, `fb`
  /// that feedback. The elapsed time is measured from the previous call. O(1).
  void update(std::size_t k, const ThrusterCommand& sent, bool usable, const ThrusterFeedback& fb,
              TimeNs now_ns) noexcept;
  /// Unit k is latched (k out of range: false). O(1).
  [[nodiscard]] bool mismatch(std::size_t k) const noexcept {
    return k < kMaxThrusters && units_[k].cause != ThrusterMismatch::kNone;
  }
  [[nodiscard]] ThrusterMismatch cause(std::size_t k) const noexcept {
    return k < kMaxThrusters ? units_[k].cause : ThrusterMismatch::kNone;
  }
  /// Latches unit k as found before a restart (kRestored); k out of range: ignored. O(1).
  void restore_latch(std::size_t k) noexcept;
  /// Operator reset: every latch cleared, every unit re-seeded at its next update; true if a
  /// latch was cleared (the panel repeats the request in several frames). O(thrusters).
  bool reset() noexcept;
  [[nodiscard]] const ThrusterMonitorCounters& counters() const noexcept { return counters_; }

 private:
  struct Unit {
    bool watching{false};
    TimeNs last_ns{0};
    double slow_ratio{0.0};  ///< expected thrust, time constant x spread
    double fast_ratio{0.0};  ///< expected thrust, time constant / spread
    double expected_azimuth_rad{0.0};
    AlarmDelay thrust_delay{};
    AlarmDelay azimuth_delay{};
    double last_fb_ratio{0.0};
    TimeNs fb_changed_ns{0};  ///< the feedback last changed, or was at the command
    ThrusterMismatch cause{ThrusterMismatch::kNone};
  };
  void seed(Unit& u, const ThrusterFeedback& fb, TimeNs now_ns) const noexcept;

  ThrusterMonitorConfig cfg_{};
  allocation::AllocatorConfig thrusters_{};
  std::array<Unit, kMaxThrusters> units_{};
  ThrusterMonitorCounters counters_{};
};

}  // namespace dp::app
