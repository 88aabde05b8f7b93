#include "firmware/app/frame_encoder.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "firmware/math/angles.hpp"
#include "firmware/protocol/signal_codec.hpp"

namespace dp::app {

namespace {

using protocol::MessageSpec;
using protocol::Payload;

constexpr std::array<protocol::E2eSender, dp::kMaxThrusters> make_thruster_senders() noexcept {
  return {protocol::E2eSender{protocol::kIdThrusterCommandBase + 0U},
          protocol::E2eSender{protocol::kIdThrusterCommandBase + 1U},
          protocol::E2eSender{protocol::kIdThrusterCommandBase + 2U},
          protocol::E2eSender{protocol::kIdThrusterCommandBase + 3U},
          protocol::E2eSender{protocol::kIdThrusterCommandBase + 4U},
          protocol::E2eSender{protocol::kIdThrusterCommandBase + 5U},
          protocol::E2eSender{protocol::kIdThrusterCommandBase + 6U},
          protocol::E2eSender{protocol::kIdThrusterCommandBase + 7U}};
}

}  // namespace

FrameEncoder::FrameEncoder() noexcept
    : thruster_tx_{make_thruster_senders()},
      status_tx_{protocol::kIdDpStatus},
      position_tx_{protocol::kIdDpEstimatePosition},
      motion_tx_{protocol::kIdDpEstimateMotion},
      cycle_tx_{protocol::kIdDpCycleStats},
      alert_tx_{protocol::kIdDpAlertEvent},
      version_tx_{protocol::kIdDpVersion},
      setpoint_tx_{protocol::kIdDpSetpoint},
      echo_tx_{protocol::kIdDpCommandEcho},
      environment_tx_{protocol::kIdDpEnvironment},
      datum_tx_{protocol::kIdDpDatum},
      redundancy_tx_{protocol::E2eSender{protocol::kIdDpRedundancyBase + 0U},
                     protocol::E2eSender{protocol::kIdDpRedundancyBase + 1U}} {}

Status FrameEncoder::redundancy(std::uint8_t instance, const RedundancyReport& r,
                                hal::CanFrame& out) noexcept {
  if (instance >= redundancy_tx_.size()) {
    return Status::kInvalidArgument;
  }
  const MessageSpec* m = protocol::match_frame(protocol::kIdDpRedundancyBase + instance, false);
  Payload p{};
  put(*m, "Role", static_cast<double>(r.role), p);
  put(*m, "Health", static_cast<double>(r.health), p);
  put(*m, "Engaged", r.engaged ? 1.0 : 0.0, p);
  put(*m, "SetpointNorth", r.setpoint_north_m, p);
  put(*m, "SetpointEast", r.setpoint_east_m, p);
  put(*m, "SetpointHeading", wrap_to_two_pi(r.setpoint_heading_rad), p);
  return finish(*m, redundancy_tx_[instance], p, out);
}

bool FrameEncoder::follow(std::uint32_t id, std::uint8_t counter) noexcept {
  for (protocol::E2eSender& s : thruster_tx_) {
    if (s.data_id() == id) {
      s.continue_after(counter);
      return true;
    }
  }
  for (protocol::E2eSender* s :
       {&status_tx_, &position_tx_, &motion_tx_, &cycle_tx_, &alert_tx_, &version_tx_,
        &setpoint_tx_, &echo_tx_, &environment_tx_, &datum_tx_}) {
    if (s->data_id() == id) {
      s->continue_after(counter);
      return true;
    }
  }
  return false;
}

void FrameEncoder::put(const MessageSpec& m, const char* signal, double value,
                       Payload& p) noexcept {
  const protocol::SignalSpec* s = m.signal(signal);
  if (s == nullptr) {
    return;  // table/code mismatch: caught by the unit tests
  }
  if (!std::isfinite(value)) {
    counters_.non_finite.increment();
    value = 0.0;
  }
  const double clamped = std::clamp(value, s->minimum, s->maximum);
  if (clamped != value) {
    counters_.clamped.increment();
  }
  (void)protocol::encode(*s, clamped, p);  // in range and finite by construction
}

Status FrameEncoder::finish(const MessageSpec& m, protocol::E2eSender& sender, const Payload& p,
                            hal::CanFrame& out) noexcept {
  Payload q = p;
  const Status st = sender.protect(q, m.dlc);
  if (st != Status::kOk) {
    return st;
  }
  out.id = m.id;
  out.extended = m.extended;
  out.dlc = m.dlc;
  out.data = q;
  counters_.frames.increment();
  return Status::kOk;
}

Status FrameEncoder::thruster_command(std::size_t k, const ThrusterCommand& cmd,
                                      hal::CanFrame& out) noexcept {
  if (k >= dp::kMaxThrusters) {
    return Status::kInvalidArgument;
  }
  const MessageSpec* m = protocol::match_frame(
      protocol::kIdThrusterCommandBase + static_cast<std::uint32_t>(k), false);
  if (m == nullptr) {
    return Status::kInvalidArgument;
  }
  ThrusterCommand c = cmd;
  if (!std::isfinite(c.demand_ratio) || !std::isfinite(c.azimuth_rad)) {
    counters_.non_finite.increment();
    c = ThrusterCommand{};  // disabled, zero: the safe command
  }
  Payload p{};
  put(*m, "Enable", c.enable ? 1.0 : 0.0, p);
  put(*m, "DemandRatio", c.demand_ratio, p);
  put(*m, "Azimuth", wrap_to_two_pi(c.azimuth_rad), p);
  return finish(*m, thruster_tx_[k], p, out);
}

Status FrameEncoder::dp_status(const DpStatus& s, hal::CanFrame& out) noexcept {
  const MessageSpec* m = protocol::match_frame(protocol::kIdDpStatus, false);
  Payload p{};
  put(*m, "Mode", static_cast<double>(s.mode), p);
  // Alarms 0-31 and 32-39 (alarms.hpp kAlarmBits): two fields of one frame.
  put(*m, "ActiveAlarms", static_cast<double>(s.active_alarms & 0xFFFF'FFFFU), p);
  put(*m, "ActiveAlarmsHigh", static_cast<double>((s.active_alarms >> 32U) & 0xFFU), p);
  put(*m, "SaturatedSurge", s.saturated_surge ? 1.0 : 0.0, p);
  put(*m, "SaturatedSway", s.saturated_sway ? 1.0 : 0.0, p);
  put(*m, "SaturatedYaw", s.saturated_yaw ? 1.0 : 0.0, p);
  put(*m, "ConsequenceState", static_cast<double>(s.consequence), p);
  put(*m, "AlarmUnacknowledged", s.alarm_unacknowledged ? 1.0 : 0.0, p);
  put(*m, "WarningUnacknowledged", s.warning_unacknowledged ? 1.0 : 0.0, p);
  return finish(*m, status_tx_, p, out);
}

Status FrameEncoder::command_echo(const CommandEchoReport& c, hal::CanFrame& out) noexcept {
  const MessageSpec* m = protocol::match_frame(protocol::kIdDpCommandEcho, false);
  Payload p{};
  put(*m, "Outcome", static_cast<double>(c.outcome), p);
  put(*m, "ModeRequest", static_cast<double>(c.mode), p);
  put(*m, "Freshness", static_cast<double>(c.freshness), p);
  return finish(*m, echo_tx_, p, out);
}

Status FrameEncoder::setpoint(const SetpointReport& s, hal::CanFrame& out) noexcept {
  const MessageSpec* m = protocol::match_frame(protocol::kIdDpSetpoint, false);
  Payload p{};
  put(*m, "SetpointNorth", s.north_m, p);
  put(*m, "SetpointEast", s.east_m, p);
  put(*m, "SetpointHeading", wrap_to_two_pi(s.heading_rad), p);
  return finish(*m, setpoint_tx_, p, out);
}

Status FrameEncoder::estimate_position(const EstimateReport& e, hal::CanFrame& out) noexcept {
  const MessageSpec* m = protocol::match_frame(protocol::kIdDpEstimatePosition, false);
  Payload p{};
  put(*m, "EstNorth", e.north_m, p);
  put(*m, "EstEast", e.east_m, p);
  return finish(*m, position_tx_, p, out);
}

Status FrameEncoder::estimate_motion(const EstimateReport& e, hal::CanFrame& out) noexcept {
  const MessageSpec* m = protocol::match_frame(protocol::kIdDpEstimateMotion, false);
  Payload p{};
  put(*m, "EstHeading", wrap_to_two_pi(e.heading_rad), p);
  put(*m, "EstSurgeSpeed", e.surge_m_s, p);
  put(*m, "EstSwaySpeed", e.sway_m_s, p);
  return finish(*m, motion_tx_, p, out);
}

Status FrameEncoder::cycle_stats(const CycleStatsReport& c, hal::CanFrame& out) noexcept {
  const MessageSpec* m = protocol::match_frame(protocol::kIdDpCycleStats, false);
  Payload p{};
  put(*m, "CycleTimeP99", c.cycle_time_p99_us, p);
  put(*m, "LatenessP99", c.lateness_p99_us, p);
  put(*m, "Overruns", static_cast<double>(c.overruns), p);
  return finish(*m, cycle_tx_, p, out);
}

Status FrameEncoder::environment(const EnvironmentReport& e, hal::CanFrame& out) noexcept {
  const MessageSpec* m = protocol::match_frame(protocol::kIdDpEnvironment, false);
  Payload p{};
  put(*m, "Valid", e.valid ? 1.0 : 0.0, p);
  put(*m, "BiasNorth", e.bias_north_N, p);
  put(*m, "BiasEast", e.bias_east_N, p);
  put(*m, "BiasYaw", e.bias_yaw_Nm, p);
  return finish(*m, environment_tx_, p, out);
}

Status FrameEncoder::datum(const DatumReport& d, hal::CanFrame& out) noexcept {
  const MessageSpec* m = protocol::match_frame(protocol::kIdDpDatum, false);
  Payload p{};
  put(*m, "Latitude", d.latitude_deg, p);
  put(*m, "Longitude", d.longitude_deg, p);
  put(*m, "Follows", d.follows ? 1.0 : 0.0, p);
  return finish(*m, datum_tx_, p, out);
}

Status FrameEncoder::alert_event(const AlertChange& c, bool repeat, hal::CanFrame& out) noexcept {
  const MessageSpec* m = protocol::match_frame(protocol::kIdDpAlertEvent, false);
  Payload p{};
  // The field counts 0.1 s in 24 bits; the time wraps there (a receiver unwraps).
  constexpr std::int64_t kWrapTicks = std::int64_t{1} << 24U;
  const std::int64_t ticks = (c.time_ns < 0 ? 0 : c.time_ns / (100 * kNsPerMs)) % kWrapTicks;
  put(*m, "State", static_cast<double>(c.state), p);
  put(*m, "Repeat", repeat ? 1.0 : 0.0, p);
  put(*m, "AlertId", static_cast<double>(c.alarm), p);
  put(*m, "Unit", static_cast<double>(c.unit), p);
  put(*m, "Priority", static_cast<double>(c.priority), p);
  put(*m, "Time", static_cast<double>(ticks) * 0.1, p);
  return finish(*m, alert_tx_, p, out);
}

Status FrameEncoder::version(const VersionFields& v, hal::CanFrame& out) noexcept {
  const MessageSpec* m = protocol::match_frame(protocol::kIdDpVersion, false);
  Payload p{};
  put(*m, "Dirty", v.dirty ? 1.0 : 0.0, p);
  put(*m, "CommitKnown", v.commit_known ? 1.0 : 0.0, p);
  put(*m, "Major", static_cast<double>(v.major), p);
  put(*m, "Minor", static_cast<double>(v.minor), p);
  put(*m, "Patch", static_cast<double>(v.patch), p);
  put(*m, "Commit", static_cast<double>(v.commit & 0x0FFF'FFFFU), p);
  return finish(*m, version_tx_, p, out);
}

Status FrameEncoder::heartbeat(std::uint8_t node, std::uint8_t state, hal::CanFrame& out) noexcept {
  if (node > 127U) {
    return Status::kInvalidArgument;
  }
  out.id = protocol::kIdHeartbeatBase + node;
  out.extended = false;
  out.dlc = 1U;
  out.data = {};
  out.data[0] = state;
  return Status::kOk;
}

}  // namespace dp::app
