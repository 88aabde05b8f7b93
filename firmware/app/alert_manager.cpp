#include "firmware/app/alert_manager.hpp"

namespace dp::app {

namespace {

// The alarm of table index i. O(alarms).
constexpr Alarm alarm_of(std::size_t i) noexcept {
  std::size_t b = 0U;
  while (b + 1U < kAlarmCount && kAlertBase[b + 1U] <= i) {
    ++b;
  }
  return static_cast<Alarm>(b);
}

constexpr bool has_units(Alarm a) noexcept {
  return alarm_unit_kind(a) != nullptr;
}

constexpr bool needs_ack(AlertState s) noexcept {
  return s == AlertState::kActiveUnacknowledged || s == AlertState::kRectifiedUnacknowledged;
}

}  // namespace

void AlertManager::restart_inhibit(TimeNs now_ns, AlarmMask exempt) noexcept {
  started_ns_ = now_ns;
  inhibit_exempt_ = exempt;
}

void AlertManager::reset(TimeNs startup_inhibit_ns, TimeNs cause_hold_ns) noexcept {
  inhibit_exempt_ = 0U;
  startup_inhibit_ns_ = startup_inhibit_ns > 0 ? startup_inhibit_ns : 0;
  cause_hold_ns_ = cause_hold_ns > 0 ? cause_hold_ns : 0;
  started_ns_ = -1;
  last_on_ns_.fill(-1);
  records_.fill(AlertRecord{});
  ring_.fill(AlertChange{});
  sequence_ = 0U;
  standing_ = 0U;
  unacked_.fill(0U);
}

void AlertManager::change(std::size_t index, AlertState to, TimeNs now_ns) noexcept {
  AlertRecord& r = records_[index];
  const Alarm a = alarm_of(index);
  const auto p = static_cast<std::size_t>(alarm_priority(a));
  const AlertState from = r.state;
  if (needs_ack(r.state)) {
    --unacked_[p];
  }
  if (needs_ack(to)) {
    ++unacked_[p];
  }
  if (r.state == AlertState::kNormal && to != AlertState::kNormal) {
    ++standing_;
  } else if (r.state != AlertState::kNormal && to == AlertState::kNormal) {
    --standing_;
  }
  r.state = to;
  ++sequence_;
  AlertChange& c = ring_[sequence_ % kChangeRing];
  c.sequence = sequence_;
  c.alarm = a;
  const std::size_t unit = index - kAlertBase[static_cast<std::size_t>(a)];
  c.unit = has_units(a) ? static_cast<std::uint8_t>(unit) : kNoAlertUnit;
  c.state = to;
  c.previous = from;
  c.priority = alarm_priority(a);
  c.time_ns = now_ns;
}

void AlertManager::update(AlarmMask alarms, const std::array<std::uint32_t, kAlarmCount>& units,
                          TimeNs now_ns) noexcept {
  if (started_ns_ < 0) {
    started_ns_ = now_ns;
  }
  const bool inhibited = now_ns - started_ns_ < startup_inhibit_ns_;
  // The causes that hold, or held less than cause_hold_ns_ ago.
  AlarmMask causes = alarms;
  for (std::size_t b = 0U; b < kAlarmCount; ++b) {
    const AlarmMask bit = AlarmMask{1U} << b;
    if ((alarms & bit) != 0U) {
      last_on_ns_[b] = now_ns;
    } else if (last_on_ns_[b] >= 0 && now_ns - last_on_ns_[b] < cause_hold_ns_) {
      causes |= bit;
    }
  }
  for (std::size_t b = 0U; b < kAlarmCount; ++b) {
    const auto a = static_cast<Alarm>(b);
    const bool caution = alarm_priority(a) == AlertPriority::kCaution;
    for (std::size_t k = 0U; k < alert_unit_capacity(a); ++k) {
      bool on = has_units(a) ? (units[b] & (std::uint32_t{1U} << k)) != 0U
                             : (alarms & alarm_bit(a)) != 0U;
      const std::size_t i = kAlertBase[b] + k;
      AlertRecord& r = records_[i];
      const bool active = r.state == AlertState::kActiveUnacknowledged ||
                          r.state == AlertState::kActiveAcknowledged;
      // Only a new rise waits for the window (a window restarted after a stall leaves the
      // standing alerts as they are).
      if (on && inhibited && !active && (inhibit_exempt_ & alarm_bit(a)) == 0U) {
        if (!r.inhibited) {
          counters_.startup_inhibited.increment();
        }
        r.inhibited = true;
        on = false;  // rises when the window ends, if still present
      }
      if (on && !active && (causes & alarm_causes(a)) != 0U) {
        if (!r.aggregated) {
          counters_.aggregated.increment();
        }
        r.aggregated = true;
        on = false;  // part of its cause's alert; rises if it outlasts the cause
      } else if (!on) {
        r.aggregated = false;
      }
      const bool rose = on && !r.condition;
      r.condition = on;
      if (rose) {
        r.raised_ns = now_ns;
        ++r.raises;
        if (r.state == AlertState::kNormal || r.state == AlertState::kRectifiedUnacknowledged) {
          counters_.raises.increment();
          change(i, caution ? AlertState::kActiveAcknowledged : AlertState::kActiveUnacknowledged,
                 now_ns);
        }
      } else if (!on && r.state == AlertState::kActiveUnacknowledged) {
        change(i, AlertState::kRectifiedUnacknowledged, now_ns);
      } else if (!on && r.state == AlertState::kActiveAcknowledged) {
        change(i, AlertState::kNormal, now_ns);
      }
    }
  }
}

void AlertManager::ack_index(std::size_t index, TimeNs now_ns, std::size_t& done) noexcept {
  const AlertState s = records_[index].state;
  if (s == AlertState::kActiveUnacknowledged) {
    change(index, AlertState::kActiveAcknowledged, now_ns);
  } else if (s == AlertState::kRectifiedUnacknowledged) {
    change(index, AlertState::kNormal, now_ns);
  } else {
    return;
  }
  counters_.acknowledged.increment();
  ++done;
}

std::size_t AlertManager::acknowledge(std::uint8_t alarm_bit, std::uint8_t unit,
                                      TimeNs now_ns) noexcept {
  if (alarm_bit >= kAlarmCount) {
    counters_.ack_unknown.increment();
    return 0U;
  }
  const auto a = static_cast<Alarm>(alarm_bit);
  const std::size_t cap = alert_unit_capacity(a);
  std::size_t first = 0U;
  std::size_t last = cap;  // exclusive
  if (has_units(a) && unit != kNoAlertUnit) {
    if (unit >= cap) {
      counters_.ack_unknown.increment();
      return 0U;
    }
    first = unit;
    last = unit + 1U;
  }
  std::size_t done = 0U;
  for (std::size_t k = first; k < last; ++k) {
    ack_index(kAlertBase[alarm_bit] + k, now_ns, done);
  }
  if (done == 0U) {
    counters_.ack_ignored.increment();
  }
  return done;
}

std::size_t AlertManager::acknowledge_all(TimeNs now_ns) noexcept {
  std::size_t done = 0U;
  for (std::size_t i = 0U; i < kAlertInstances; ++i) {
    ack_index(i, now_ns, done);
  }
  if (done == 0U) {
    counters_.ack_ignored.increment();
  }
  return done;
}

const AlertRecord* AlertManager::record(Alarm a, std::size_t unit) const noexcept {
  const std::size_t i = alert_index(static_cast<std::size_t>(a), unit);
  return i < kAlertInstances ? &records_[i] : nullptr;
}

bool AlertManager::unacknowledged(AlertPriority p) const noexcept {
  const auto i = static_cast<std::size_t>(p);
  return i < unacked_.size() && unacked_[i] > 0U;
}

std::size_t AlertManager::read_changes(std::uint32_t& cursor, std::span<AlertChange> out,
                                       std::uint32_t& lost) const noexcept {
  if (sequence_ - cursor > kChangeRing) {
    const std::uint32_t skipped = sequence_ - cursor - static_cast<std::uint32_t>(kChangeRing);
    lost += skipped;
    cursor += skipped;
  }
  std::size_t n = 0U;
  while (cursor != sequence_ && n < out.size()) {
    ++cursor;
    out[n] = ring_[cursor % kChangeRing];
    ++n;
  }
  return n;
}

bool AlertManager::next_standing(std::size_t& cursor, AlertChange& out) const noexcept {
  if (standing_ == 0U) {
    return false;
  }
  for (std::size_t step = 0U; step < kAlertInstances; ++step) {
    cursor = (cursor + 1U) % kAlertInstances;
    const AlertRecord& r = records_[cursor];
    if (r.state == AlertState::kNormal) {
      continue;
    }
    const Alarm a = alarm_of(cursor);
    out.sequence = 0U;
    out.alarm = a;
    out.unit = has_units(a)
                   ? static_cast<std::uint8_t>(cursor - kAlertBase[static_cast<std::size_t>(a)])
                   : kNoAlertUnit;
    out.state = r.state;
    out.previous = r.state;
    out.priority = alarm_priority(a);
    out.time_ns = r.raised_ns;
    return true;
  }
  return false;
}

}  // namespace dp::app
