#include "sim_host/station/station.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "firmware/app/alarms.hpp"
#include "firmware/app/alert_manager.hpp"
#include "firmware/math/angles.hpp"
#include "firmware/programs/alert_unit_text.hpp"
#include "firmware/version/version_fields.hpp"

namespace dp::station {
namespace {

using nlohmann::json;

// OperatorCommand's setpoint signals: 16 bit signed, 0.1 m (firmware/protocol/dp_can.dbc), as
// dpctl checks them before sending.
constexpr double kSetpointRangeM = 3276.0;
// dpctl's tolerance for "dpfw holds our setpoint": the frame's resolution plus rounding.
constexpr double kHeldToleranceM = 0.06;
constexpr double kHeldToleranceRad = 2e-4;

const char* mode_text(app::DpMode m) {
  switch (m) {
    case app::DpMode::kStandby:
      return "STANDBY";
    case app::DpMode::kDynamicPositioning:
      return "DP";
    case app::DpMode::kDpDegraded:
      return "DP DEGRADED";
  }
  return "UNKNOWN";
}

const char* alert_state_text(app::AlertState s) {
  switch (s) {
    case app::AlertState::kNormal:
      return "normal";
    case app::AlertState::kActiveUnacknowledged:
      return "active, unacknowledged";
    case app::AlertState::kActiveAcknowledged:
      return "active, acknowledged";
    case app::AlertState::kRectifiedUnacknowledged:
      return "rectified, unacknowledged";
  }
  return "unknown";
}

const char* consequence_text(app::ConsequenceState c) {
  switch (c) {
    case app::ConsequenceState::kNotEvaluated:
      return "not evaluated";
    case app::ConsequenceState::kOk:
      return "ok";
    case app::ConsequenceState::kAlarm:
      return "alarm";
  }
  return "unknown";
}

double deg(double rad) {
  return rad * kDegPerRad;
}

// A number for the page; NaN (no value) as null.
json num(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

}  // namespace

const char* to_string(CommandAction a) noexcept {
  switch (a) {
    case CommandAction::kEngage:
      return "engage";
    case CommandAction::kStandby:
      return "standby";
    case CommandAction::kSetpoint:
      return "setpoint";
    case CommandAction::kOffset:
      return "offset";
    case CommandAction::kAck:
      return "ack";
    case CommandAction::kAckAll:
      return "ack_all";
  }
  return "unknown";
}

const char* to_string(CommandState s) noexcept {
  switch (s) {
    case CommandState::kPending:
      return "pending";
    case CommandState::kConfirmed:
      return "confirmed";
    case CommandState::kRefused:
      return "refused";
    case CommandState::kNoEcho:
      return "not confirmed";
    case CommandState::kSuperseded:
      return "superseded";
  }
  return "unknown";
}

Station::Station(hal::CanBus& bus, const op::OperatorPanelConfig& panel, VesselView vessel,
                 StationConfig cfg, std::string bus_name, bool replay, hal::CanBus* sensor_bus)
    : bus_(bus),
      panel_cfg_(panel),
      panel_(std::make_unique<op::OperatorPanel>()),
      vessel_(std::move(vessel)),
      cfg_(cfg),
      bus_name_(std::move(bus_name)),
      replay_(replay),
      sensor_bus_(sensor_bus),
      sensor_inputs_(std::make_unique<app::Inputs>()) {}

Status Station::init() {
  if (sensor_bus_ != nullptr && sensor_decoder_.init(vessel_.decoder) != Status::kOk) {
    return Status::kInvalidArgument;
  }
  return panel_->init(bus_, panel_cfg_);
}

Status Station::reset() {
  panel_ = std::make_unique<op::OperatorPanel>();
  trail_.clear();
  trends_.clear();
  *sensor_inputs_ = app::Inputs{};
  next_trail_ns_ = -1;
  next_trend_ns_ = -1;
  last_now_ns_ = -1;
  return panel_->init(bus_, panel_cfg_);
}

double Station::seconds(TimeNs t) const noexcept {
  return static_cast<double>(t - (epoch_ns_ < 0 ? 0 : epoch_ns_)) / static_cast<double>(kNsPerS);
}

Status Station::run_cycle(TimeNs now_ns) {
  if (epoch_ns_ < 0) {
    epoch_ns_ = replay_ ? 0 : now_ns;
  }
  const Status st = panel_->run_cycle(now_ns);
  read_sensor_bus();
  ++counters_.cycles;
  last_now_ns_ = now_ns;
  record_history(now_ns);
  follow_commands(now_ns);
  return st;
}

// The sensor bus, read with dpfw's own decoder and the vessel's source addresses: only the
// wind is shown (the position references and gyros are dpfw's business, shown through its
// estimate and alerts). O(frames).
void Station::read_sensor_bus() {
  if (sensor_bus_ == nullptr) {
    return;
  }
  hal::CanRxFrame rx{};
  for (int i = 0; i < 4096 && sensor_bus_->receive(rx) == Status::kOk; ++i) {
    ++sensor_frames_;
    if (sensor_decoder_.decode(rx, protocol::Bus::kSensor, *sensor_inputs_) != Status::kOk) {
      ++sensor_rejected_;
    }
  }
}

void Station::record_history(TimeNs now_ns) {
  const op::DpStatusView& v = panel_->status();
  if (v.estimate_valid && now_ns >= next_trail_ns_) {
    // The point carries the time of the estimate frame it comes from (a replay's trail can be
    // checked against the log's own frames).
    trail_.push_back({seconds(v.estimate_received_ns), v.estimate.north_m, v.estimate.east_m,
                      v.estimate.heading_rad});
    next_trail_ns_ = now_ns + cfg_.trail_step_ns;
  }
  const double keep_trail_s = static_cast<double>(cfg_.trail_ns) / static_cast<double>(kNsPerS);
  while (!trail_.empty() && trail_.back().t_s - trail_.front().t_s > keep_trail_s) {
    trail_.pop_front();
  }
  if (v.status_valid && now_ns >= next_trend_ns_) {
    TrendPoint p{seconds(now_ns),
                 std::numeric_limits<double>::quiet_NaN(),
                 std::numeric_limits<double>::quiet_NaN(),
                 0.0,
                 0.0,
                 0.0};
    if (v.estimate_valid && v.setpoint_valid) {
      p.position_error_m = std::hypot(v.estimate.north_m - v.setpoint.north_m,
                                      v.estimate.east_m - v.setpoint.east_m);
      p.heading_error_deg = deg(wrap_to_pi(v.estimate.heading_rad - v.setpoint.heading_rad));
    }
    const BodyForce f = feedback_force(vessel_, v.thruster_feedback_seen, v.thruster_feedback);
    p.surge_kN = f.surge_N / 1e3;
    p.sway_kN = f.sway_N / 1e3;
    p.yaw_kNm = f.yaw_Nm / 1e3;
    trends_.push_back(p);
    next_trend_ns_ = now_ns + cfg_.trend_step_ns;
  }
  const double keep_trend_s = static_cast<double>(cfg_.trend_ns) / static_cast<double>(kNsPerS);
  while (!trends_.empty() && trends_.back().t_s - trends_.front().t_s > keep_trend_s) {
    trends_.pop_front();
  }
}

void Station::settle(CommandRecord& r, CommandState s, std::string detail, TimeNs now_ns) {
  r.state = s;
  r.detail = std::move(detail);
  r.settled_ns = now_ns;
  switch (s) {
    case CommandState::kConfirmed:
      ++counters_.commands_confirmed;
      break;
    case CommandState::kRefused:
      ++counters_.commands_refused_by_dpfw;
      break;
    case CommandState::kNoEcho:
      ++counters_.commands_no_echo;
      break;
    case CommandState::kSuperseded:
      ++counters_.commands_superseded;
      break;
    case CommandState::kPending:
      break;
  }
}

void Station::follow_commands(TimeNs now_ns) {
  const op::DpStatusView& v = panel_->status();
  for (CommandRecord& r : commands_) {
    if (r.state != CommandState::kPending) {
      continue;
    }
    // dpfw's echo of one of our commands sent after this request (its Freshness is ours).
    const bool echo_ours = v.echo_known && v.echo_received_ns > r.requested_ns &&
                           panel_->sent_command(v.echo.freshness);
    const bool fresh_status = v.status_valid && v.status_received_ns > r.requested_ns;
    switch (r.action) {
      case CommandAction::kEngage:
        if (echo_ours && v.echo.outcome == app::CommandOutcome::kRefusedEngage) {
          settle(r, CommandState::kRefused, app::to_string(v.echo.outcome), now_ns);
        } else if (fresh_status && v.status.mode != app::DpMode::kStandby) {
          settle(r, CommandState::kConfirmed, std::string("dpfw in ") + mode_text(v.status.mode),
                 now_ns);
        }
        break;
      case CommandAction::kStandby:
        if (fresh_status && v.status.mode == app::DpMode::kStandby) {
          settle(r, CommandState::kConfirmed, "dpfw in STANDBY", now_ns);
        }
        break;
      case CommandAction::kSetpoint:
      case CommandAction::kOffset: {
        if (echo_ours && v.echo.outcome != app::CommandOutcome::kAccepted) {
          settle(r, CommandState::kRefused, app::to_string(v.echo.outcome), now_ns);
          break;
        }
        const bool held =
            v.setpoint_valid && v.setpoint_received_ns > r.requested_ns &&
            std::fabs(v.setpoint.north_m - r.want.north_m) <= kHeldToleranceM &&
            std::fabs(v.setpoint.east_m - r.want.east_m) <= kHeldToleranceM &&
            std::fabs(wrap_to_pi(v.setpoint.heading_rad - r.want.heading_rad)) <= kHeldToleranceRad;
        if (echo_ours && held) {
          std::array<char, 128> text{};
          (void)std::snprintf(text.data(), text.size(), "dpfw holds %.1f m N, %.1f m E, %.1f deg",
                              v.setpoint.north_m, v.setpoint.east_m,
                              deg(wrap_to_two_pi(v.setpoint.heading_rad)));
          settle(r, CommandState::kConfirmed, text.data(), now_ns);
        }
        break;
      }
      case CommandAction::kAck:
      case CommandAction::kAckAll:
        if (r.action == CommandAction::kAckAll) {
          if (fresh_status && !v.status.alarm_unacknowledged && !v.status.warning_unacknowledged) {
            settle(r, CommandState::kConfirmed, "nothing unacknowledged", now_ns);
          }
        } else {
          // dpfw echoes an acknowledgement with DpAlertEvent: the alert's new state.
          const std::size_t bit = r.alarm_bit;
          const std::size_t unit = r.unit;
          const auto a = static_cast<app::Alarm>(bit);
          bool echoed = false;
          bool pending = false;
          for (std::size_t u = 0; u < app::alert_unit_capacity(a); ++u) {
            if (unit != app::kNoAlertUnit && u != unit) {
              continue;
            }
            const op::AlertView& av = panel_->alerts()[app::alert_index(bit, u)];
            if (av.received_ns <= r.requested_ns) {
              continue;
            }
            const bool done = av.last.state == app::AlertState::kActiveAcknowledged ||
                              av.last.state == app::AlertState::kNormal;
            echoed = echoed || done;
            pending = pending || !done;
          }
          if (echoed && !pending) {
            settle(r, CommandState::kConfirmed, "acknowledged (dpfw's alert event)", now_ns);
          }
        }
        break;
    }
    if (r.state == CommandState::kPending && now_ns - r.requested_ns > cfg_.command_timeout_ns) {
      settle(r, CommandState::kNoEcho,
             "no confirmation from dpfw within " +
                 std::to_string(cfg_.command_timeout_ns / kNsPerS) + " s",
             now_ns);
    }
  }
}

SubmitResult Station::submit(const CommandRequest& c, const std::string& user, TimeNs now_ns) {
  ++counters_.commands_submitted;
  SubmitResult res;
  auto refuse = [&](int status, std::string why) {
    ++counters_.commands_refused_by_station;
    res.sent = false;
    res.http_status = status;
    res.message = std::move(why);
    return res;
  };
  if (replay_) {
    return refuse(409, "a replay cannot command: it is not on a bus");
  }
  if (!panel_->can_command()) {
    return refuse(403, "this station has no operator key (--key-dir): it is a viewer");
  }
  const op::DpStatusView& v = panel_->status();
  CommandRecord r;
  r.action = c.action;
  r.user = user;
  r.requested_ns = now_ns;
  std::array<char, 160> text{};
  switch (c.action) {
    case CommandAction::kEngage:
      if (!v.estimate_valid) {
        return refuse(409, "no estimate from dpfw yet: DP engages at the present position");
      }
      panel_->request(app::ModeRequest::kDynamicPositioning, v.estimate.north_m, v.estimate.east_m,
                      v.estimate.heading_rad);
      (void)std::snprintf(text.data(), text.size(), "engage DP at %.1f m N, %.1f m E, %.1f deg",
                          v.estimate.north_m, v.estimate.east_m,
                          deg(wrap_to_two_pi(v.estimate.heading_rad)));
      break;
    case CommandAction::kStandby:
      panel_->request(app::ModeRequest::kStandby, 0.0, 0.0, 0.0);
      (void)std::snprintf(text.data(), text.size(), "standby");
      break;
    case CommandAction::kSetpoint:
    case CommandAction::kOffset: {
      if (!std::isfinite(c.north_m) || !std::isfinite(c.east_m) || !std::isfinite(c.heading_deg)) {
        return refuse(400, "north_m, east_m and heading_deg must be finite numbers");
      }
      if (!v.status_valid) {
        return refuse(409, "no status from dpfw: a setpoint needs dpfw on the bus");
      }
      double n = c.north_m;
      double e = c.east_m;
      double psi = c.heading_deg * kRadPerDeg;
      if (c.action == CommandAction::kOffset) {
        if (!v.estimate_valid) {
          return refuse(409, "no estimate from dpfw yet: an offset is from the present position");
        }
        n += v.estimate.north_m;
        e += v.estimate.east_m;
        psi += v.estimate.heading_rad;
      }
      psi = wrap_to_pi(psi);
      if (std::fabs(n) > kSetpointRangeM || std::fabs(e) > kSetpointRangeM) {
        (void)std::snprintf(text.data(), text.size(),
                            "the setpoint %.0f m N, %.0f m E is outside the frame's +-%.0f m", n, e,
                            kSetpointRangeM);
        return refuse(400, text.data());
      }
      panel_->request(app::ModeRequest::kNoChange, n, e, psi);
      r.want = {n, e, psi};
      (void)std::snprintf(text.data(), text.size(), "%s %.1f m N, %.1f m E, %.1f deg",
                          c.action == CommandAction::kOffset ? "move to" : "setpoint", n, e,
                          deg(wrap_to_two_pi(psi)));
      break;
    }
    case CommandAction::kAck:
    case CommandAction::kAckAll: {
      if (!v.status_valid) {
        return refuse(409, "no status from dpfw: nothing to acknowledge");
      }
      const bool all = c.action == CommandAction::kAckAll;
      if (!all) {
        if (c.alarm_bit >= app::kAlarmCount) {
          return refuse(400, "no such alert");
        }
        const auto a = static_cast<app::Alarm>(c.alarm_bit);
        if (c.unit != app::kNoAlertUnit && c.unit >= app::alert_unit_capacity(a)) {
          return refuse(400, std::string("alert ") + app::alarm_name(a) + " has no unit " +
                                 std::to_string(c.unit + 1));
        }
        std::array<char, 64> unit_text{};
        (void)programs::format_alert_unit(a, c.unit, unit_text.data(), unit_text.size());
        (void)std::snprintf(text.data(), text.size(), "acknowledge %s (%s)", app::alarm_name(a),
                            c.unit == app::kNoAlertUnit ? "every unit" : unit_text.data());
        r.alarm_bit = c.alarm_bit;
        r.unit = c.unit;
      } else {
        (void)std::snprintf(text.data(), text.size(), "acknowledge all");
      }
      panel_->request_acknowledge(c.alarm_bit, c.unit, all);
      break;
    }
  }
  // The panel sends the latest request only: an earlier one of the same kind is replaced.
  const bool is_ack = c.action == CommandAction::kAck || c.action == CommandAction::kAckAll;
  for (CommandRecord& old : commands_) {
    const bool old_ack = old.action == CommandAction::kAck || old.action == CommandAction::kAckAll;
    if (old.state == CommandState::kPending && old_ack == is_ack) {
      settle(old, CommandState::kSuperseded, "replaced by command " + std::to_string(next_id_),
             now_ns);
    }
  }
  r.id = next_id_++;
  r.text = text.data();
  commands_.push_back(r);
  while (commands_.size() > cfg_.command_history) {
    commands_.pop_front();
  }
  res.sent = true;
  res.http_status = 202;
  res.id = r.id;
  res.message = r.text;
  return res;
}

json Station::live_json(TimeNs now_ns) const {
  const op::DpStatusView& v = panel_->status();
  json j;
  j["source"] = replay_ ? "replay" : "live";
  j["time_s"] = seconds(now_ns);
  j["can_command"] = can_command();
  const hal::CanBusStats& bs = bus_.stats();
  j["bus"] = {{"name", bus_name_},
              {"state", hal::to_string(bus_.state())},
              {"rx_frames", bs.rx_frames.value()},
              {"rx_kernel_drops", bs.rx_kernel_drops.value()},
              {"tx_frames", bs.tx_frames.value()},
              {"tx_expired", bs.tx_expired.value()},
              {"error_frames", bs.error_frames.value()},
              {"bus_off_events", bs.bus_off_events.value()}};
  std::array<char, 48> version{};
  format_version(v.version, version);
  j["dpfw"] = {{"alive", v.dpfw_alive},
               {"node_state", v.dpfw_node_state},
               {"version", v.version_valid ? json(version.data()) : json(nullptr)}};
  json alarms = json::array();
  for (std::size_t b = 0; b < app::kAlarmCount; ++b) {
    if ((v.status.active_alarms & (app::AlarmMask{1U} << b)) != 0U) {
      alarms.push_back(app::alarm_bit_name(b));
    }
  }
  j["status"] = {{"valid", v.status_valid},
                 {"mode", v.status_valid ? mode_text(v.status.mode) : "NO STATUS"},
                 {"active_alarms", alarms},
                 {"saturated",
                  {{"surge", v.status.saturated_surge},
                   {"sway", v.status.saturated_sway},
                   {"yaw", v.status.saturated_yaw}}},
                 {"consequence", consequence_text(v.status.consequence)},
                 {"alarm_unacknowledged", v.status.alarm_unacknowledged},
                 {"warning_unacknowledged", v.status.warning_unacknowledged}};
  j["cycle"] = {{"valid", v.cycle_valid},
                {"cycle_time_p99_us", v.cycle.cycle_time_p99_us},
                {"lateness_p99_us", v.cycle.lateness_p99_us},
                {"overruns", v.cycle.overruns}};
  j["estimate"] = {{"valid", v.estimate_valid},
                   {"time_s", seconds(v.estimate_received_ns)},
                   {"north_m", v.estimate.north_m},
                   {"east_m", v.estimate.east_m},
                   {"heading_deg", deg(wrap_to_two_pi(v.estimate.heading_rad))},
                   {"surge_m_s", v.estimate.surge_m_s},
                   {"sway_m_s", v.estimate.sway_m_s}};
  j["setpoint"] = {{"valid", v.setpoint_valid},
                   {"north_m", v.setpoint.north_m},
                   {"east_m", v.setpoint.east_m},
                   {"heading_deg", deg(wrap_to_two_pi(v.setpoint.heading_rad))}};
  if (v.estimate_valid && v.setpoint_valid) {
    const double dn = v.estimate.north_m - v.setpoint.north_m;
    const double de = v.estimate.east_m - v.setpoint.east_m;
    j["error"] = {
        {"position_m", std::hypot(dn, de)},
        {"north_m", dn},
        {"east_m", de},
        {"heading_deg", deg(wrap_to_pi(v.estimate.heading_rad - v.setpoint.heading_rad))}};
  } else {
    j["error"] = nullptr;
  }
  // Wind: the anemometer's, where it comes from. Apparent wind (relative to the bow) is turned
  // to north with the estimated heading; at DP speeds (< 1 m/s) apparent and true differ little.
  const app::Slot<app::WindSample>& w = sensor_inputs_->wind;
  const bool wind_valid =
      sensor_bus_ != nullptr && w.ever() && last_now_ns_ - w.received_ns <= cfg_.wind_timeout_ns;
  double from_north = std::numeric_limits<double>::quiet_NaN();
  if (wind_valid) {
    if (w.value.reference == app::WindReference::kApparent ||
        w.value.reference == app::WindReference::kTrueBoat) {
      if (v.estimate_valid) {
        from_north = wrap_to_two_pi(v.estimate.heading_rad + w.value.angle_rad);
      }
    } else {
      from_north = wrap_to_two_pi(w.value.angle_rad);  // true or magnetic north
    }
  }
  j["wind"] = {{"source", sensor_bus_ != nullptr ? "sensor bus" : "no sensor bus"},
               {"valid", wind_valid},
               {"speed_m_s", wind_valid ? json(w.value.speed_m_s) : json(nullptr)},
               {"angle_deg", wind_valid ? json(deg(w.value.angle_rad)) : json(nullptr)},
               {"reference", static_cast<int>(w.value.reference)},
               {"from_north_deg", num(deg(from_north))},
               {"time_s", w.ever() ? json(seconds(w.received_ns)) : json(nullptr)},
               {"sensor_frames", sensor_frames_},
               {"sensor_rejected", sensor_rejected_}};
  // The observer's bias (DpEnvironment): the force of the current, the wave drift and what the
  // model misses, the direction it pushes the ship towards.
  const app::EnvironmentReport& env = v.environment;
  const double env_kN = std::hypot(env.bias_north_N, env.bias_east_N) / 1e3;
  j["environment"] = {
      {"valid", v.environment_valid},
      {"bias_north_kN", env.bias_north_N / 1e3},
      {"bias_east_kN", env.bias_east_N / 1e3},
      {"bias_yaw_kNm", env.bias_yaw_Nm / 1e3},
      {"force_kN", env_kN},
      {"towards_deg", v.environment_valid && env_kN > 0.0
                          ? json(deg(wrap_to_two_pi(std::atan2(env.bias_east_N, env.bias_north_N))))
                          : json(nullptr)}};
  json thr = json::array();
  for (std::size_t k = 0; k < vessel_.thruster_count; ++k) {
    const app::ThrusterCommand& c = v.thruster_command[k];
    const app::ThrusterFeedback& f = v.thruster_feedback[k];
    thr.push_back(
        {{"index", k + 1U},
         {"command",
          {{"seen", v.thruster_command_seen[k]},
           {"enable", c.enable},
           {"ratio", num(c.demand_ratio)},
           {"azimuth_deg", num(deg(c.azimuth_rad))}}},
         {"feedback",
          {{"seen", v.thruster_feedback_seen[k]},
           {"ready", f.ready},
           {"fault", f.fault},
           {"ratio", num(f.thrust_ratio)},
           {"azimuth_deg", num(deg(f.azimuth_rad))},
           {"speed_rpm", num(f.speed_rpm)}}},
         {"utilisation_pct",
          v.thruster_feedback_seen[k] ? num(100.0 * std::fabs(f.thrust_ratio)) : json(nullptr)}});
  }
  j["thrusters"] = thr;
  const BodyForce bf = feedback_force(vessel_, v.thruster_feedback_seen, v.thruster_feedback);
  j["thrust"] = {
      {"surge_kN", bf.surge_N / 1e3}, {"sway_kN", bf.sway_N / 1e3}, {"yaw_kNm", bf.yaw_Nm / 1e3}};
  json alerts = json::array();
  for (std::size_t b = 0; b < app::kAlarmCount; ++b) {
    const auto a = static_cast<app::Alarm>(b);
    for (std::size_t u = 0; u < app::alert_unit_capacity(a); ++u) {
      const op::AlertView& av = panel_->alerts()[app::alert_index(b, u)];
      if (!av.known || av.last.state == app::AlertState::kNormal) {
        continue;
      }
      std::array<char, 64> unit_text{};
      const bool has_unit =
          programs::format_alert_unit(a, av.last.unit, unit_text.data(), unit_text.size());
      alerts.push_back(
          {{"name", app::alarm_name(a)},
           {"bit", b},
           {"unit", has_unit ? json(av.last.unit) : json(nullptr)},
           {"unit_text", has_unit ? unit_text.data() : ""},
           {"priority", app::priority_name(app::alarm_priority(a))},
           {"state", alert_state_text(av.last.state)},
           {"acknowledged", av.last.state == app::AlertState::kActiveAcknowledged},
           {"raised_dpfw_s", static_cast<double>(av.last.time_ns) / static_cast<double>(kNsPerS)},
           {"received_s", seconds(av.received_ns)}});
    }
  }
  j["alerts"] = alerts;
  json cmds = json::array();
  for (auto it = commands_.rbegin(); it != commands_.rend(); ++it) {
    cmds.push_back({{"id", it->id},
                    {"action", to_string(it->action)},
                    {"user", it->user},
                    {"text", it->text},
                    {"state", to_string(it->state)},
                    {"detail", it->detail},
                    {"requested_s", seconds(it->requested_ns)}});
  }
  j["commands"] = cmds;
  const op::OperatorPanelCounters& pc = panel_->counters();
  j["counters"] = {{"frames", pc.frames.value()},
                   {"e2e_rejected", pc.e2e_rejected.value()},
                   {"wrong_length", pc.wrong_length.value()},
                   {"ignored", pc.ignored.value()},
                   {"commands_sent", pc.commands_sent.value()},
                   {"send_failures", pc.send_failures.value()},
                   {"acks_sent", pc.acks_sent.value()},
                   {"commands_submitted", counters_.commands_submitted},
                   {"commands_refused_by_station", counters_.commands_refused_by_station},
                   {"commands_confirmed", counters_.commands_confirmed},
                   {"commands_refused_by_dpfw", counters_.commands_refused_by_dpfw},
                   {"commands_no_echo", counters_.commands_no_echo}};
  return j;
}

json Station::history_json() const {
  json trail = json::array();
  for (const TrailPoint& p : trail_) {
    trail.push_back({p.t_s, p.north_m, p.east_m, deg(wrap_to_two_pi(p.heading_rad))});
  }
  json t = json::array();
  json pos = json::array();
  json hdg = json::array();
  json surge = json::array();
  json sway = json::array();
  json yaw = json::array();
  for (const TrendPoint& p : trends_) {
    t.push_back(p.t_s);
    pos.push_back(num(p.position_error_m));
    hdg.push_back(num(p.heading_error_deg));
    surge.push_back(p.surge_kN);
    sway.push_back(p.sway_kN);
    yaw.push_back(p.yaw_kNm);
  }
  return {{"trail", trail},
          {"trail_columns", {"time_s", "north_m", "east_m", "heading_deg"}},
          {"trends",
           {{"time_s", t},
            {"position_error_m", pos},
            {"heading_error_deg", hdg},
            {"surge_kN", surge},
            {"sway_kN", sway},
            {"yaw_kNm", yaw}}}};
}

json Station::vessel_json() const {
  json thr = json::array();
  for (std::size_t k = 0; k < vessel_.thruster_count; ++k) {
    const allocation::ThrusterConfig& t = vessel_.thrusters[k];
    const char* type = t.type == allocation::ThrusterType::kAzimuth         ? "azimuth"
                       : t.type == allocation::ThrusterType::kMainPropeller ? "main_propeller"
                                                                            : "tunnel";
    thr.push_back({{"index", k + 1U},
                   {"type", type},
                   {"x_m", t.x_m},
                   {"y_m", t.y_m},
                   {"direction_deg", deg(t.direction_rad)},
                   {"max_thrust_kN", t.max_thrust_N / 1e3},
                   {"min_thrust_kN", t.min_thrust_N / 1e3}});
  }
  return {{"name", vessel_.name},
          {"length_overall_m", vessel_.length_overall_m},
          {"beam_m", vessel_.beam_m},
          {"thrusters", thr}};
}

}  // namespace dp::station
