// AlarmDelay: a condition becomes an alarm only once it has held without a break for a set
// time (IEC 62923-1's "alert delay" for conditions that flicker at noise level). A condition
// that clears restarts the delay; a delay of 0 passes the condition through unchanged. An
// optional hold keeps the alarm for a while after its condition went (an off-delay).
// O(1) everywhere, no heap.
#pragma once

#include "hal/base/time.hpp"

namespace dp::app {

class AlarmDelay {
 public:
  /// Feeds this cycle's raw condition; returns true once it has held for at least delay_ns
  /// (continuously, up to and including now_ns), and then until it has been absent for
  /// hold_ns (an off-delay: a fault seen by a vote or a gate comes and goes at noise level
  /// while it lasts; 0 clears at once). O(1).
  [[nodiscard]] bool update(bool condition, TimeNs now_ns, TimeNs delay_ns,
                            TimeNs hold_ns = 0) noexcept {
    if (!condition) {
      since_ns_ = -1;
      if (active_ && now_ns - last_on_ns_ >= hold_ns) {
        active_ = false;
      }
      return active_;
    }
    if (since_ns_ < 0) {
      since_ns_ = now_ns;
    }
    if (active_ || now_ns - since_ns_ >= delay_ns) {
      active_ = true;
      last_on_ns_ = now_ns;
    }
    return active_;
  }
  void reset() noexcept {
    since_ns_ = -1;
    active_ = false;
  }
  /// Start of the present unbroken spell of the condition, -1 when it is not active. O(1).
  [[nodiscard]] TimeNs since_ns() const noexcept { return since_ns_; }

 private:
  TimeNs since_ns_{-1};
  TimeNs last_on_ns_{0};  ///< last cycle the alarm was on with its condition present
  bool active_{false};
};

}  // namespace dp::app
