// FieldReader: reads the signals of one received frame by name and counts every field that
// makes the sample unusable, so that decode code only says which fields it needs. Used for
// both buses (the sensor registry's decode functions and the control-bus frames).
#pragma once

#include "firmware/protocol/message_spec.hpp"
#include "firmware/protocol/signal_codec.hpp"
#include "hal/base/event_counter.hpp"

namespace dp::app {

/// Why fields were unusable; never decrease.
struct FieldCounters {
  EventCounter not_available;  ///< a needed field coded "not available"
  EventCounter field_error;    ///< a needed field coded "error"
  EventCounter out_of_range;   ///< decoded value outside its physical range
};

class FieldReader {
 public:
  FieldReader(const protocol::MessageSpec& message, const protocol::Payload& payload,
              FieldCounters& counters) noexcept
      : message_{&message}, payload_{&payload}, counters_{&counters} {}

  /// A needed field: false (and counted) if not available, error, not finite or outside the
  /// DBC range (half a raw step of tolerance). False uncounted if the message has no such
  /// signal (table and code disagree: the unit tests catch that). O(signals).
  [[nodiscard]] bool read(const char* signal_name, double& out) noexcept;

  /// An optional field: its value if valid, else `fallback`; never counted. O(signals).
  [[nodiscard]] double optional(const char* signal_name, double fallback) const noexcept;

  [[nodiscard]] const protocol::MessageSpec& message() const noexcept { return *message_; }

 private:
  const protocol::MessageSpec* message_;
  const protocol::Payload* payload_;
  FieldCounters* counters_;
};

}  // namespace dp::app
