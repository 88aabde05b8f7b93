// MRU plausibility (issue 13): roll and pitch feed the lever-arm correction of every GNSS
// antenna (the antennas sit 16-22 m above the CO), so one wrong attitude sample moves every
// position reference at once and the position checks then reject them all. Each new sample is
// compared with the last accepted one: a roll or pitch change larger than
// margin_rad + max_rate_rad_s x (time since that sample) is a spike, which a ship's hull cannot
// make; the sample is dropped and the last accepted one kept. After max_rejected_in_row
// rejections in a row the new level is accepted (a real change, e.g. after an outage, must not be
// refused for ever). fault() stays true for fault_hold_ns after a rejection: DpNode raises
// attitude_sensor_fault. O(1), no heap.
#pragma once

#include <cstdint>

#include "firmware/app/inputs.hpp"
#include "hal/base/event_counter.hpp"
#include "hal/base/status.hpp"
#include "hal/base/time.hpp"

namespace dp::app {

struct AttitudeCheckConfig {
  double max_rate_rad_s{0.52};           ///< > 0: fastest roll/pitch rate the hull can make
  double margin_rad{0.0175};             ///< >= 0: noise and resolution allowance per sample
  std::uint32_t max_rejected_in_row{3};  ///< >= 1
  TimeNs fault_hold_ns{10 * kNsPerS};    ///< >= 0
};

struct AttitudeCheckCounters {
  EventCounter spikes_rejected;  ///< samples dropped
  EventCounter reseeds;          ///< too many in a row: the new level accepted
};

class AttitudeCheck {
 public:
  /// kInvalidArgument for a non-finite or out-of-range field. O(1).
  [[nodiscard]] Status init(const AttitudeCheckConfig& cfg) noexcept;
  /// A new sample received at received_ns (call once per sample). O(1).
  void on_sample(const AttitudeSample& s, TimeNs received_ns) noexcept;
  /// The sample the estimator may use: the last accepted one. O(1).
  [[nodiscard]] const AttitudeSample& accepted() const noexcept { return accepted_; }
  /// A rejection within fault_hold_ns. O(1).
  [[nodiscard]] bool fault(TimeNs now_ns) const noexcept;
  [[nodiscard]] const AttitudeCheckCounters& counters() const noexcept { return counters_; }

 private:
  AttitudeCheckConfig cfg_{};
  AttitudeSample accepted_{};
  TimeNs accepted_ns_{-1};
  std::uint32_t rejected_in_row_{0};
  TimeNs last_hit_ns_{-1};
  AttitudeCheckCounters counters_{};
};

}  // namespace dp::app
