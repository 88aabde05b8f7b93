// AlarmDelay: a condition becomes an alarm only once it has held without a break for a set
// time (IEC 62923-1's "alert delay" for conditions that flicker at noise level). A condition
// that clears restarts the delay; a delay of 0 passes the condition through unchanged.
// O(1) everywhere, no heap.
#pragma once

#include "hal/base/time.hpp"

namespace dp::app {

class AlarmDelay {
 public:
  /// Feeds this cycle's raw condition; returns true while it has held for at least delay_ns
  /// (continuously, up to and including now_ns). O(1).
  [[nodiscard]] bool update(bool condition, TimeNs now_ns, TimeNs delay_ns) noexcept {
    if (!condition) {
      since_ns_ = -1;
      return false;
    }
    if (since_ns_ < 0) {
      since_ns_ = now_ns;
    }
    return now_ns - since_ns_ >= delay_ns;
  }
  void reset() noexcept { since_ns_ = -1; }
  /// Start of the present unbroken spell of the condition, -1 when it is not active. O(1).
  [[nodiscard]] TimeNs since_ns() const noexcept { return since_ns_; }

 private:
  TimeNs since_ns_{-1};
};

}  // namespace dp::app
