#include "firmware/app/dp_node.hpp"

#include <algorithm>
#include <span>

#include <cmath>
#include <numbers>

namespace dp::app {

namespace {

// PGN 129029 comes once per second per receiver: three missed and its statement is unknown
// (the fix is then judged by the checks alone, as a receiver that never sends it).
constexpr TimeNs kGnssQualityTimeout_ns = 3 * kNsPerS;

bool positive_finite(double v) noexcept {
  return std::isfinite(v) && v > 0.0;
}

bool bus_up(const hal::CanBus& bus) noexcept {
  const hal::CanBusState s = bus.state();
  return s != hal::CanBusState::kDown && s != hal::CanBusState::kBusOff;
}

bool bus_error_passive(const hal::CanBus& bus) noexcept {
  const hal::CanBusState s = bus.state();
  return s == hal::CanBusState::kErrorWarning || s == hal::CanBusState::kErrorPassive;
}

template <typename T>
bool recent(const Slot<T>& s, TimeNs now_ns, TimeNs timeout_ns) noexcept {
  return s.ever() && now_ns - s.received_ns <= timeout_ns;
}

void set(AlarmMask& alarms, Alarm a, bool on) noexcept {
  if (on) {
    alarms |= alarm_bit(a);
  }
}

}  // namespace

void apply_control_period(DpNodeConfig& cfg) noexcept {
  const double period_s = control_period_s(cfg);
  cfg.allocator.period_s = period_s;
  cfg.estimator.observer.period_s = period_s;
  cfg.estimator.memory.period_s = period_s;
}

Status validate_node_config(const DpNodeConfig& cfg, const char** field) noexcept {
  const char* dummy = nullptr;
  const char** f = field != nullptr ? field : &dummy;
  *f = nullptr;
  auto fail = [f](const char* name) noexcept {
    *f = name;
    return Status::kInvalidArgument;
  };
  if (cfg.period_ns <= 0) {
    return fail("period_ns");
  }
  if (cfg.decoder.thruster_count == 0U || cfg.decoder.thruster_count > dp::kMaxThrusters) {
    return fail("decoder.thruster_count");
  }
  if (cfg.decoder.thruster_count != cfg.allocator.thruster_count) {
    return fail("allocator.thruster_count");
  }
  for (std::size_t k = 0U; k < cfg.allocator.thruster_count; ++k) {
    if (!positive_finite(cfg.allocator.thrusters[k].max_thrust_N)) {
      return fail("allocator.thrusters.max_thrust_N");
    }
  }
  for (Eigen::Index i = 0; i < 3; ++i) {
    if (!positive_finite(cfg.limits.max_abs(i))) {
      return fail("limits");
    }
  }
  const LossTimeouts& t = cfg.timeouts;
  if (t.operator_heartbeat_ns <= 0 || t.thruster_feedback_ns <= 0 || t.rate_of_turn_ns <= 0 ||
      t.attitude_ns <= 0 || t.wind_ns <= 0 || t.no_thruster_grace_ns < 0 ||
      t.resume_window_ns < 0 || t.resume_timeout_ns <= 0 || t.setpoint_alarm_hold_ns < 0) {
    return fail("timeouts");
  }
  if (cfg.alarm_settings.saturation_ns < 0 || cfg.alarm_settings.reference_rejected_ns < 0 ||
      cfg.alarm_settings.reference_rejected_hold_ns < 0 || cfg.alarm_settings.consequence_ns < 0 ||
      cfg.alarm_settings.standby_degraded_ns < 0) {
    return fail("alarm_settings");
  }
  if (cfg.alarm_settings.overrun_count < 1U ||
      cfg.alarm_settings.overrun_count > kMaxOverrunCount ||
      cfg.alarm_settings.overrun_window_ns <= 0) {
    return fail("alarm_settings.overrun_count");
  }
  if (!(cfg.alarm_settings.saturation_shortfall_ratio > 0.0 &&
        cfg.alarm_settings.saturation_shortfall_ratio <= 1.0)) {
    return fail("alarm_settings.saturation_shortfall_ratio");
  }
  if (!cfg.demand_filter_time_constant_s.allFinite() ||
      (cfg.demand_filter_time_constant_s.array() < 0.0).any()) {
    return fail("demand_filter_time_constant_s");
  }
  if (!is_builtin(cfg.controller_kind)) {
    return fail("controller_kind");
  }
  if (cfg.max_frames_per_bus_per_cycle == 0U) {
    return fail("max_frames_per_bus_per_cycle");
  }
  if (cfg.alarm_settings.frame_auth_rejected_hold_ns < 0) {
    return fail("alarm_settings.frame_auth_rejected_hold_ns");
  }
  if (cfg.alarm_settings.address_conflict_hold_ns < 0) {
    return fail("alarm_settings.address_conflict_hold_ns");
  }
  // The keys are not checked here: they are the ship's, not the configuration's (a vessel
  // package is validated without them); init() refuses a node without them.
  if (cfg.security.verifier.window_ms <= 0 || cfg.security.verifier.pair_timeout_ns <= 0 ||
      cfg.security.verifier.fresh_pair_ns <= 0 ||
      cfg.security.verifier.fresh_pair_ns > cfg.security.verifier.pair_timeout_ns) {
    return fail("security.verifier");
  }
  if (cfg.estimator.position_count > kMaxPositionRefs ||
      cfg.estimator.heading_count > kMaxHeadingSensors) {
    return fail("estimator.position_count");
  }
  // A datum that follows the ship moves farther than the setpoints may reach: an engage
  // command computed before a move is then refused as too far, never taken in the new datum.
  if (cfg.estimator.datum_follow_m != 0.0 &&
      !(cfg.estimator.datum_follow_m > cfg.setpoint.max_distance_m)) {
    return fail("estimator.datum_follow_m (must exceed setpoint.max_distance_m)");
  }
  if (cfg.gnss_fix_max_lag_ns < 0) {
    return fail("gnss_fix_max_lag");
  }
  BabblerCheck babbler_probe{};
  if (babbler_probe.init(cfg.babbler) != Status::kOk) {
    return fail("babbler (max_frames_per_s, hold, stale)");
  }
  FrameLossCheck frame_loss_probe{};
  if (frame_loss_probe.init(cfg.frame_loss) != Status::kOk) {
    return fail("frame_loss (max_loss_ratio in (0, 1), window, min_frames, hold)");
  }
  RedundancyArbiter arbiter_probe{};
  if (arbiter_probe.init(cfg.redundancy, cfg.period_ns) != Status::kOk) {
    return fail("redundancy (instance, peer_timeout, listen)");
  }
  WindCheck wind_probe{};
  if (wind_probe.init(cfg.wind_check) != Status::kOk) {
    return fail("wind_check");
  }
  AttitudeCheck attitude_probe{};
  if (attitude_probe.init(cfg.attitude_check) != Status::kOk) {
    return fail("attitude_check");
  }
  ThrusterMonitor monitor_probe{};
  if (monitor_probe.init(cfg.thruster_monitor, cfg.allocator) != Status::kOk) {
    return fail("thruster_monitor");
  }
  SetpointReference probe{};
  if (probe.init(cfg.setpoint, control_period_s(cfg)) != Status::kOk) {
    return fail("setpoint");
  }
  return Status::kOk;
}

Status DpNode::init(const DpNodeConfig& cfg, hal::CanBus& sensor_bus,
                    hal::CanBus& control_bus) noexcept {
  initialised_ = false;
  telemetry_ = DpNodeTelemetry{};
  telemetry_.active_alarms = alarm_bit(Alarm::kConfigFault);
  const char* field = nullptr;
  if (validate_node_config(cfg, &field) != Status::kOk) {
    refused_part_ = field;
    return Status::kInvalidArgument;
  }
  // From here on the node's own copy, with the one period pushed into the modules.
  cfg_ = cfg;
  apply_control_period(cfg_);
  // A pair: the decoder takes the peer's state (and the datum the active one sends).
  cfg_.decoder.peer_state_id =
      cfg_.redundancy.enabled
          ? protocol::kIdDpRedundancyBase + (1U - std::uint32_t{cfg_.redundancy.instance})
          : 0U;
  const DpNodeConfig& c = cfg_;
  auto refuse = [this](const char* part) noexcept {
    refused_part_ = part;
    return Status::kInvalidArgument;
  };
  if (decoder_.init(c.decoder) != Status::kOk) {
    return refuse("decoder (sensor registry, source addresses, thruster count)");
  }
  static constexpr std::array<std::uint32_t, 2> kOperatorIds{protocol::secured_identifier(0U),
                                                             protocol::secured_identifier(1U)};
  if (operator_auth_.init(c.security.operator_key, kOperatorIds, c.security.verifier) !=
          Status::kOk ||
      dpfw_signer_.init(c.security.dpfw_key) != Status::kOk) {
    return refuse("security (keys, freshness window)");
  }
  // The peer's state, and the datum the active one sends (a standby takes it: a forged one would
  // move every setpoint it would hold after a takeover).
  static_assert(2U + dp::kMaxThrusters <= security::kMaxAuthStreams, "the peer's streams");
  // And its thruster commands: a standby that hears them verified knows the peer commands.
  std::array<std::uint32_t, 2U + dp::kMaxThrusters> peer_ids{c.decoder.peer_state_id,
                                                             protocol::kIdDpDatum};
  const std::size_t thrusters = std::min(c.allocator.thruster_count, dp::kMaxThrusters);
  for (std::size_t k = 0U; k < thrusters; ++k) {
    peer_ids[2U + k] = protocol::kIdThrusterCommandBase + static_cast<std::uint32_t>(k);
  }
  if (c.redundancy.enabled &&
      (peer_auth_.init(c.security.dpfw_key, std::span(peer_ids.data(), 2U + thrusters),
                       c.security.verifier) != Status::kOk ||
       peer_sensor_auth_.init(c.security.dpfw_key, std::span(peer_ids.data(), 1U),
                              c.security.verifier) != Status::kOk)) {
    return refuse("security (the peer's state)");
  }
  if (arbiter_.init(c.redundancy, c.period_ns) != Status::kOk) {
    return refuse("redundancy");
  }
  for (std::size_t b = 0U; b < babbler_.size(); ++b) {
    if (babbler_[b].init(c.babbler) != Status::kOk) {
      return refuse("babbler");
    }
    bus_load_[b] = BusLoadReport{};
    bus_load_ns_[b] = 0;
    if (frame_loss_[b].init(c.frame_loss) != Status::kOk) {
      return refuse("frame_loss");
    }
  }
  commanding_ = !c.redundancy.enabled;
  last_cycle_ns_ = -1;
  stall_ns_ = -1;
  peer_mismatch_cycles_ = 0U;
  if (estimator_.init(c.estimator) != Status::kOk) {
    return refuse("estimator (observer, fluid memory at this period, references, lever arms)");
  }
  if (model_.init(c.model_mass, c.model_damping) != Status::kOk) {
    return refuse("control model (M, D)");
  }
  if (allocator_.init(c.allocator) != Status::kOk) {
    return refuse("allocator");
  }
  if (reference_.init(c.setpoint, control_period_s(c)) != Status::kOk) {
    return refuse("setpoint reference model");
  }
  if (wind_check_.init(c.wind_check) != Status::kOk) {
    return refuse("wind check");
  }
  if (attitude_check_.init(c.attitude_check) != Status::kOk) {
    return refuse("attitude check");
  }
  if (monitor_.init(c.thruster_monitor, c.allocator) != Status::kOk) {
    return refuse("thruster monitor");
  }
  control::Controller* chosen = nullptr;
  if (init_controller(c.controller_kind, c, model_, controllers_, chosen) != Status::kOk) {
    return refuse("controller");
  }
  refused_part_ = nullptr;
  builtin_ = chosen;
  sensor_bus_ = &sensor_bus;
  control_bus_ = &control_bus;
  inputs_ = Inputs{};
  outputs_ = Outputs{};
  sent_thruster_ = {};
  est_in_ = estimation::EstimatorInput{};
  est_out_ = estimation::EstimatorOutput{};
  ctrl_out_ = control::ControllerOutput{};
  alloc_out_ = allocation::AllocationOutput{};
  modes_.init(c.timeouts.no_thruster_grace_ns);
  health_ = Health{};
  setpoint_raw_.setZero();
  setpoint_refused_ns_ = -1;
  engage_refused_ns_ = -1;
  resume_pending_ = false;
  resumed_ns_ = -1;
  overrun_seen_ = 0U;
  overrun_next_ = 0U;
  overrun_stored_ = 0U;
  for (std::size_t k = 0U; k < dp::kMaxThrusters; ++k) {
    available_[k] = false;
    thruster_fault_[k] = false;
    feedback_lost_[k] = true;
    if (k < c.allocator.thruster_count) {
      (void)allocator_.set_available(k, false);  // until its feedback says ready
    }
  }
  controller_ok_ = true;
  allocation_ok_ = true;
  estimator_ok_ = false;
  previous_alarms_ = 0U;
  command_taken_ = false;
  command_echo_ = CommandEchoReport{};
  // Start-up: no alert until every input has had its loss timeout to arrive.
  const LossTimeouts& lt = c.timeouts;
  startup_window_ns_ = std::max({lt.operator_heartbeat_ns, lt.thruster_feedback_ns,
                                 lt.rate_of_turn_ns, lt.attitude_ns, lt.wind_ns});
  alerts_.reset(startup_window_ns_, c.alarm_settings.cause_hold_ns);
  alert_tx_cursor_ = 0U;
  alert_repeat_cursor_ = 0U;
  version_countdown_ = 0U;
  datum_moves_seen_ = 0U;
  // A unit bound by NAME: ask every device to claim, so the book learns where each one is.
  claim_request_pending_ = false;
  for (std::size_t d = 0U; d < kMaxSensorDevices; ++d) {
    for (std::size_t u = 0U; u < kMaxSensorUnits; ++u) {
      claim_request_pending_ = claim_request_pending_ || c.decoder.names[d][u] != 0U;
    }
  }
  saturation_delay_.reset();
  standby_degraded_delay_.reset();
  sensor_bus_down_delay_.reset();
  control_bus_down_delay_.reset();
  sensor_error_passive_delay_.reset();
  control_error_passive_delay_.reset();
  consequence_delay_.reset();
  for (AlarmDelay& d : position_rejected_delay_) {
    d.reset();
  }
  for (AlarmDelay& d : heading_rejected_delay_) {
    d.reset();
  }
  for (AlarmDelay& d : heading_timeout_delay_) {
    d.reset();
  }
  for (AlarmDelay& d : auth_rejected_delay_) {
    d.reset();
  }
  for (AlarmDelay& d : address_conflict_delay_) {
    d.reset();
  }
  auth_rejected_units_ = 0U;
  peer_command_ns_ = -1;
  peer_commands_.fill(PeerCommand{});
  control_rx_ns_ = -1;
  drives_cut_ = false;
  control_silent_ = false;
  takeover_alarm_for_ns_ = -1;
  takeover_alarm_on_ = false;
  // Silent for two periods less than the drives' E2E timeout (0.3 s; 24 frames of 7 drives'
  // feedback): down before their feedback times out and before a pair's peer timeout (0.4 s),
  // so the drives and the peer it no longer hears are in this one alert.
  control_silent_ns_ = std::max(c.decoder.e2e_timeout_ns - 2 * c.period_ns, 2 * c.period_ns);
  telemetry_.active_alarms = 0U;
  telemetry_.thruster_count = c.allocator.thruster_count;
  initialised_ = true;
  return Status::kOk;
}

void DpNode::set_external_controller(control::Controller* controller) noexcept {
  external_ = controller;
}

control::Controller& DpNode::active_controller() noexcept {
  return external_ != nullptr ? *external_ : *builtin_;  // builtin_ is set once initialised
}

void DpNode::drain(hal::CanBus& bus, protocol::Bus which, EventCounter& counter) noexcept {
  hal::CanRxFrame rx{};
  for (std::size_t n = 0U; n < cfg_.max_frames_per_bus_per_cycle; ++n) {
    if (bus.receive(rx) != Status::kOk) {
      return;
    }
    counter.increment();
    if (rx.after_overflow) {
      decoder_.on_receive_gap(which);  // before this frame: a gap the counters cannot measure
    }
    if (which == protocol::Bus::kControl && !authenticate(rx)) {
      continue;  // held for its authenticator, or rejected (counted by the verifier)
    }
    if (which == protocol::Bus::kSensor && !rx.frame.extended && take_peer_state_via_sensor(rx)) {
      continue;  // the pair's second path (taken, held for its authenticator, or counted)
    }
    (void)decoder_.decode(rx, which, inputs_);  // every rejection is counted by the decoder
  }
  counters_.rx_drain_limit.increment();
}

// The authentication stage of a control-bus frame (issue 16): the panel's secured frames pass
// only with a verified authenticator (rx is then the verified data frame); a frame on an
// identifier only this node sends is an impostor. true: decode rx. O(pending x dlc).
bool DpNode::authenticate(hal::CanRxFrame& rx) noexcept {
  if (!rx.frame.extended && take_peer_output(rx)) {
    // Only the DpDatum of the active peer goes on, to the decoder (a standby takes its datum).
    if (rx.frame.id != protocol::kIdDpDatum) {
      return false;
    }
  }
  if (!operator_auth_.admit(rx, freshness_now_ns_)) {
    return false;
  }
  return !cfg_.redundancy.enabled || peer_auth_.admit(rx, freshness_now_ns_);
}

bool DpNode::take_peer_state_via_sensor(const hal::CanRxFrame& rx) noexcept {
  if (!cfg_.redundancy.enabled || !cfg_.redundancy.state_on_sensor_bus ||
      (rx.frame.id & ~protocol::kIdAuthOffset) != cfg_.decoder.peer_state_id) {
    return false;  // to the decoder, which counts it
  }
  hal::CanRxFrame verified = rx;
  if (peer_sensor_auth_.admit(verified, freshness_now_ns_)) {
    (void)decoder_.decode_peer_state_via_sensor(verified, inputs_);  // rejections counted there
  }
  return true;
}

bool DpNode::take_peer_output(const hal::CanRxFrame& rx) noexcept {
  const bool authenticator = (rx.frame.id & protocol::kIdAuthOffset) != 0U;
  const std::uint32_t id = rx.frame.id & ~protocol::kIdAuthOffset;
  const bool command = id >= protocol::kIdThrusterCommandBase &&
                       id < protocol::kIdThrusterCommandBase + dp::kMaxThrusters;
  const bool report = !authenticator && id >= protocol::kIdDpStatus && id <= protocol::kIdDpDatum;
  if (!command && !report) {
    return false;
  }
  if (command && cfg_.redundancy.enabled) {
    // The peer's commands, verified with dpfw's key: it is there and commands even when its
    // state does not reach this node (the arbiter then claims nothing). A forgery verifies
    // nothing (and is counted by the verifier).
    hal::CanRxFrame verified = rx;
    if (peer_auth_.admit(verified, freshness_now_ns_)) {
      peer_command_ns_ = std::max(peer_command_ns_, verified.timestamp_ns);
      counters_.peer_commands_verified.increment();
      take_peer_command(verified.frame, verified.timestamp_ns);
    }
  }
  if (cfg_.redundancy.enabled && !commanding_) {
    // The active peer's: its stream continues here in sequence if this node takes over.
    if (!authenticator) {
      (void)encoder_.follow(id, static_cast<std::uint8_t>(rx.frame.data[1] & 0x0FU));
    }
    counters_.peer_frames_followed.increment();
    return true;
  }
  if (command) {
    // A frame on an identifier only this node sends while it commands: another node is using
    // dpfw's identity (or both of a pair command: the arbiter resolves that on their states).
    counters_.impostor_frames.increment();
    auth_rejected_units_ |= std::uint32_t{1U} << 2U;  // the thruster-command stream
    return true;
  }
  return false;  // a report: the decoder counts it (not_for_us)
}

// The active peer's verified thruster command, in this node's units (the encoder's inverse:
// demand ratio of the rated thrust, azimuth), for the standby's allocator. O(signals).
void DpNode::take_peer_command(const hal::CanFrame& frame, TimeNs received_ns) noexcept {
  const std::uint32_t id = frame.id;
  if (frame.extended || id < protocol::kIdThrusterCommandBase ||
      id >= protocol::kIdThrusterCommandBase + cfg_.allocator.thruster_count) {
    return;
  }
  const protocol::MessageSpec* m = protocol::match_frame(id, false);
  if (m == nullptr) {
    return;
  }
  const std::size_t k = id - protocol::kIdThrusterCommandBase;
  const FieldReader r(*m, frame.data, peer_command_fields_);
  const bool enabled = r.optional("Enable", 0.0) > 0.5;
  PeerCommand& c = peer_commands_[k];
  c.thrust_N =
      enabled ? r.optional("DemandRatio", 0.0) * cfg_.allocator.thrusters[k].max_thrust_N : 0.0;
  c.angle_rad = r.optional("Azimuth", 0.0);
  c.received_ns = received_ns;
}

// Frame age (issue 13): a receiver whose fixes arrive later than the others'. Each PGN 129029
// states when its fix was taken (GNSS time); its age when received is the freshness clock's
// time of day then minus that. The receivers share GNSS time, so a lag of one receiver behind
// the freshest other one is that receiver's (a delayed device or path), whatever the offset of
// this node's own clock, which cancels. One receiver alone: nothing to compare. O(references^2).
void DpNode::mark_late_fixes(TimeNs now_ns) noexcept {
  std::array<double, kMaxPositionRefs> age_s{};
  std::array<bool, kMaxPositionRefs> aged{};
  for (std::size_t k = 0U; k < cfg_.estimator.position_count && k < kMaxPositionRefs; ++k) {
    const Slot<GnssQuality>& q = inputs_.gnss_quality[k];
    if (!est_in_.position[k].quality_known || !q.value.time_valid) {
      continue;
    }
    const TimeNs at_receipt_ns = freshness_now_ns_ - (now_ns - q.received_ns);
    const double day_s = 86400.0;
    double tod_s = std::fmod(static_cast<double>(at_receipt_ns) * 1e-9, day_s);
    tod_s = tod_s < 0.0 ? tod_s + day_s : tod_s;
    double a = tod_s - q.value.seconds_of_day;  // across midnight: within half a day
    a = a > 0.5 * day_s ? a - day_s : (a < -0.5 * day_s ? a + day_s : a);
    age_s[k] = a;
    aged[k] = true;
  }
  const double max_lag_s = static_cast<double>(cfg_.gnss_fix_max_lag_ns) * 1e-9;
  for (std::size_t k = 0U; k < kMaxPositionRefs; ++k) {
    double freshest_other = 1e300;
    for (std::size_t j = 0U; j < kMaxPositionRefs; ++j) {
      if (j != k && aged[j]) {
        freshest_other = std::min(freshest_other, age_s[j]);
      }
    }
    const bool late = aged[k] && freshest_other < 1e300 && cfg_.gnss_fix_max_lag_ns > 0 &&
                      age_s[k] - freshest_other > max_lag_s;
    est_in_.position[k].late = late;
    if (late) {
      counters_.gnss_late_cycles.increment();
    }
  }
}

void DpNode::build_estimator_input(TimeNs now_ns) noexcept {
  estimation::EstimatorInput& e = est_in_;
  e.now_ns = now_ns;
  // Setpoints are held in the datum while DP is engaged or about to be (a resume, or an engage
  // request taken later in this cycle): the datum may follow the ship only otherwise.
  const Slot<OperatorCommand>& op = inputs_.operator_command;
  e.datum_locked = modes_.engaged() || resume_pending_ ||
                   (op.fresh && op.value.mode == ModeRequest::kDynamicPositioning);
  for (std::size_t k = 0U; k < estimation::kMaxReferences; ++k) {
    Slot<PositionSample>& p = inputs_.position[k];
    e.position[k].fresh = p.fresh;
    e.position[k].stamp_ns = p.received_ns;
    e.position[k].lat_rad = p.value.latitude_deg * kRadPerDeg;
    e.position[k].lon_rad = p.value.longitude_deg * kRadPerDeg;
    p.fresh = false;
    // The receiver's statement of its fix (PGN 129029, 1 Hz): known while recent.
    const Slot<GnssQuality>& q = inputs_.gnss_quality[k];
    e.position[k].quality_known = recent(q, now_ns, kGnssQualityTimeout_ns);
    e.position[k].method = q.value.method;
    e.position[k].hdop_valid = q.value.hdop_valid;
    e.position[k].hdop = q.value.hdop;
    e.position[k].late = false;  // mark_late_fixes() below, over all receivers
    Slot<HeadingSample>& h = inputs_.heading[k];
    if (h.fresh && h.value.magnetic) {
      counters_.magnetic_headings.increment();  // the firmware uses true headings only
    }
    e.heading[k].fresh = h.fresh && !h.value.magnetic;
    e.heading[k].stamp_ns = h.received_ns;
    e.heading[k].heading_rad = h.value.heading_rad;
    h.fresh = false;
  }
  // Rate of turn: the freshest gyro within the timeout.
  e.rate_of_turn_valid = false;
  TimeNs best = -1;
  for (Slot<RateOfTurnSample>& r : inputs_.rate_of_turn) {
    if (recent(r, now_ns, cfg_.timeouts.rate_of_turn_ns) && r.received_ns > best) {
      best = r.received_ns;
      e.rate_of_turn_valid = true;
      e.rate_of_turn_rad_s = r.value.rate_rad_s;
    }
    r.fresh = false;
  }
  const Slot<AttitudeSample>& a = inputs_.attitude;
  if (a.fresh) {
    attitude_check_.on_sample(a.value, a.received_ns);  // a roll/pitch spike is dropped
  }
  e.attitude_valid = recent(a, now_ns, cfg_.timeouts.attitude_ns);
  e.roll_rad = attitude_check_.accepted().roll_rad;
  e.pitch_rad = attitude_check_.accepted().pitch_rad;
  inputs_.attitude.fresh = false;
  Slot<WindSample>& w = inputs_.wind;
  const bool apparent = w.value.reference == WindReference::kApparent;
  if (w.fresh && !apparent) {
    counters_.wind_unsupported.increment();
  }
  if (w.fresh && apparent) {
    wind_check_.on_sample(w.value, now_ns);  // spike and freeze checks (wind_check.hpp)
  }
  wind_received_ = recent(w, now_ns, cfg_.timeouts.wind_ns) && apparent;
  e.wind_valid = wind_received_ && wind_check_.usable();
  e.wind_speed_m_s = wind_check_.accepted().speed_m_s;
  e.wind_angle_rad = wind_check_.accepted().angle_rad;
  w.fresh = false;
  e.thrust = measured_thrust();
}

// The observer's thrust input is what the drives report they produce (feedback thrust ratio x
// rated thrust, along the reported azimuth; fixed thrusters along their mounting direction),
// not what allocation commanded: main propellers lag their command by seconds, and a bias
// estimate fed the commanded thrust absorbs the difference and feeds it back through the
// eq. (49) feed-forward (measured in HIL: 2.8 s surge lag, 2 m limit cycle in calm weather).
// A unit without valid feedback counts as producing nothing: it has been removed from allocation
// and commanded to stop. O(thrusters).
// Thruster k's feedback is E2E-valid and younger than its timeout. O(1).
bool DpNode::feedback_fresh(std::size_t k, TimeNs now_ns) const noexcept {
  return decoder_.thruster_e2e(k).valid() &&
         recent(inputs_.thruster[k], now_ns, cfg_.timeouts.thruster_feedback_ns);
}

dp::Vector3 DpNode::measured_thrust() const noexcept {
  dp::Vector3 tau = dp::Vector3::Zero();
  for (std::size_t k = 0U; k < cfg_.allocator.thruster_count; ++k) {
    const Slot<ThrusterFeedback>& s = inputs_.thruster[k];
    if (!feedback_ok_[k] || !std::isfinite(s.value.thrust_ratio) ||
        !std::isfinite(s.value.azimuth_rad)) {
      continue;
    }
    const allocation::ThrusterConfig& tc = cfg_.allocator.thrusters[k];
    const double angle =
        tc.type == allocation::ThrusterType::kAzimuth ? s.value.azimuth_rad : tc.direction_rad;
    tau += allocator_.force_of(k, s.value.thrust_ratio * tc.max_thrust_N, angle);
  }
  return tau;
}

// Thruster availability from this cycle's feedback verdicts: feedback valid, ready and not
// faulted, and following what it was sent (thruster_monitor.hpp; a mismatch is latched until
// the operator resets it); a change goes to the allocation. O(thrusters).
void DpNode::update_thrusters(TimeNs now_ns) noexcept {
  std::size_t available = 0U;
  for (std::size_t k = 0U; k < cfg_.allocator.thruster_count; ++k) {
    Slot<ThrusterFeedback>& s = inputs_.thruster[k];
    const bool fb_ok = feedback_ok_[k];
    const bool fault = fb_ok && (s.value.fault || !s.value.ready);
    // A standby sent nothing: nothing to compare (re-seeded when it commands).
    monitor_.update(k, sent_thruster_[k], fb_ok && !fault && commanding_, s.value, now_ns);
    const bool avail = fb_ok && !fault && !monitor_.mismatch(k);
    s.fresh = false;
    if (avail != available_[k]) {
      (void)allocator_.set_available(k, avail);  // k < thruster_count: cannot fail
      if (!avail) {
        counters_.thruster_unavailable.increment();
      }
      available_[k] = avail;
    }
    feedback_lost_[k] = !fb_ok;
    thruster_fault_[k] = fault;
    if (avail) {
      ++available;
    }
  }
  health_.thrusters_configured = cfg_.allocator.thruster_count;
  health_.thrusters_available = available;
}

bool DpNode::setpoint_acceptable(const OperatorCommand& cmd) const noexcept {
  if (!std::isfinite(cmd.north_m) || !std::isfinite(cmd.east_m) ||
      !std::isfinite(cmd.heading_rad)) {
    return false;
  }
  const double d = std::hypot(cmd.north_m - est_out_.eta.x(), cmd.east_m - est_out_.eta.y());
  return std::isfinite(d) && d <= cfg_.setpoint.max_distance_m;
}

void DpNode::restore_thruster_latches(std::uint32_t mask) noexcept {
  for (std::size_t k = 0U; k < cfg_.allocator.thruster_count && k < 32U; ++k) {
    if ((mask & (std::uint32_t{1U} << k)) != 0U) {
      monitor_.restore_latch(k);
    }
  }
}

std::uint32_t DpNode::thruster_latches() const noexcept {
  std::uint32_t mask = 0U;
  for (std::size_t k = 0U; k < cfg_.allocator.thruster_count && k < 32U; ++k) {
    if (monitor_.mismatch(k)) {
      mask |= std::uint32_t{1U} << k;
    }
  }
  return mask;
}

Status DpNode::request_resume(const dp::Vector3& setpoint, TimeNs until_ns) noexcept {
  if (!initialised_) {
    return Status::kNotInitialised;
  }
  if (!setpoint.allFinite()) {
    return Status::kInvalidArgument;
  }
  resume_pending_ = true;
  resume_setpoint_ = setpoint;
  resume_setpoint_.z() = dp::wrap_to_pi(setpoint.z());
  resume_until_ns_ = until_ns;
  return Status::kOk;
}

Status DpNode::set_datum(double lat_rad, double lon_rad) noexcept {
  if (!initialised_) {
    return Status::kNotInitialised;
  }
  if (modes_.engaged()) {
    return Status::kInvalidArgument;  // setpoints are held in the datum in force
  }
  return estimator_.set_datum(lat_rad, lon_rad);
}

// The resume after a restart: the same checks as an operator's engage with that setpoint.
void DpNode::try_resume(TimeNs now_ns) noexcept {
  if (!resume_pending_ || modes_.engaged()) {
    resume_pending_ = false;
    return;
  }
  if (now_ns > resume_until_ns_) {
    resume_pending_ = false;
    engage_refused_ns_ = now_ns;  // the estimate never became valid in time
    return;
  }
  if (!health_.estimate_valid || !health_.control_bus_up || health_.thrusters_available == 0U) {
    return;  // wait for the observer and the drives (their E2E streams re-synchronise)
  }
  resume_pending_ = false;
  OperatorCommand cmd{};
  cmd.north_m = resume_setpoint_.x();
  cmd.east_m = resume_setpoint_.y();
  cmd.heading_rad = resume_setpoint_.z();
  if (!setpoint_acceptable(cmd) ||
      !modes_.request(ModeRequest::kDynamicPositioning, health_, now_ns)) {
    engage_refused_ns_ = now_ns;
    return;
  }
  setpoint_raw_ = resume_setpoint_;
  counters_.setpoints_accepted.increment();
  resumed_ns_ = now_ns;
}

void DpNode::handle_operator(TimeNs now_ns) noexcept {
  Slot<OperatorCommand>& slot = inputs_.operator_command;
  if (!slot.fresh) {
    return;
  }
  slot.fresh = false;
  const OperatorCommand& cmd = slot.value;
  // The command is the latest authenticated OperatorCommand: its freshness names it in the echo.
  command_taken_ = true;
  command_echo_.freshness =
      static_cast<std::uint32_t>(operator_auth_.last_accepted_ms(0U) & 0xFFFF'FFFFU);
  command_echo_.mode = cmd.mode;
  command_echo_.outcome = CommandOutcome::kAccepted;  // each branch below says otherwise
  if (cmd.mode == ModeRequest::kStandby || cmd.mode == ModeRequest::kDynamicPositioning) {
    resume_pending_ = false;  // the operator decides
  }
  if (cmd.mode == ModeRequest::kResetThrusters) {
    // The operator's reset of latched thruster mismatches: the units return to the allocation
    // at the next cycle if their feedback allows; a unit still faulty is caught again.
    if (monitor_.reset()) {
      counters_.thruster_resets.increment();
    }
    return;
  }
  if (cmd.mode == ModeRequest::kStandby) {
    (void)modes_.request(ModeRequest::kStandby, health_, now_ns);
    return;
  }
  const dp::Vector3 target{cmd.north_m, cmd.east_m, dp::wrap_to_pi(cmd.heading_rad)};
  const bool acceptable = setpoint_acceptable(cmd);
  auto refuse = [&]() noexcept {
    if (target != last_refused_) {
      counters_.setpoints_refused.increment();  // once per distinct refused setpoint
      last_refused_ = target;
    }
    setpoint_refused_ns_ = now_ns;
  };
  if (!modes_.engaged()) {
    if (cmd.mode != ModeRequest::kDynamicPositioning) {
      command_echo_.outcome = CommandOutcome::kIgnoredInStandby;
      return;  // setpoints are taken with the engage request
    }
    if (!acceptable) {
      refuse();
      engage_refused_ns_ = now_ns;
      command_echo_.outcome = CommandOutcome::kRefusedTooFar;
      return;
    }
    if (modes_.request(ModeRequest::kDynamicPositioning, health_, now_ns)) {
      setpoint_raw_ = target;
      counters_.setpoints_accepted.increment();
    } else {
      engage_refused_ns_ = now_ns;
      command_echo_.outcome = CommandOutcome::kRefusedEngage;
    }
    return;
  }
  dp::Vector3 diff = target - setpoint_raw_;
  diff.z() = dp::wrap_to_pi(diff.z());
  if (diff.cwiseAbs().maxCoeff() < 1e-6) {
    return;  // the operator repeats the setpoint every 100 ms
  }
  if (!acceptable) {
    refuse();
    command_echo_.outcome = CommandOutcome::kRefusedTooFar;
    return;
  }
  setpoint_raw_ = target;
  reference_.set_target(target);
  counters_.setpoints_accepted.increment();
}

DpNode::DemandStage DpNode::demand(TimeNs now_ns) noexcept {
  DemandStage d{};
  telemetry_.controller_compute_ns = 0;
  if (!modes_.engaged()) {
    ctrl_out_ = control::ControllerOutput{};
    alloc_out_ = allocation::AllocationOutput{};
    demand_filtered_.setZero();
    tau_law_.setZero();
    controller_ok_ = true;
    allocation_ok_ = true;
    return d;  // nothing runs: no saturation, consequence not evaluated
  }
  const dp::Vector3& ref = reference_.step();
  control::ControllerInput in{};
  in.eta = est_out_.eta;
  in.nu = est_out_.nu;
  in.eta_d = ref;
  in.eta_d_dot = reference_.velocity();
  in.mu_hat = est_out_.mu_hat;
  in.tau_env_hat = est_out_.tau_env;
  const double dt = control_period_s(cfg_);
  const hal::Clock* clk = cfg_.compute_clock;
  const TimeNs t0 = clk != nullptr ? clk->now_ns() : 0;
  const Status st = active_controller().step(in, dt, ctrl_out_);
  if (clk != nullptr) {
    telemetry_.controller_compute_ns = clk->now_ns() - t0;
  }
  controller_ok_ = st == Status::kOk && ctrl_out_.tau.allFinite();
  if (!controller_ok_) {
    counters_.controller_failures.increment();
    ctrl_out_.tau.setZero();
    ctrl_out_.u_law.setZero();
  }
  // Demand filter (part of the built-in controller's tuning; an external controller's demand
  // goes to the allocation as it is): the allocation gets the demand low-passed per axis.
  for (Eigen::Index i = 0; i < 3; ++i) {
    const double tc = external_ != nullptr ? 0.0 : cfg_.demand_filter_time_constant_s(i);
    demand_filtered_(i) +=
        (tc > 0.0 ? dt / (tc + dt) : 1.0) * (ctrl_out_.tau(i) - demand_filtered_(i));
  }
  tau_law_ = ctrl_out_.tau;  // the law's demand: the saturation status bits read this
  ctrl_out_.tau = demand_filtered_;
  // The first commanding cycle after a takeover continues from the drives' last commands, the
  // other instance's: this node's own allocation followed its own path as the standby (the
  // azimuth hold keeps angles where the path left them), and would step. Commands older than
  // the E2E timeout (the drives' command timeout) are gone, the drives ramped down: not taken.
  if (cfg_.redundancy.enabled && !commanding_ && arbiter_.role() == RedundancyRole::kActive) {
    for (std::size_t k = 0U; k < cfg_.allocator.thruster_count; ++k) {
      const PeerCommand& c = peer_commands_[k];
      if (c.received_ns >= 0 && now_ns - c.received_ns <= cfg_.decoder.e2e_timeout_ns &&
          allocator_.seed(k, c.thrust_N, c.angle_rad) == Status::kOk) {
        counters_.peer_commands_taken.increment();
      }
    }
  }
  const Status ast = allocator_.step(ctrl_out_.tau, alloc_out_);
  allocation_ok_ = ast == Status::kOk;
  if (!allocation_ok_) {
    counters_.allocation_failures.increment();
  }
  d.controller_ok = controller_ok_;
  d.allocation_ok = allocation_ok_;
  const dp::Vector3& lim = cfg_.limits.max_abs;
  d.saturated_surge = std::fabs(tau_law_.x()) >= lim.x() * (1.0 - 1e-9);
  d.saturated_sway = std::fabs(tau_law_.y()) >= lim.y() * (1.0 - 1e-9);
  d.saturated_yaw = std::fabs(tau_law_.z()) >= lim.z() * (1.0 - 1e-9);
  const dp::Vector3 shortfall = (ctrl_out_.tau - alloc_out_.achieved).cwiseAbs().cwiseQuotient(lim);
  d.allocation_short = !alloc_out_.attainable &&
                       shortfall.maxCoeff() > cfg_.alarm_settings.saturation_shortfall_ratio;
  if (allocator_.consequence_alarm()) {
    d.consequence = ConsequenceState::kAlarm;
  } else {
    d.consequence = allocator_.consequence_sweep_complete() ? ConsequenceState::kOk
                                                            : ConsequenceState::kNotEvaluated;
  }
  return d;
}

void DpNode::make_outputs(const DemandStage& dem, AlarmMask alarms) noexcept {
  const bool engaged = modes_.engaged();
  DpStatus& st = outputs_.status;
  st.mode = modes_.mode();
  st.saturated_surge = dem.saturated_surge;
  st.saturated_sway = dem.saturated_sway;
  st.saturated_yaw = dem.saturated_yaw;
  st.consequence = dem.consequence;
  st.active_alarms = alarms;
  st.alarm_unacknowledged = alerts_.unacknowledged(AlertPriority::kAlarm);
  st.warning_unacknowledged = alerts_.unacknowledged(AlertPriority::kWarning);
  outputs_.command_taken = command_taken_;
  outputs_.command_echo = command_echo_;
  command_taken_ = false;
  outputs_.setpoint = SetpointReport{setpoint_raw_.x(), setpoint_raw_.y(), setpoint_raw_.z()};
  RedundancyReport& red = outputs_.redundancy;  // .health: the arbitration stage's
  red.role = arbiter_.role();
  red.engaged = engaged;
  red.setpoint_north_m = setpoint_raw_.x();
  red.setpoint_east_m = setpoint_raw_.y();
  red.setpoint_heading_rad = setpoint_raw_.z();
  for (std::size_t k = 0U; k < dp::kMaxThrusters; ++k) {
    ThrusterCommand& c = outputs_.thruster[k];
    c = ThrusterCommand{};
    if (!engaged || k >= cfg_.allocator.thruster_count || !available_[k]) {
      continue;  // STANDBY / unavailable: zero and disabled
    }
    const allocation::ThrusterConfig& tc = cfg_.allocator.thrusters[k];
    const allocation::ThrusterForceCommand& a = alloc_out_.commands[k];
    c.enable = true;
    c.demand_ratio = a.thrust_N / tc.max_thrust_N;  // ratio of the rated (max forward) thrust
    c.azimuth_rad = a.direction_rad;                // the encoder wraps to [0, 2 pi)
  }
  outputs_.estimate.north_m = est_out_.eta.x();
  outputs_.estimate.east_m = est_out_.eta.y();
  outputs_.estimate.heading_rad = est_out_.eta.z();
  outputs_.estimate.surge_m_s = est_out_.nu.x();
  outputs_.estimate.sway_m_s = est_out_.nu.y();
  const estimation::LocalFrame& datum = estimator_.frame();
  outputs_.datum.latitude_deg = datum.lat0_rad() * kDegPerRad;
  outputs_.datum.longitude_deg = datum.lon0_rad() * kDegPerRad;
  outputs_.datum.follows = cfg_.estimator.datum_follow_m > 0.0;
  const std::uint64_t moves = estimator_.counters().datum_moves.value();
  outputs_.datum_moved = moves != datum_moves_seen_;
  datum_moves_seen_ = moves;
  outputs_.environment.valid = est_out_.valid;
  outputs_.environment.bias_north_N = est_out_.bias_ned.x();
  outputs_.environment.bias_east_N = est_out_.bias_ned.y();
  outputs_.environment.bias_yaw_Nm = est_out_.bias_ned.z();
  outputs_.cycle = cycle_stats_;
}

void DpNode::send_outputs(TimeNs now_ns) noexcept {
  const TimeNs deadline = now_ns + cfg_.period_ns;
  std::uint32_t sent = 0U;
  hal::CanFrame f{};
  auto send = [&](Status encoded) noexcept { return send_control(encoded, f, deadline, sent); };
  // f's authenticator, signed at the cycle's freshness time (read once, in take_snapshot):
  // true when f was encoded and signed. The receiver acts on the pair only.
  hal::CanFrame auth{};
  auto sign = [&](Status encoded) noexcept {
    if (encoded != Status::kOk) {
      return false;
    }
    if (dpfw_signer_.sign(f, freshness_now_ns_, auth) != Status::kOk) {
      counters_.auth_sign_failures.increment();
      return false;
    }
    return true;
  };
  // f, then its authenticator; true when both went out.
  auto send_signed = [&](Status encoded) noexcept {
    return sign(encoded) && send(Status::kOk) && send_control(Status::kOk, auth, deadline, sent);
  };
  if (cfg_.redundancy.enabled) {
    // Every cycle, whatever the role, signed: the peer acts on it (a forged state could make
    // the active one yield). The same two frames on the sensor bus too, the second path, even
    // when the control bus refused them.
    if (sign(encoder_.redundancy(cfg_.redundancy.instance, outputs_.redundancy, f))) {
      (void)(send(Status::kOk) && send_control(Status::kOk, auth, deadline, sent));
      if (cfg_.redundancy.state_on_sensor_bus) {
        for (const hal::CanFrame* g : {&f, &auth}) {
          if (sensor_bus_->send(*g, deadline) != Status::kOk) {
            counters_.pair_sensor_tx_failures.increment();
          }
        }
      }
    }
    commanding_ = arbiter_.role() == RedundancyRole::kActive;
    if (!commanding_) {
      // Listening or standby: nothing else goes out on the control bus (the active one's
      // frames are the panel's and the drives'); the sensor bus's claim request still does.
      counters_.standby_cycles.increment();
      // Its alert changes stay in its log: the panel's alert frames are the active one's. After
      // a takeover the standing alerts go out as repetitions, with their present state.
      const std::uint32_t latest = alerts_.latest_sequence();
      counters_.alert_events_standby.add(latest - alert_tx_cursor_);
      alert_tx_cursor_ = latest;
      send_claim_request(deadline);
      (void)control_bus_->flush(now_ns);
      (void)sensor_bus_->flush(now_ns);
      telemetry_.frames_sent = sent;
      return;
    }
  }
  for (std::size_t k = 0U; k < cfg_.allocator.thruster_count; ++k) {
    if (send_signed(encoder_.thruster_command(k, outputs_.thruster[k], f))) {
      sent_thruster_[k] = outputs_.thruster[k];  // a refused frame: the drive keeps the last one
    }
  }
  send(encoder_.dp_status(outputs_.status, f));
  send(encoder_.setpoint(outputs_.setpoint, f));
  if (outputs_.command_taken) {
    send(encoder_.command_echo(outputs_.command_echo, f));
  }
  send_alert_events(f, deadline, sent);
  send(encoder_.estimate_position(outputs_.estimate, f));
  send(encoder_.estimate_motion(outputs_.estimate, f));
  send(encoder_.cycle_stats(outputs_.cycle, f));
  if (version_countdown_ == 0U || outputs_.datum_moved) {
    // 1 Hz, and in the cycle the datum moved; a pair's active one signs it for its standby.
    const Status encoded = encoder_.datum(outputs_.datum, f);
    (void)(cfg_.redundancy.enabled ? send_signed(encoded) : send(encoded));
  }
  if (version_countdown_ == 0U) {
    send(encoder_.version(version_, f));
    send(encoder_.environment(outputs_.environment, f));  // 1 Hz as well: a slow quantity
    const TimeNs per_s = kNsPerS / cfg_.period_ns;        // cfg validated: period > 0
    version_countdown_ = per_s > 1 ? static_cast<std::uint32_t>(per_s - 1) : 0U;
  } else {
    --version_countdown_;
  }
  send(FrameEncoder::heartbeat(protocol::kNodeDpfw, 5U, f));
  send_claim_request(deadline);
  (void)control_bus_->flush(now_ns);  // kWouldBlock: the rest goes next flush, by deadline
  (void)sensor_bus_->flush(now_ns);
  telemetry_.frames_sent = sent;
}

void DpNode::send_claim_request(TimeNs deadline) noexcept {
  if (!claim_request_pending_) {
    return;
  }
  // ISO request for the address claim, from the null address (dpfw claims none: it only
  // listens on the sensor bus), to every device; once, in the first cycle.
  claim_request_pending_ = false;
  hal::CanFrame q{};
  if (protocol::encode_iso_request(protocol::kPgnIsoAddressClaim, protocol::kNullAddress,
                                   protocol::kGlobalAddress, q) != Status::kOk ||
      sensor_bus_->send(q, deadline) != Status::kOk) {
    counters_.tx_send_failures.increment();
  } else {
    counters_.claim_requests_sent.increment();
  }
}

// Stage 1: frames in, decoded into Inputs; E2E timeouts; each thruster's feedback verdict; the
// estimator's input. O(frames + thrusters).
void DpNode::take_snapshot(TimeNs now_ns) noexcept {
  // The freshness time first: the sensor bus carries a pair's signed states too.
  freshness_now_ns_ = security::freshness_time(cfg_.security.freshness_clock, now_ns);
  drain(*sensor_bus_, protocol::Bus::kSensor, counters_.rx_sensor_frames);
  const std::uint32_t control_before = counters_.rx_control_frames.value();
  drain(*control_bus_, protocol::Bus::kControl, counters_.rx_control_frames);
  if (counters_.rx_control_frames.value() != control_before || control_rx_ns_ < 0) {
    control_rx_ns_ = now_ns;  // the bus talks to this node (from the first cycle on)
  }
  operator_auth_.poll(now_ns);
  std::uint32_t rejected = operator_auth_.take_rejections();
  if (cfg_.redundancy.enabled) {
    peer_auth_.poll(now_ns);
    peer_sensor_auth_.poll(now_ns);
    if ((peer_auth_.take_rejections() | peer_sensor_auth_.take_rejections()) != 0U) {
      rejected |= std::uint32_t{1U} << 3U;  // the pair's states
    }
  }
  // After a stall the queues hold frames older than the freshness window: stale by this node's
  // gap, not an attack (counted by the verifiers, not alarmed while the backlog drains).
  if (stall_ns_ < 0 || now_ns - stall_ns_ >= startup_window_ns_) {
    auth_rejected_units_ |= rejected;
  }
  decoder_.poll(now_ns);
  const bool control_up = bus_up(*control_bus_);
  for (std::size_t k = 0U; k < dp::kMaxThrusters; ++k) {
    feedback_ok_[k] = k < cfg_.allocator.thruster_count && control_up && feedback_fresh(k, now_ns);
  }
  build_estimator_input(now_ns);
  mark_late_fixes(now_ns);
}

// Stage 2. O(estimator step).
DpNode::EstimateStage DpNode::estimate() noexcept {
  estimator_ok_ = estimator_.step(est_in_, est_out_) == Status::kOk;
  if (!estimator_ok_) {
    counters_.estimator_failures.increment();
  }
  EstimateStage e{};
  e.valid = estimator_ok_ && est_out_.valid && est_out_.eta.allFinite() &&
            est_out_.nu.allFinite() && est_out_.mu_hat.allFinite() && est_out_.tau_env.allFinite();
  return e;
}

// Stage 3: thrusters, operator, buses -> the mode logic's Health. O(thrusters).
DpNode::BusStage DpNode::assess_health(TimeNs now_ns, const EstimateStage& est) noexcept {
  update_thrusters(now_ns);
  const Slot<std::uint8_t>& hb = inputs_.heartbeat[protocol::kNodeOperator];
  health_.operator_alive = recent(hb, now_ns, cfg_.timeouts.operator_heartbeat_ns);
  health_.sensor_bus_up = bus_up(*sensor_bus_);
  // A control bus that delivers nothing (every drive sends its feedback each period) while the
  // interface is up: this node's receive path failed. It is down to this node, one alert
  // (control_bus_down) for the drives and the panel it no longer hears, and the node is unable.
  const bool control_silent = now_ns - control_rx_ns_ > control_silent_ns_;
  if (control_silent && !control_silent_) {
    counters_.control_bus_silences.increment();
  }
  control_silent_ = control_silent;
  health_.control_bus_up = bus_up(*control_bus_) && !control_silent;
  health_.estimate_valid = est.valid;
  health_.dead_reckoning = est_out_.dead_reckoning;
  health_.heading_dead_reckoning = est_out_.heading_dead_reckoning;
  health_.controller_ok = controller_ok_ && allocation_ok_;  // the previous demand stage
  return BusStage{bus_error_passive(*sensor_bus_), bus_error_passive(*control_bus_)};
}

// Stage 4: operator command, mode logic, and on engage a fresh start of the reference model,
// the controller and the allocation. O(thrusters).
void DpNode::update_modes(TimeNs now_ns) noexcept {
  handle_operator(now_ns);
  try_resume(now_ns);
  modes_.update(health_, now_ns);
  if (modes_.just_engaged()) {
    // Start from rest at the present estimate, then move to the accepted setpoint.
    reference_.reset(est_out_.eta);
    reference_.set_target(setpoint_raw_);
    builtin_->reset();                      // an external controller is its owner's to reset
    (void)allocator_.init(cfg_.allocator);  // validated in init(): restart from zero thrust
    for (std::size_t k = 0U; k < cfg_.allocator.thruster_count; ++k) {
      (void)allocator_.set_available(k, available_[k]);
    }
    modes_.clear_edge();
  }
  if (!modes_.engaged()) {
    setpoint_raw_ = est_out_.eta;  // STANDBY: the display shows the estimate as the setpoint
  }
}

// Stage 3b, a redundant pair: the role of this cycle, and a standby holds what the active one
// holds. O(1).
void DpNode::arbitrate(TimeNs now_ns, const EstimateStage& est) noexcept {
  if (!cfg_.redundancy.enabled) {
    return;
  }
  // How well this instance could hold the ship now (what the peer's takeover decision reads).
  const bool able = est.valid && controller_ok_ && allocation_ok_ && health_.control_bus_up &&
                    health_.thrusters_available > 0U;
  // Degraded too while the peer's commands are heard but not its state: this one could not
  // take over at the peer's setpoint (the active one says so: standby_controller_degraded).
  const RedundancyHealth health = !able ? RedundancyHealth::kUnable
                                  : (ModeLogic::degraded(health_) || arbiter_.peer_state_unheard())
                                      ? RedundancyHealth::kDegraded
                                      : RedundancyHealth::kFull;
  TimeNs drive_heard_ns = -1;  // any drive's last feedback
  for (std::size_t k = 0U; k < cfg_.allocator.thruster_count; ++k) {
    drive_heard_ns = std::max(drive_heard_ns, inputs_.thruster[k].received_ns);
  }
  drives_cut_ = drives_cut_with_peer(now_ns);  // also the alarm's, in evaluate_alerts()
  const bool second_path = cfg_.redundancy.state_on_sensor_bus;
  (void)arbiter_.step(now_ns, inputs_.peer, health, peer_command_ns_, drive_heard_ns, drives_cut_,
                      second_path ? &inputs_.peer_via_sensor : nullptr);
  outputs_.redundancy.health = health;
  follow_peer(now_ns);
}

bool DpNode::drives_cut_with_peer(TimeNs now_ns) const noexcept {
  // The peer's last frame on the control bus, its state or a verified command.
  const TimeNs peer_ns = std::max(inputs_.peer.received_ns, peer_command_ns_);
  // A drive is silent after 2 periods (each sends its feedback every period).
  const TimeNs silent_ns = 2 * cfg_.period_ns;
  const TimeNs window_ns = kSplitWindowPeriods * cfg_.period_ns;
  const bool second_path = cfg_.redundancy.state_on_sensor_bus && inputs_.peer_via_sensor.ever();
  const TimeNs via_sensor_ns = inputs_.peer_via_sensor.received_ns;
  if (second_path && now_ns - via_sensor_ns <= silent_ns) {
    // The peer talks on the sensor bus. Silent on the control bus while this node hears some
    // drives but not all (one never heard counts: a node started during the cut): the bus is
    // cut between the two. Every drive heard: only the peer's control frames are lost (a
    // filter), no cut; none: this node is deaf (control_bus_down says so).
    if (peer_ns >= 0 && now_ns - peer_ns <= silent_ns) {
      return false;
    }
    bool heard = false;
    bool missing = false;
    for (std::size_t k = 0U; k < cfg_.allocator.thruster_count; ++k) {
      const TimeNs r = inputs_.thruster[k].received_ns;
      const bool now_heard = r >= 0 && now_ns - r <= silent_ns;
      heard = heard || now_heard;
      missing = missing || !now_heard;
    }
    return heard && missing;
  }
  if (peer_ns < 0) {
    return false;
  }
  // The peer silent on both paths: when the second path was live as it fell silent on the
  // control bus (both carry the frames of one cycle within microseconds), it died, perhaps with
  // drives' nodes (one supply): no cut, the standby takes over. A second path silent before
  // that, or one that went on after it (the cut came first, then the peer went), says nothing:
  // then the drives' pattern alone.
  if (second_path && via_sensor_ns >= peer_ns - window_ns &&
      via_sensor_ns <= peer_ns + cfg_.period_ns / 2) {
    return false;
  }
  // One that fell silent within kSplitWindowPeriods of the peer went with it. Others still
  // heard: not deaf.
  bool cut = false;
  bool heard = false;
  for (std::size_t k = 0U; k < cfg_.allocator.thruster_count; ++k) {
    const TimeNs r = inputs_.thruster[k].received_ns;
    if (r < 0) {
      continue;
    }
    if (now_ns - r <= silent_ns) {
      heard = true;
    } else if (r >= peer_ns - window_ns && r <= peer_ns + window_ns) {
      cut = true;
    }
  }
  return cut && heard;
}

void DpNode::follow_peer(TimeNs now_ns) noexcept {
  const PeerState& p = arbiter_.peer();  // the newer of the two paths' states
  if (arbiter_.role() != RedundancyRole::kStandby || !arbiter_.peer_alive() ||
      p.role != RedundancyRole::kActive) {
    peer_mismatch_cycles_ = 0U;
    return;
  }
  // The active one's datum (DpDatum, once a second; on the 1e-5 deg grid both keep).
  const Slot<DatumSample>& d = inputs_.peer_datum;
  const estimation::LocalFrame& own = estimator_.frame();
  const bool datum_differs = d.ever() && now_ns - d.received_ns <= 3 * kNsPerS &&
                             (std::abs(d.value.latitude_deg - own.lat0_rad() * kDegPerRad) >
                                  0.5 * estimation::kDatumGridDeg ||
                              std::abs(d.value.longitude_deg - own.lon0_rad() * kDegPerRad) >
                                  0.5 * estimation::kDatumGridDeg);
  const dp::Vector3 target{p.setpoint_north_m, p.setpoint_east_m,
                           dp::wrap_to_pi(p.setpoint_heading_rad)};
  dp::Vector3 diff = target - setpoint_raw_;
  diff.z() = dp::wrap_to_pi(diff.z());
  // The frame carries the positions at the operator command's resolution (0.1 m) and the
  // heading on a 2e-4 rad grid: differences within 0.6 of a step are the frame's rounding.
  const bool setpoint_differs =
      p.engaged && modes_.engaged() &&
      (std::abs(diff.x()) > 0.06 || std::abs(diff.y()) > 0.06 || std::abs(diff.z()) > 1.2e-4);
  const bool engage_differs = p.engaged != modes_.engaged();
  if (!datum_differs && !setpoint_differs && !engage_differs) {
    peer_mismatch_cycles_ = 0U;
    return;
  }
  if (++peer_mismatch_cycles_ < kPeerMismatchCycles) {
    return;
  }
  peer_mismatch_cycles_ = 0U;
  counters_.peer_resyncs.increment();
  resume_pending_ = false;  // the active one decides what is held
  if (datum_differs) {
    if (modes_.engaged()) {
      (void)modes_.request(ModeRequest::kStandby, health_, now_ns);  // re-engaged once on it
    } else {
      (void)set_datum(d.value.latitude_deg * kRadPerDeg, d.value.longitude_deg * kRadPerDeg);
    }
    return;
  }
  if (!p.engaged) {
    (void)modes_.request(ModeRequest::kStandby, health_, now_ns);
    return;
  }
  if (!modes_.engaged()) {
    OperatorCommand cmd{};
    cmd.mode = ModeRequest::kDynamicPositioning;
    cmd.north_m = target.x();
    cmd.east_m = target.y();
    cmd.heading_rad = target.z();
    if (setpoint_acceptable(cmd) &&
        modes_.request(ModeRequest::kDynamicPositioning, health_, now_ns)) {
      setpoint_raw_ = target;  // update_modes starts the reference model on it
    }
    return;
  }
  setpoint_raw_ = target;
  reference_.set_target(target);
}

// Stage 6: every alarm bit of this cycle, from the stages' outputs. The delayed ones (rejected
// references, saturation, consequence) must hold for their configured time. O(thrusters +
// references).
AlarmMask DpNode::evaluate_alerts(TimeNs now_ns, const EstimateStage& est, const BusStage& buses,
                                  const DemandStage& dem) noexcept {
  AlarmMask alarms = 0U;
  alarm_units_.fill(0U);
  // An alarm of unit k (reference k, gyro k, thruster k): the bit and the unit (alarm_units).
  auto set_unit = [&](Alarm a, std::size_t k, bool on) noexcept {
    set(alarms, a, on);
    if (on && k < 32U) {
      alarm_units_[static_cast<std::size_t>(a)] |= std::uint32_t{1U} << k;
    }
  };
  // Position and heading references, estimator.
  const TimeNs ref_delay = cfg_.alarm_settings.reference_rejected_ns;
  const TimeNs ref_hold = cfg_.alarm_settings.reference_rejected_hold_ns;
  for (std::size_t k = 0U; k < cfg_.estimator.position_count; ++k) {
    const estimation::ReferenceState s = estimator_.positions().state(k);
    set_unit(Alarm::kPositionRefLost, k, s == estimation::ReferenceState::kTimeout);
    const bool rejected =
        estimator_.positions().alarm(k) && s != estimation::ReferenceState::kTimeout;
    set_unit(Alarm::kPositionRefRejected, k,
             position_rejected_delay_[k].update(rejected, now_ns, ref_delay, ref_hold));
  }
  // A gyro has no "lost" alert of its own: heading_ref_rejected covers its timeout too, with
  // the delay but without the off-delay (a timeout ends when frames come; the hold is for a
  // reference that passes its checks now and then). Otherwise the hold outlasts a sensor bus
  // outage's cause hold and the gyros raise their own alerts after the bus is back.
  for (std::size_t k = 0U; k < cfg_.estimator.heading_count; ++k) {
    const bool timed_out = estimator_.headings().state(k) == estimation::ReferenceState::kTimeout;
    const bool rejected = estimator_.headings().alarm(k) && !timed_out;
    const bool held = heading_rejected_delay_[k].update(rejected, now_ns, ref_delay, ref_hold);
    const bool lost = heading_timeout_delay_[k].update(timed_out, now_ns, ref_delay, 0);
    set_unit(Alarm::kHeadingRefRejected, k, held || lost);
  }
  // Two usable references that disagree (the vote needs three): the operator must choose.
  set(alarms, Alarm::kPositionRefsDisagree, estimator_.positions().disagree());
  set(alarms, Alarm::kHeadingRefsDisagree, estimator_.headings().disagree());
  set(alarms, Alarm::kDeadReckoning, est_out_.dead_reckoning);
  set(alarms, Alarm::kHeadingLost, est_out_.heading_dead_reckoning);
  set(alarms, Alarm::kEstimatorInvalid, !est.valid);
  set(alarms, Alarm::kAttitudeLost, cfg_.decoder.fitted(kMruDevice) && !est_in_.attitude_valid);
  set(alarms, Alarm::kAttitudeSensorFault,
      cfg_.decoder.fitted(kMruDevice) && attitude_check_.fault(now_ns));
  // The gyros send the rate of turn; without it a heading loss has nothing to integrate.
  set(alarms, Alarm::kRateOfTurnLost,
      cfg_.decoder.fitted(kGyroDevice) && !est_in_.rate_of_turn_valid);
  // No wind data (wind_lost) and implausible data (wind_sensor_fault) are separate alerts.
  set(alarms, Alarm::kWindLost, cfg_.decoder.fitted(kWindDevice) && !wind_received_);
  set(alarms, Alarm::kWindSensorFault,
      cfg_.decoder.fitted(kWindDevice) && wind_check_.fault(now_ns));
  // Thrusters, operator, buses.
  for (std::size_t k = 0U; k < cfg_.allocator.thruster_count; ++k) {
    set_unit(Alarm::kThrusterFeedbackLost, k, feedback_lost_[k]);
    set_unit(Alarm::kThrusterFault, k, thruster_fault_[k]);
    set_unit(Alarm::kThrusterMismatch, k, monitor_.mismatch(k));
  }
  // Authentication: raised at the first rejected frame of an identifier, held while rejections
  // go on and for the hold time after the last (one alert per attack).
  for (std::size_t u = 0U; u < protocol::kSecuredStreams; ++u) {
    const bool hit = ((auth_rejected_units_ >> u) & 1U) != 0U;
    set_unit(Alarm::kFrameAuthRejected, u,
             auth_rejected_delay_[u].update(hit, now_ns, 0,
                                            cfg_.alarm_settings.frame_auth_rejected_hold_ns));
  }
  auth_rejected_units_ = 0U;
  // A sensor unit whose address a device of another NAME took, or whose device cannot claim
  // one: its frames are refused until its NAME claims an address again.
  const std::uint32_t conflicts =
      decoder_.address_book().conflicts() | decoder_.take_address_conflicts();
  for (std::size_t u = 0U; u < kMaxSensorUnitBits; ++u) {
    set_unit(Alarm::kSensorAddressConflict, u,
             address_conflict_delay_[u].update(((conflicts >> u) & 1U) != 0U, now_ns, 0,
                                               cfg_.alarm_settings.address_conflict_hold_ns));
  }
  set(alarms, Alarm::kOperatorHeartbeatLost, !health_.operator_alive);
  // A bus that comes and goes while an interface restarts is one alert (the off-delay).
  const TimeNs bus_hold = cfg_.alarm_settings.bus_down_hold_ns;
  set(alarms, Alarm::kSensorBusDown,
      sensor_bus_down_delay_.update(!health_.sensor_bus_up, now_ns, 0, bus_hold));
  set(alarms, Alarm::kControlBusDown,
      control_bus_down_delay_.update(!health_.control_bus_up, now_ns, 0, bus_hold));
  // A bus losing frames of its sequenced streams (the sensors' SIDs, the control frames' E2E
  // counters): one alert for the bus, the sensors' and thrusters' timeouts under it.
  std::uint64_t control_received = 0U;
  std::uint64_t control_lost = 0U;
  decoder_.control_sequence_totals(control_received, control_lost);
  const DecoderCounters& dc = decoder_.counters();
  if (stall_ns_ >= 0 && now_ns - stall_ns_ < startup_window_ns_) {
    for (FrameLossCheck& c : frame_loss_) {
      c.restart();  // the frames lost to this node's own stall, and its backlog: not the bus's
    }
  }
  set(alarms, Alarm::kSensorBusFrameLoss,
      frame_loss_[static_cast<std::size_t>(protocol::Bus::kSensor)].update(
          dc.sid_received.value(), dc.sid_lost.value(), now_ns));
  set(alarms, Alarm::kControlBusFrameLoss,
      frame_loss_[static_cast<std::size_t>(protocol::Bus::kControl)].update(control_received,
                                                                            control_lost, now_ns));
  // A pair's control bus cut in two: the peer and the drives on its side fell silent together.
  set(alarms, Alarm::kControlBusSplit, cfg_.redundancy.enabled && drives_cut_);
  const TimeNs passive_delay = cfg_.alarm_settings.bus_error_passive_ns;
  set(alarms, Alarm::kSensorBusErrorPassive,
      sensor_error_passive_delay_.update(buses.sensor_error_passive, now_ns, passive_delay));
  set(alarms, Alarm::kControlBusErrorPassive,
      control_error_passive_delay_.update(buses.control_error_passive, now_ns, passive_delay));
  // Modes and setpoint.
  const bool engaged = modes_.engaged();
  set(alarms, Alarm::kNoThrusterAvailable, engaged && health_.thrusters_available == 0U);
  set(alarms, Alarm::kSetpointRefused,
      setpoint_refused_ns_ >= 0 &&
          now_ns - setpoint_refused_ns_ <= cfg_.timeouts.setpoint_alarm_hold_ns);
  set(alarms, Alarm::kCycleOverruns, overruns_repeated(now_ns));
  set(alarms, Alarm::kResumedAfterRestart,
      resumed_ns_ >= 0 && now_ns - resumed_ns_ <= cfg_.timeouts.setpoint_alarm_hold_ns);
  // A node flooding an identifier, per bus (its monitor's reports; none: nothing judged).
  for (std::size_t b = 0U; b < babbler_.size(); ++b) {
    set_unit(Alarm::kBusBabbler, b, babbler_[b].update(bus_load_[b], bus_load_ns_[b], now_ns));
  }
  // A redundant pair: this one took over (held setpoint_alarm_hold, and while the other one is
  // still missing or worse: the one fault), or, active, it has no standby able to take over
  // (lost), or only one less healthy than itself (degraded: its own sensor bus, say). Each
  // names the other instance: the one that failed, is missing or is degraded.
  if (cfg_.redundancy.enabled) {
    const std::size_t other = cfg_.redundancy.instance == 0U ? 1U : 0U;
    const bool active = arbiter_.role() == RedundancyRole::kActive;
    const TimeNs took = arbiter_.takeover_ns();
    // Held without a break from the takeover on (a new takeover starts it again): the other one
    // becoming worse later is its own fault, with its own alert (standby lost or degraded).
    if (took != takeover_alarm_for_ns_) {
      takeover_alarm_for_ns_ = took;
      takeover_alarm_on_ = true;
    }
    takeover_alarm_on_ =
        takeover_alarm_on_ && active && took >= 0 &&
        (now_ns - took <= cfg_.timeouts.setpoint_alarm_hold_ns || arbiter_.peer_worse());
    set_unit(Alarm::kControllerTakeover, other, takeover_alarm_on_);
    set_unit(Alarm::kStandbyControllerLost, other, active && arbiter_.peer_missing());
    set_unit(
        Alarm::kStandbyControllerDegraded, other,
        standby_degraded_delay_.update(active && arbiter_.peer_worse() && !arbiter_.peer_missing(),
                                       now_ns, cfg_.alarm_settings.standby_degraded_ns));
  }
  set(alarms, Alarm::kEngageRefused,
      engage_refused_ns_ >= 0 &&
          now_ns - engage_refused_ns_ <= cfg_.timeouts.setpoint_alarm_hold_ns);
  // Demand: faults, and a limit held for seconds (the status bits report each cycle's): the
  // controller clipped, or the allocation short of the demand by more than the shortfall ratio.
  set(alarms, Alarm::kControllerFault, !dem.controller_ok);
  set(alarms, Alarm::kAllocationFault, !dem.allocation_ok);
  set(alarms, Alarm::kSaturation,
      saturation_delay_.update(
          engaged && (ctrl_out_.saturated || dem.saturated_surge || dem.saturated_sway ||
                      dem.saturated_yaw || dem.allocation_short),
          now_ns, cfg_.alarm_settings.saturation_ns));
  set(alarms, Alarm::kConsequence,
      consequence_delay_.update(dem.consequence == ConsequenceState::kAlarm, now_ns,
                                cfg_.alarm_settings.consequence_ns));
  return alarms;
}

// Repeated overruns: each missed period (an overrun, and each period it skipped: a stall of
// N periods counts about N; the program's counts only grow) is stamped now; the alarm holds
// while overrun_count of them fall within overrun_window_ns of each other and for that window
// after the last. O(overrun_count).
bool DpNode::overruns_repeated(TimeNs now_ns) noexcept {
  const AlarmSettings& a = cfg_.alarm_settings;
  const std::uint32_t total = cycle_stats_.overruns + cycle_stats_.slips;
  const std::uint32_t fresh = total > overrun_seen_ ? total - overrun_seen_ : 0U;
  overrun_seen_ = total;
  for (std::uint32_t i = 0U; i < fresh && i < kMaxOverrunCount; ++i) {
    overrun_ns_[overrun_next_] = now_ns;
    overrun_next_ = (overrun_next_ + 1U) % kMaxOverrunCount;
    overrun_stored_ = overrun_stored_ < kMaxOverrunCount ? overrun_stored_ + 1U : overrun_stored_;
  }
  if (overrun_stored_ < a.overrun_count) {
    return false;
  }
  const std::size_t newest = (overrun_next_ + kMaxOverrunCount - 1U) % kMaxOverrunCount;
  const std::size_t oldest =
      (overrun_next_ + kMaxOverrunCount - a.overrun_count) % kMaxOverrunCount;
  return overrun_ns_[newest] - overrun_ns_[oldest] <= a.overrun_window_ns &&
         now_ns - overrun_ns_[newest] <= a.overrun_window_ns;
}

void DpNode::count_alarm_edges(AlarmMask alarms) noexcept {
  const AlarmMask rising = alarms & ~previous_alarms_;
  for (std::size_t b = 0U; b < kAlarmCount; ++b) {
    if ((rising & (AlarmMask{1U} << b)) != 0U) {
      alarm_raises_[b].increment();
      counters_.alarm_raises.increment();
    }
  }
  previous_alarms_ = alarms;
}

void DpNode::manage_alerts(AlarmMask alarms, TimeNs now_ns) noexcept {
  alerts_.update(alarms, alarm_units_, now_ns);
  Inputs& in = inputs_;
  for (std::size_t i = 0U; i < in.alert_ack_count && i < in.alert_acks.size(); ++i) {
    const AlertAcknowledgement& a = in.alert_acks[i];
    (void)(a.all ? alerts_.acknowledge_all(now_ns)
                 : alerts_.acknowledge(a.alarm_bit, a.unit, now_ns));  // 0: counted there
  }
  in.alert_ack_count = 0U;
}

// Sends frame f (just encoded with status `encoded`) on the control bus; counts a refused send
// and each frame sent. O(1).
bool DpNode::send_control(Status encoded, const hal::CanFrame& f, TimeNs deadline,
                          std::uint32_t& sent) noexcept {
  if (encoded != Status::kOk) {
    return false;
  }
  if (control_bus_->send(f, deadline) != Status::kOk) {
    counters_.tx_send_failures.increment();
    return false;
  }
  ++sent;
  return true;
}

// Alert changes in order, at most kAlertEventsPerCycle per cycle; in a cycle without one, the
// next standing alert is repeated so that a panel that joined late learns the whole list.
// O(kAlertEventsPerCycle + alert instances).
void DpNode::send_alert_events(hal::CanFrame& f, TimeNs deadline, std::uint32_t& sent) noexcept {
  std::array<AlertChange, kAlertEventsPerCycle> changes{};
  std::uint32_t lost = 0U;
  const std::size_t n = alerts_.read_changes(alert_tx_cursor_, changes, lost);
  for (std::uint32_t i = 0U; i < lost; ++i) {
    counters_.alert_events_lost.increment();
  }
  auto send_one = [&](const AlertChange& c, bool repeat) noexcept {
    return send_control(encoder_.alert_event(c, repeat, f), f, deadline, sent);
  };
  for (std::size_t i = 0U; i < n; ++i) {
    if (send_one(changes[i], false)) {
      counters_.alert_events_sent.increment();
    }
  }
  if (n == 0U) {
    AlertChange standing{};
    if (alerts_.next_standing(alert_repeat_cursor_, standing) && send_one(standing, true)) {
      counters_.alert_repeats_sent.increment();
    }
  }
}

void DpNode::write_telemetry(TimeNs now_ns, const EstimateStage& est) noexcept {
  DpNodeTelemetry& t = telemetry_;
  t.time_ns = now_ns;
  t.mode = outputs_.status.mode;
  t.role = arbiter_.role();
  t.health = outputs_.redundancy.health;
  t.peer_alive = arbiter_.peer_alive();
  t.active_alarms = outputs_.status.active_alarms;
  t.alarm_units = alarm_units_;
  t.setpoint_raw = setpoint_raw_;
  t.datum_lat_deg = estimator_.frame().lat0_rad() * kDegPerRad;
  t.datum_lon_deg = estimator_.frame().lon0_rad() * kDegPerRad;
  t.setpoint_ref = modes_.engaged() ? reference_.position() : est_out_.eta;
  t.eta = est_out_.eta;
  t.nu = est_out_.nu;
  t.tau_env_hat = est_out_.tau_env;
  t.mu_hat = est_out_.mu_hat;
  t.u_law = ctrl_out_.u_law;
  t.tau_cmd = ctrl_out_.tau;
  t.tau_allocated = alloc_out_.achieved;
  t.saturated_surge = outputs_.status.saturated_surge;
  t.saturated_sway = outputs_.status.saturated_sway;
  t.saturated_yaw = outputs_.status.saturated_yaw;
  t.consequence = outputs_.status.consequence;
  t.thruster = outputs_.thruster;
  t.thruster_available = available_;
  t.estimate_valid = est.valid;
  t.external_controller = external_ != nullptr;
  t.cycle = counters_.cycles.value();
}

Status DpNode::run_cycle(TimeNs now_ns) noexcept {
  if (!initialised_) {
    return Status::kNotInitialised;
  }
  counters_.cycles.increment();
  // A stall (this node was not run for longer than the shortest loss timeout the inputs have):
  // every input's age was measured across the node's own gap, so the losses it now sees are
  // its own stall's, not the inputs'. The start-up window starts again (overruns excepted: that
  // is the stall's alert).
  if (last_cycle_ns_ >= 0 && now_ns - last_cycle_ns_ > kStallGapPeriods * cfg_.period_ns) {
    counters_.stalls.increment();
    alerts_.restart_inhibit(now_ns, alarm_bit(Alarm::kCycleOverruns));
    stall_ns_ = now_ns;
    // A pair: the peer may command now; its frames in the queue are its, not an impostor's.
    commanding_ = !cfg_.redundancy.enabled;
  }
  last_cycle_ns_ = now_ns;
  take_snapshot(now_ns);
  const EstimateStage est = estimate();
  const BusStage buses = assess_health(now_ns, est);
  arbitrate(now_ns, est);
  update_modes(now_ns);
  const DemandStage dem = demand(now_ns);
  const AlarmMask alarms = evaluate_alerts(now_ns, est, buses, dem);
  count_alarm_edges(alarms);
  manage_alerts(alarms, now_ns);
  make_outputs(dem, alarms);
  write_telemetry(now_ns, est);
  send_outputs(now_ns);
  return Status::kOk;
}

}  // namespace dp::app
