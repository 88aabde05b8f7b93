#include "firmware/app/field_reader.hpp"

#include <cmath>

#include "firmware/protocol/signal_codec.hpp"

namespace dp::app {

bool FieldReader::read(const char* signal_name, double& out) noexcept {
  const protocol::SignalSpec* s = message_->signal(signal_name);
  if (s == nullptr) {
    return false;
  }
  const protocol::DecodedSignal d = protocol::decode(*s, *payload_);
  if (d.state == protocol::SignalState::kNotAvailable) {
    counters_->not_available.increment();
    return false;
  }
  if (d.state == protocol::SignalState::kError) {
    counters_->field_error.increment();
    return false;
  }
  // Half a raw step of tolerance: the extreme raw values decode to the DBC limits only up to
  // rounding (32767 * 0.1 = 3276.7000000000003 > 3276.7).
  const double tol = 0.5 * std::fabs(s->factor);
  if (!std::isfinite(d.value) || d.value < s->minimum - tol || d.value > s->maximum + tol) {
    counters_->out_of_range.increment();
    return false;
  }
  out = d.value;
  return true;
}

double FieldReader::optional(const char* signal_name, double fallback) const noexcept {
  const protocol::SignalSpec* s = message_->signal(signal_name);
  if (s == nullptr) {
    return fallback;
  }
  const protocol::DecodedSignal d = protocol::decode(*s, *payload_);
  return d.state == protocol::SignalState::kValid ? d.value : fallback;
}

}  // namespace dp::app
