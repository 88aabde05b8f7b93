// Wind sensor plausibility (issue 13): the anemometer's apparent wind feeds the wind
// feed-forward, so a wrong reading pushes the ship directly. Two checks on each new sample:
// - spike: the speed differs from the last accepted sample by more than max_step_m_s (gusts
//   change the 1 Hz reading by a few m/s; a 30 m/s step is not weather). The sample is
//   dropped and the last accepted one kept; after max_rejected_in_row rejections in a row the
//   sensor counts as faulty (a real step is then accepted: the check re-seeds on it).
// - freeze: freeze_samples samples in a row identical in speed and angle to the bit (a real
//   anemometer's noise and the codec's resolution make exact repeats over ten samples
//   implausible); the feed-forward stops until the value moves again.
// While a check is in force and for fault_hold_ns after, fault() is true: DpNode raises
// wind_sensor_fault and switches the wind feed-forward off (a frozen sample) or keeps the
// last accepted one (a single rejected spike). O(1), no heap.
#pragma once

#include <cstdint>

#include "firmware/app/inputs.hpp"
#include "hal/base/event_counter.hpp"
#include "hal/base/status.hpp"
#include "hal/base/time.hpp"

namespace dp::app {

struct WindCheckConfig {
  double max_step_m_s{15.0};             ///< > 0: larger speed change between samples = spike
  std::uint32_t max_rejected_in_row{3};  ///< >= 1: then the sensor is faulty, re-seed
  std::uint32_t freeze_samples{10};      ///< >= 2 identical samples in a row = frozen
  TimeNs fault_hold_ns{10 * kNsPerS};    ///< >= 0: fault() stays this long after the last hit
};

struct WindCheckCounters {
  EventCounter spikes_rejected;  ///< samples dropped by the step check
  EventCounter freezes;          ///< transitions into "frozen"
  EventCounter reseeds;          ///< too many rejections in a row: the new level accepted
};

class WindCheck {
 public:
  /// kInvalidArgument for a non-finite or out-of-range field. O(1).
  [[nodiscard]] Status init(const WindCheckConfig& cfg) noexcept;
  /// A new sample (call once per received sample). O(1).
  void on_sample(const WindSample& s, TimeNs now_ns) noexcept;
  /// The sample the feed-forward may use: the last accepted one. O(1).
  [[nodiscard]] const WindSample& accepted() const noexcept { return accepted_; }
  /// False while frozen or before any sample was accepted. O(1).
  [[nodiscard]] bool usable() const noexcept { return have_accepted_ && !frozen_; }
  /// A check hit within fault_hold_ns (or frozen now). O(1).
  [[nodiscard]] bool fault(TimeNs now_ns) const noexcept;
  [[nodiscard]] const WindCheckCounters& counters() const noexcept { return counters_; }

 private:
  WindCheckConfig cfg_{};
  WindSample accepted_{};
  WindSample last_{};
  bool have_accepted_{false};
  bool have_last_{false};
  bool frozen_{false};
  std::uint32_t repeats_{0};
  std::uint32_t rejected_in_row_{0};
  TimeNs last_hit_ns_{-1};
  WindCheckCounters counters_{};
};

}  // namespace dp::app
