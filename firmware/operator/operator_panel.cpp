#include "firmware/operator/operator_panel.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "firmware/app/frame_encoder.hpp"
#include "firmware/math/angles.hpp"
#include "firmware/protocol/message_spec.hpp"
#include "firmware/protocol/signal_codec.hpp"

namespace dp::op {

namespace {

using protocol::MessageSpec;
using protocol::Payload;

void put(const MessageSpec& m, const char* name, double v, Payload& p) noexcept {
  const protocol::SignalSpec* s = m.signal(name);
  if (s == nullptr) {
    return;
  }
  const double c = std::isfinite(v) ? std::clamp(v, s->minimum, s->maximum) : 0.0;
  (void)protocol::encode(*s, c, p);  // finite and in range by construction
}

double get(const MessageSpec& m, const char* name, const Payload& p) noexcept {
  const protocol::SignalSpec* s = m.signal(name);
  if (s == nullptr) {
    return 0.0;
  }
  return protocol::decode(*s, p).value;
}

// E2E-protects payload p of message m into frame out (an 11-bit control-bus frame). O(dlc).
Status protect_into(protocol::E2eSender& sender, const MessageSpec& m, Payload& p,
                    hal::CanFrame& out) noexcept {
  const Status st = sender.protect(p, m.dlc);
  if (st != Status::kOk) {
    return st;
  }
  out.id = m.id;
  out.extended = false;
  out.dlc = m.dlc;
  out.data = p;
  return Status::kOk;
}

}  // namespace

Status encode_operator_command(protocol::E2eSender& sender, ModeRequest mode, double north_m,
                               double east_m, double heading_rad, hal::CanFrame& out) noexcept {
  const MessageSpec* m = protocol::match_frame(protocol::kIdOperatorCommand, false);
  if (m == nullptr || !std::isfinite(north_m) || !std::isfinite(east_m) ||
      !std::isfinite(heading_rad)) {
    return Status::kNotFinite;
  }
  Payload p{};
  put(*m, "ModeRequest", static_cast<double>(mode), p);
  put(*m, "SetpointNorth", north_m, p);
  put(*m, "SetpointEast", east_m, p);
  put(*m, "SetpointHeading", wrap_to_two_pi(heading_rad), p);
  return protect_into(sender, *m, p, out);
}

Status encode_alert_acknowledge(protocol::E2eSender& sender, const app::AlertAcknowledgement& ack,
                                hal::CanFrame& out) noexcept {
  const MessageSpec* m = protocol::match_frame(protocol::kIdAlertAcknowledge, false);
  if (m == nullptr) {
    return Status::kInvalidArgument;
  }
  Payload p{};
  put(*m, "Scope", ack.all ? 1.0 : 0.0, p);
  put(*m, "AlertId", static_cast<double>(ack.alarm_bit), p);
  put(*m, "Unit", static_cast<double>(ack.unit), p);
  return protect_into(sender, *m, p, out);
}

Status OperatorPanel::init(hal::CanBus& control_bus) noexcept {
  return init(control_bus, OperatorPanelConfig{});
}

Status OperatorPanel::init(hal::CanBus& control_bus, const OperatorPanelConfig& config) noexcept {
  initialised_ = false;
  if (config.heartbeat_period_ns <= 0 || config.command_deadline_ns <= 0 ||
      config.mode_repeat == 0U || config.e2e_timeout_ns <= 0 ||
      config.dpfw_heartbeat_timeout_ns <= 0 || config.max_frames_per_cycle == 0U) {
    return Status::kInvalidArgument;
  }
  protocol::E2eReceiverConfig rc{};
  rc.timeout_ns = config.e2e_timeout_ns;
  rc.data_id = static_cast<std::uint16_t>(protocol::kIdDpStatus);
  Status st = status_rx_.init(rc);
  rc.data_id = static_cast<std::uint16_t>(protocol::kIdDpEstimatePosition);
  st = st == Status::kOk ? position_rx_.init(rc) : st;
  rc.data_id = static_cast<std::uint16_t>(protocol::kIdDpEstimateMotion);
  st = st == Status::kOk ? motion_rx_.init(rc) : st;
  rc.data_id = static_cast<std::uint16_t>(protocol::kIdDpCycleStats);
  st = st == Status::kOk ? cycle_rx_.init(rc) : st;
  rc.data_id = static_cast<std::uint16_t>(protocol::kIdDpSetpoint);
  st = st == Status::kOk ? setpoint_rx_.init(rc) : st;
  {
    protocol::E2eReceiverConfig ec = rc;
    ec.data_id = static_cast<std::uint16_t>(protocol::kIdDpCommandEcho);
    ec.sync_frames = 1U;
    ec.max_delta = 14U;  // sporadic: gaps between our commands are not losses
    st = st == Status::kOk ? echo_rx_.init(ec) : st;
  }
  for (std::size_t k = 0U; k < dp::kMaxThrusters; ++k) {
    rc.data_id = static_cast<std::uint16_t>(protocol::kIdThrusterCommandBase + k);
    st = st == Status::kOk ? thr_cmd_rx_[k].init(rc) : st;
    rc.data_id = static_cast<std::uint16_t>(protocol::kIdThrusterFeedbackBase + k);
    st = st == Status::kOk ? thr_fb_rx_[k].init(rc) : st;
  }
  // Alert events are sporadic (nothing while every alert is normal): the first frame after a
  // silence is taken (the CRC still guards it, a counter gap still drops it).
  rc.data_id = static_cast<std::uint16_t>(protocol::kIdDpAlertEvent);
  rc.sync_frames = 1U;
  st = st == Status::kOk ? alert_rx_.init(rc) : st;
  // DpVersion comes once per second: the first one is shown, three missed make it stale.
  rc.data_id = static_cast<std::uint16_t>(protocol::kIdDpVersion);
  rc.timeout_ns = std::max(config.e2e_timeout_ns, 3 * kNsPerS);
  st = st == Status::kOk ? version_rx_.init(rc) : st;
  rc.data_id = static_cast<std::uint16_t>(protocol::kIdDpEnvironment);
  st = st == Status::kOk ? environment_rx_.init(rc) : st;
  rc.data_id = static_cast<std::uint16_t>(protocol::kIdDpDatum);
  st = st == Status::kOk ? datum_rx_.init(rc) : st;
  if (st != Status::kOk) {
    return Status::kInvalidArgument;
  }
  bus_ = &control_bus;
  cfg_ = config;
  have_request_ = false;
  one_shot_ = false;
  next_heartbeat_ns_ = 0;
  view_ = DpStatusView{};
  alerts_.fill(AlertView{});
  ack_pending_ = false;
  sent_count_ = 0U;
  last_command_ns_ = -1;
  signing_ = security::key_provisioned(config.operator_key) &&
             signer_.init(config.operator_key) == Status::kOk;
  initialised_ = true;
  return Status::kOk;
}

void OperatorPanel::request(ModeRequest mode, double north_m, double east_m,
                            double heading_rad) noexcept {
  have_request_ = true;
  one_shot_ = false;
  if (mode != ModeRequest::kNoChange) {
    mode_ = mode;
    mode_left_ = cfg_.mode_repeat;
  }
  north_m_ = north_m;
  east_m_ = east_m;
  heading_rad_ = heading_rad;
}

void OperatorPanel::request_reset_thrusters() noexcept {
  one_shot_ = !have_request_;
  have_request_ = true;
  mode_ = ModeRequest::kResetThrusters;
  mode_left_ = cfg_.mode_repeat;
}

void OperatorPanel::request_acknowledge(std::uint8_t alarm_bit, std::uint8_t unit,
                                        bool all) noexcept {
  ack_.all = all;
  ack_.alarm_bit = alarm_bit;
  ack_.unit = unit;
  ack_pending_ = true;
}

void OperatorPanel::take_alert_event(const MessageSpec& m, const hal::CanRxFrame& f) noexcept {
  const Payload& p = f.frame.data;
  const auto bit = static_cast<std::size_t>(get(m, "AlertId", p));
  const auto unit = static_cast<std::uint8_t>(get(m, "Unit", p));
  const std::size_t index = app::alert_index(bit, unit);
  if (index >= alerts_.size()) {
    counters_.alert_unknown.increment();
    return;
  }
  AlertView& v = alerts_[index];
  v.known = true;
  v.received_ns = f.timestamp_ns;
  v.repeated = get(m, "Repeat", p) > 0.5;
  v.last.alarm = static_cast<app::Alarm>(bit);
  v.last.unit = unit;
  v.last.state = static_cast<app::AlertState>(static_cast<std::uint8_t>(get(m, "State", p)));
  v.last.priority =
      static_cast<app::AlertPriority>(static_cast<std::uint8_t>(get(m, "Priority", p)));
  v.last.time_ns = static_cast<TimeNs>(std::llround(get(m, "Time", p) * 1e9));
  counters_.alert_events.increment();
}

bool OperatorPanel::accept(protocol::E2eReceiver& rx, const hal::CanRxFrame& f) noexcept {
  if (rx.on_frame(f.frame.data, f.frame.dlc, f.timestamp_ns) != protocol::E2eState::kOk ||
      !rx.valid()) {
    counters_.e2e_rejected.increment();
    return false;
  }
  return true;
}

void OperatorPanel::receive(TimeNs now_ns) noexcept {
  hal::CanRxFrame f{};
  for (std::size_t n = 0U; n < cfg_.max_frames_per_cycle; ++n) {
    if (bus_->receive(f) != Status::kOk) {
      break;
    }
    counters_.frames.increment();
    if (f.frame.extended) {
      counters_.ignored.increment();
      continue;
    }
    const std::uint32_t id = f.frame.id;
    if (id == protocol::kIdHeartbeatBase + protocol::kNodeDpfw) {
      if (f.frame.dlc != 1U) {
        counters_.wrong_length.increment();
        continue;
      }
      view_.dpfw_node_state = f.frame.data[0];
      view_.dpfw_heartbeat_ns = f.timestamp_ns;
      continue;
    }
    const MessageSpec* m = protocol::match_frame(id, false);
    const bool thruster_frame = (id >= protocol::kIdThrusterCommandBase &&
                                 id < protocol::kIdThrusterCommandBase + dp::kMaxThrusters) ||
                                (id >= protocol::kIdThrusterFeedbackBase &&
                                 id < protocol::kIdThrusterFeedbackBase + dp::kMaxThrusters);
    if (m != nullptr && thruster_frame && f.frame.dlc == m->dlc) {
      take_thruster(*m, f);
      continue;
    }
    if (m == nullptr || (id != protocol::kIdDpStatus && id != protocol::kIdDpEstimatePosition &&
                         id != protocol::kIdDpEstimateMotion && id != protocol::kIdDpCycleStats &&
                         id != protocol::kIdDpAlertEvent && id != protocol::kIdDpVersion &&
                         id != protocol::kIdDpSetpoint && id != protocol::kIdDpCommandEcho &&
                         id != protocol::kIdDpEnvironment && id != protocol::kIdDpDatum)) {
      counters_.ignored.increment();
      continue;
    }
    if (f.frame.dlc != m->dlc) {
      counters_.wrong_length.increment();
      continue;
    }
    const Payload& p = f.frame.data;
    if (id == protocol::kIdDpAlertEvent) {
      if (accept(alert_rx_, f)) {
        take_alert_event(*m, f);
      }
      continue;
    }
    if (id == protocol::kIdDpCommandEcho) {
      // Sporadic (only in cycles that took a command): the first frame after a silence counts.
      if (accept(echo_rx_, f)) {
        view_.echo.outcome =
            static_cast<app::CommandOutcome>(static_cast<std::uint8_t>(get(*m, "Outcome", p)));
        view_.echo.mode =
            static_cast<ModeRequest>(static_cast<std::uint8_t>(get(*m, "ModeRequest", p)));
        view_.echo.freshness = static_cast<std::uint32_t>(get(*m, "Freshness", p));
        view_.echo_known = true;
        view_.echo_received_ns = f.timestamp_ns;
      }
      continue;
    }
    if (id == protocol::kIdDpSetpoint) {
      if (accept(setpoint_rx_, f)) {
        view_.setpoint.north_m = get(*m, "SetpointNorth", p);
        view_.setpoint.east_m = get(*m, "SetpointEast", p);
        view_.setpoint.heading_rad = get(*m, "SetpointHeading", p);
        view_.setpoint_received_ns = f.timestamp_ns;
      }
      continue;
    }
    if (id == protocol::kIdDpEnvironment) {
      if (accept(environment_rx_, f)) {
        view_.environment.valid = get(*m, "Valid", p) > 0.5;
        view_.environment.bias_north_N = get(*m, "BiasNorth", p);
        view_.environment.bias_east_N = get(*m, "BiasEast", p);
        view_.environment.bias_yaw_Nm = get(*m, "BiasYaw", p);
        view_.environment_received_ns = f.timestamp_ns;
      }
      continue;
    }
    if (id == protocol::kIdDpDatum) {
      if (accept(datum_rx_, f)) {
        view_.datum.latitude_deg = get(*m, "Latitude", p);
        view_.datum.longitude_deg = get(*m, "Longitude", p);
        view_.datum.follows = get(*m, "Follows", p) > 0.5;
        view_.datum_received_ns = f.timestamp_ns;
      }
      continue;
    }
    if (id == protocol::kIdDpVersion) {
      if (accept(version_rx_, f)) {
        VersionFields& v = view_.version;
        v.dirty = get(*m, "Dirty", p) > 0.5;
        v.commit_known = get(*m, "CommitKnown", p) > 0.5;
        v.major = static_cast<std::uint8_t>(get(*m, "Major", p));
        v.minor = static_cast<std::uint8_t>(get(*m, "Minor", p));
        v.patch = static_cast<std::uint8_t>(get(*m, "Patch", p));
        v.commit = static_cast<std::uint32_t>(get(*m, "Commit", p));
        v.valid = true;
      }
      continue;
    }
    if (id == protocol::kIdDpStatus) {
      if (!accept(status_rx_, f)) {
        continue;
      }
      app::DpStatus& s = view_.status;
      s.mode = static_cast<DpMode>(static_cast<std::uint8_t>(get(*m, "Mode", p)));
      s.active_alarms = static_cast<app::AlarmMask>(get(*m, "ActiveAlarms", p)) |
                        (static_cast<app::AlarmMask>(get(*m, "ActiveAlarmsHigh", p)) << 32U);
      s.saturated_surge = get(*m, "SaturatedSurge", p) > 0.5;
      s.saturated_sway = get(*m, "SaturatedSway", p) > 0.5;
      s.saturated_yaw = get(*m, "SaturatedYaw", p) > 0.5;
      s.consequence = static_cast<app::ConsequenceState>(
          static_cast<std::uint8_t>(get(*m, "ConsequenceState", p)));
      s.alarm_unacknowledged = get(*m, "AlarmUnacknowledged", p) > 0.5;
      s.warning_unacknowledged = get(*m, "WarningUnacknowledged", p) > 0.5;
      view_.status_received_ns = f.timestamp_ns;
    } else if (id == protocol::kIdDpEstimatePosition) {
      if (!accept(position_rx_, f)) {
        continue;
      }
      view_.estimate.north_m = get(*m, "EstNorth", p);
      view_.estimate.east_m = get(*m, "EstEast", p);
      view_.estimate_received_ns = f.timestamp_ns;
    } else if (id == protocol::kIdDpEstimateMotion) {
      if (!accept(motion_rx_, f)) {
        continue;
      }
      view_.estimate.heading_rad = get(*m, "EstHeading", p);
      view_.estimate.surge_m_s = get(*m, "EstSurgeSpeed", p);
      view_.estimate.sway_m_s = get(*m, "EstSwaySpeed", p);
    } else {
      if (!accept(cycle_rx_, f)) {
        continue;
      }
      view_.cycle.cycle_time_p99_us = get(*m, "CycleTimeP99", p);
      view_.cycle.lateness_p99_us = get(*m, "LatenessP99", p);
      view_.cycle.overruns = static_cast<std::uint32_t>(get(*m, "Overruns", p));
      view_.cycle_valid = true;
    }
  }
  status_rx_.poll(now_ns);
  position_rx_.poll(now_ns);
  motion_rx_.poll(now_ns);
  cycle_rx_.poll(now_ns);
  alert_rx_.poll(now_ns);
  version_rx_.poll(now_ns);
  view_.version_valid = version_rx_.valid() && view_.version.valid;
  environment_rx_.poll(now_ns);
  view_.environment_valid = environment_rx_.valid() && view_.environment.valid;
  datum_rx_.poll(now_ns);
  view_.datum_valid = datum_rx_.valid();
  view_.status_valid = status_rx_.valid();
  setpoint_rx_.poll(now_ns);
  view_.setpoint_valid = setpoint_rx_.valid();
  view_.estimate_valid = position_rx_.valid() && motion_rx_.valid();
  view_.cycle_valid = view_.cycle_valid && cycle_rx_.valid();
  view_.dpfw_alive = view_.dpfw_heartbeat_ns >= 0 &&
                     now_ns - view_.dpfw_heartbeat_ns <= cfg_.dpfw_heartbeat_timeout_ns;
}

void OperatorPanel::take_thruster(const MessageSpec& m, const hal::CanRxFrame& f) noexcept {
  const std::uint32_t id = f.frame.id;
  const Payload& p = f.frame.data;
  if (id < protocol::kIdThrusterFeedbackBase) {
    const std::size_t k = id - protocol::kIdThrusterCommandBase;
    if (accept(thr_cmd_rx_[k], f)) {
      app::ThrusterCommand& c = view_.thruster_command[k];
      c.enable = get(m, "Enable", p) > 0.5;
      c.demand_ratio = get(m, "DemandRatio", p);
      c.azimuth_rad = get(m, "Azimuth", p);
      view_.thruster_command_seen[k] = true;
    }
    return;
  }
  const std::size_t k = id - protocol::kIdThrusterFeedbackBase;
  if (accept(thr_fb_rx_[k], f)) {
    app::ThrusterFeedback& b = view_.thruster_feedback[k];
    b.ready = get(m, "Ready", p) > 0.5;
    b.fault = get(m, "Fault", p) > 0.5;
    b.thrust_ratio = get(m, "ThrustRatio", p);
    b.azimuth_rad = get(m, "Azimuth", p);
    b.speed_rpm = get(m, "Speed", p);
    view_.thruster_feedback_seen[k] = true;
  }
}

bool OperatorPanel::sent_command(std::uint32_t freshness) const noexcept {
  const std::size_t n = sent_count_ < sent_freshness_.size() ? sent_count_ : sent_freshness_.size();
  for (std::size_t i = 0U; i < n; ++i) {
    if (sent_freshness_[i] == freshness) {
      return true;
    }
  }
  return false;
}

bool OperatorPanel::send_signed(const hal::CanFrame& f, TimeNs now_ns) noexcept {
  if (!signing_) {
    counters_.commands_unsigned.increment();
    return false;
  }
  const TimeNs fresh_ns = security::freshness_time(cfg_.freshness_clock, now_ns);
  hal::CanFrame auth{};
  if (signer_.sign(f, fresh_ns, auth) != Status::kOk ||
      bus_->send(f, now_ns + cfg_.command_deadline_ns) != Status::kOk ||
      bus_->send(auth, now_ns + cfg_.command_deadline_ns) != Status::kOk) {
    counters_.send_failures.increment();
    return false;
  }
  return true;
}

void OperatorPanel::send(TimeNs now_ns) noexcept {
  hal::CanFrame f{};
  if (have_request_ && one_shot_ && mode_left_ == 0U) {
    have_request_ = false;  // the one-shot request is out
    one_shot_ = false;
  }
  if (have_request_) {
    const ModeRequest mode = mode_left_ > 0U ? mode_ : ModeRequest::kNoChange;
    if (encode_operator_command(command_tx_, mode, north_m_, east_m_, heading_rad_, f) ==
        Status::kOk) {
      if (send_signed(f, now_ns)) {
        counters_.commands_sent.increment();
        sent_freshness_[sent_count_ % sent_freshness_.size()] =
            static_cast<std::uint32_t>(signer_.last_freshness_ms() & 0xFFFF'FFFFU);
        ++sent_count_;
        last_command_ns_ = now_ns;
      }
      if (mode_left_ > 0U) {
        --mode_left_;  // also when not sent: a viewer's request does not repeat for ever
      }
    }
  }
  if (ack_pending_) {
    ack_pending_ = false;
    if (encode_alert_acknowledge(ack_tx_, ack_, f) == Status::kOk && send_signed(f, now_ns)) {
      counters_.acks_sent.increment();
    }
  }
  if (cfg_.send_heartbeat && now_ns >= next_heartbeat_ns_) {
    if (app::FrameEncoder::heartbeat(protocol::kNodeOperator, 5U, f) == Status::kOk &&
        bus_->send(f, now_ns + cfg_.heartbeat_period_ns) == Status::kOk) {
      counters_.heartbeats_sent.increment();
    } else {
      counters_.send_failures.increment();
    }
    next_heartbeat_ns_ = now_ns + cfg_.heartbeat_period_ns;
  }
}

Status OperatorPanel::run_cycle(TimeNs now_ns) noexcept {
  if (!initialised_) {
    return Status::kNotInitialised;
  }
  receive(now_ns);
  send(now_ns);
  (void)bus_->flush(now_ns);
  return Status::kOk;
}

}  // namespace dp::op
