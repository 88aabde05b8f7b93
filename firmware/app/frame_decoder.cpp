#include "firmware/app/frame_decoder.hpp"

#include "firmware/protocol/gnss_position_data.hpp"
#include "firmware/protocol/signal_codec.hpp"

namespace dp::app {

namespace {

using protocol::Bus;
using protocol::MessageSpec;
using protocol::Payload;

bool has_duplicates(const SourceAddresses& ids) noexcept {
  std::size_t first = 0U;
  std::size_t second = 0U;
  return first_duplicate_source(ids, first, second) != kNoSource;
}

}  // namespace

bool DecoderConfig::fitted(std::size_t device) const noexcept {
  if (device >= sources.size()) {
    return false;
  }
  for (const std::uint8_t a : sources[device]) {
    if (a != kNoSource) {
      return true;
    }
  }
  return false;
}

Status FrameDecoder::init(const DecoderConfig& config) noexcept {
  initialised_ = false;
  if (config.thruster_count > dp::kMaxThrusters) {
    return Status::kInvalidArgument;
  }
  if (config.sensors == nullptr || validate_sensor_registry(*config.sensors) != Status::kOk) {
    return Status::kInvalidArgument;
  }
  // An address serves one unit of a device (a GNSS that also sends heading is configured once
  // as GNSS and once as gyro: those are different PGNs, so that is allowed). Rows beyond the
  // registry's devices and units beyond a device's count must stay empty.
  for (std::size_t d = 0U; d < config.sources.size(); ++d) {
    const std::size_t units =
        d < config.sensors->devices.size() ? config.sensors->devices[d].units : 0U;
    for (std::size_t u = units; u < kMaxSensorUnits; ++u) {
      if (config.sources[d][u] != kNoSource) {
        return Status::kInvalidArgument;
      }
    }
    if (has_duplicates(config.sources[d])) {
      return Status::kInvalidArgument;
    }
  }
  sensor_layouts_.fill(nullptr);
  for (std::size_t i = 0U; i < config.sensors->messages.size(); ++i) {
    sensor_layouts_[i] = sensor_layout(config.sensors->messages[i]);
    sid_signals_[i] = sensor_layouts_[i] != nullptr ? sensor_layouts_[i]->signal("Sid") : nullptr;
    for (protocol::SidSequence& q : sid_[i]) {
      q.reset();
    }
  }
  protocol::E2eReceiverConfig rc{};
  rc.expected_dlc = 8U;
  rc.max_delta = config.e2e_max_delta;
  rc.sync_frames = config.e2e_sync_frames;
  rc.timeout_ns = config.e2e_timeout_ns;
  for (std::size_t k = 0U; k < dp::kMaxThrusters; ++k) {
    rc.data_id = static_cast<std::uint16_t>(protocol::kIdThrusterFeedbackBase + k);
    if (thruster_rx_[k].init(rc) != Status::kOk) {
      return Status::kInvalidArgument;
    }
  }
  rc.data_id = static_cast<std::uint16_t>(protocol::kIdOperatorCommand);
  if (operator_rx_.init(rc) != Status::kOk) {
    return Status::kInvalidArgument;
  }
  // Acknowledgements are sporadic (one frame each): the first after a silence is taken. The CRC
  // guards it; an acknowledgement changes what the panel shows, never what the ship does.
  rc.data_id = static_cast<std::uint16_t>(protocol::kIdAlertAcknowledge);
  rc.sync_frames = 1U;
  if (ack_rx_.init(rc) != Status::kOk) {
    return Status::kInvalidArgument;
  }
  if (config.peer_state_id != 0U) {
    if (config.peer_state_id < protocol::kIdDpRedundancyBase ||
        config.peer_state_id >= protocol::kIdDpRedundancyBase + protocol::kRedundancyInstances) {
      return Status::kInvalidArgument;
    }
    rc.sync_frames = config.e2e_sync_frames;
    rc.data_id = static_cast<std::uint16_t>(config.peer_state_id);
    // The second path (the sensor bus) has its own sequence: the same frame on both is no
    // repetition.
    if (peer_rx_.init(rc) != Status::kOk || peer_sensor_rx_.init(rc) != Status::kOk) {
      return Status::kInvalidArgument;
    }
    // The datum comes once a second (and when it moves): the first after a silence is taken.
    rc.sync_frames = 1U;
    rc.timeout_ns = 3 * kNsPerS;
    rc.data_id = static_cast<std::uint16_t>(protocol::kIdDpDatum);
    if (peer_datum_rx_.init(rc) != Status::kOk) {
      return Status::kInvalidArgument;
    }
  }
  if (address_book_.init(config.sources, config.names) != Status::kOk) {
    return Status::kInvalidArgument;
  }
  // NMEA 2000: the frames of one fast packet come within 750 ms (Appendix B).
  if (fast_packets_.init(750 * kNsPerMs) != Status::kOk) {
    return Status::kInvalidArgument;
  }
  config_ = config;
  initialised_ = true;
  return Status::kOk;
}

void FrameDecoder::control_sequence_totals(std::uint64_t& received,
                                           std::uint64_t& lost) const noexcept {
  received = 0U;
  lost = 0U;
  const auto add = [&](const protocol::E2eReceiver& r) {
    received += r.counters().ok.value();
    lost += r.counters().lost_frames.value();
  };
  for (std::size_t k = 0U; k < config_.thruster_count; ++k) {
    add(thruster_rx_[k]);
  }
  add(operator_rx_);
  if (config_.peer_state_id != 0U) {
    add(peer_rx_);
  }
}

void FrameDecoder::poll(TimeNs now_ns) noexcept {
  for (std::size_t k = 0U; k < config_.thruster_count; ++k) {
    thruster_rx_[k].poll(now_ns);
  }
  operator_rx_.poll(now_ns);
  ack_rx_.poll(now_ns);
  if (config_.peer_state_id != 0U) {
    peer_rx_.poll(now_ns);
    peer_sensor_rx_.poll(now_ns);
    peer_datum_rx_.poll(now_ns);
  }
  fast_packets_.poll(now_ns);
}

void FrameDecoder::on_receive_gap(protocol::Bus bus) noexcept {
  counters_.receive_gaps.increment();
  if (bus == protocol::Bus::kSensor) {
    for (auto& message : sid_) {
      for (protocol::SidSequence& s : message) {
        s.reset();
      }
    }
    peer_sensor_rx_.resync();
    return;
  }
  for (protocol::E2eReceiver& r : thruster_rx_) {
    r.resync();
  }
  operator_rx_.resync();
  ack_rx_.resync();
  peer_rx_.resync();
  peer_datum_rx_.resync();
}

Status FrameDecoder::decode_gnss_quality(const hal::CanRxFrame& rx, Inputs& in) noexcept {
  if (config_.sensors->devices.size() <= kGnssDevice) {
    counters_.not_for_us.increment();  // a registry without GNSS
    return Status::kInvalidArgument;
  }
  const auto src = static_cast<std::uint8_t>(rx.frame.id & 0xFFU);
  const int unit =
      address_book_.unit_of(kGnssDevice, config_.sensors->devices[kGnssDevice].units, src);
  if (unit < 0) {
    counters_.unknown_source.increment();
    return Status::kInvalidArgument;
  }
  protocol::FastPacket packet{};
  const Status st = fast_packets_.on_frame(protocol::kPgnGnssPositionData, src, rx, packet);
  if (st != Status::kOk) {
    return st == Status::kWouldBlock ? Status::kOk : st;  // a frame taken, or dropped (counted)
  }
  protocol::GnssPositionData d{};
  if (protocol::decode_gnss_position_data(packet, d) != Status::kOk) {
    counters_.gnss_quality_refused.increment();
    return Status::kInvalidArgument;
  }
  GnssQuality q{};
  q.method = static_cast<std::uint8_t>(d.method);
  q.hdop_valid = d.hdop_valid;
  q.hdop = d.hdop;
  q.satellites_valid = d.satellites_valid;
  q.satellites = d.satellites;
  q.integrity = d.integrity;
  q.time_valid = d.time_valid;
  q.seconds_of_day = d.seconds_of_day;
  in.gnss_quality[static_cast<std::size_t>(unit)].set(q, rx.timestamp_ns);
  counters_.gnss_quality.increment();
  return Status::kOk;
}

Status FrameDecoder::decode(const hal::CanRxFrame& rx, Bus bus, Inputs& inputs) noexcept {
  if (!initialised_) {
    return Status::kNotInitialised;
  }
  counters_.frames.increment();
  // Sensor frames: the registry's PGNs first (a registry may bring layouts the table lacks).
  std::size_t entry = kMaxSensorMessages;
  const MessageSpec* m = nullptr;
  if (rx.frame.extended) {
    const std::uint32_t pgn = protocol::parse_nmea2000_id(rx.frame.id).pgn;
    if (pgn == protocol::kPgnGnssPositionData) {
      if (bus != Bus::kSensor) {
        counters_.wrong_bus.increment();
        return Status::kInvalidArgument;
      }
      return decode_gnss_quality(rx, inputs);
    }
    if (pgn == protocol::kPgnIsoAddressClaim && bus == Bus::kSensor) {
      protocol::AddressClaim claim{};
      if (protocol::decode_address_claim(rx.frame, claim) != Status::kOk) {
        counters_.wrong_length.increment();
        return Status::kInvalidArgument;
      }
      address_book_.on_claim(claim);
      return Status::kOk;
    }
    for (std::size_t i = 0U; i < config_.sensors->messages.size(); ++i) {
      if (config_.sensors->messages[i].pgn == pgn) {
        entry = i;
        m = sensor_layouts_[i];
        break;
      }
    }
  }
  if (m == nullptr) {
    m = protocol::match_frame(rx.frame.id, rx.frame.extended);
  }
  if (m == nullptr) {
    counters_.unknown_id.increment();
    return Status::kInvalidArgument;
  }
  if (m->bus != bus) {
    counters_.wrong_bus.increment();
    return Status::kInvalidArgument;
  }
  if (rx.frame.dlc != m->dlc) {
    counters_.wrong_length.increment();
    return Status::kInvalidArgument;
  }
  if (bus == Bus::kControl) {
    return decode_control(*m, rx, inputs);
  }
  if (entry == kMaxSensorMessages) {
    counters_.not_for_us.increment();  // in the DBC, but no sensor of this registry
    return Status::kInvalidArgument;
  }
  return decode_sensor(entry, rx, inputs);
}

Status FrameDecoder::decode_sensor(std::size_t entry, const hal::CanRxFrame& rx,
                                   Inputs& in) noexcept {
  const SensorMessage& message = config_.sensors->messages[entry];
  const SensorDevice& device = config_.sensors->devices[message.device];
  const auto src = static_cast<std::uint8_t>(rx.frame.id & 0xFFU);
  const int unit = address_book_.unit_of(message.device, device.units, src);
  if (unit < 0) {
    counters_.unknown_source.increment();
    return Status::kInvalidArgument;
  }
  if (const protocol::SignalSpec* sid = sid_signals_[entry]; sid != nullptr) {
    // Counted whether or not the fields decode: the frame came.
    const protocol::SidSequence::Step st = sid_[entry][static_cast<std::size_t>(unit)].on_frame(
        static_cast<std::uint32_t>(protocol::extract_raw(*sid, rx.frame.data)));
    if (st.counted) {
      counters_.sid_received.increment();
    }
    counters_.sid_lost.add(st.lost);
    if (st.reordered) {
      counters_.sid_reordered.increment();
    }
    if (st.resync) {
      counters_.sid_resyncs.increment();
    }
  }
  FieldReader fields{*sensor_layouts_[entry], rx.frame.data, counters_};
  if (!message.decode(fields, static_cast<std::size_t>(unit), rx.timestamp_ns, in)) {
    return Status::kInvalidArgument;
  }
  return Status::kOk;
}

Status FrameDecoder::accept_e2e(protocol::E2eReceiver& receiver,
                                const hal::CanRxFrame& rx) noexcept {
  const protocol::E2eState st = receiver.on_frame(rx.frame.data, rx.frame.dlc, rx.timestamp_ns);
  if (st != protocol::E2eState::kOk) {
    counters_.e2e_rejected.increment();
    return Status::kInvalidArgument;
  }
  if (!receiver.valid()) {
    counters_.e2e_not_yet_valid.increment();
    return Status::kInvalidArgument;
  }
  return Status::kOk;
}

Status FrameDecoder::decode_control(const MessageSpec& m, const hal::CanRxFrame& rx,
                                    Inputs& in) noexcept {
  const std::uint32_t id = rx.frame.id;
  const Payload& p = rx.frame.data;
  const TimeNs t = rx.timestamp_ns;
  FieldReader f{m, p, counters_};
  if (id >= protocol::kIdThrusterFeedbackBase &&
      id < protocol::kIdThrusterFeedbackBase + dp::kMaxThrusters) {
    const std::size_t k = id - protocol::kIdThrusterFeedbackBase;
    if (k >= config_.thruster_count) {
      counters_.unexpected_thruster.increment();
      return Status::kInvalidArgument;
    }
    if (accept_e2e(thruster_rx_[k], rx) != Status::kOk) {
      return Status::kInvalidArgument;
    }
    ThrusterFeedback fb{};
    double ready = 0.0;
    double fault = 0.0;
    if (!f.read("Ready", ready) || !f.read("Fault", fault) ||
        !f.read("ThrustRatio", fb.thrust_ratio) || !f.read("Azimuth", fb.azimuth_rad) ||
        !f.read("Speed", fb.speed_rpm)) {
      return Status::kInvalidArgument;
    }
    fb.ready = ready > 0.5;
    fb.fault = fault > 0.5;
    in.thruster[k].set(fb, t);
    return Status::kOk;
  }
  if (id == protocol::kIdOperatorCommand) {
    if (accept_e2e(operator_rx_, rx) != Status::kOk) {
      return Status::kInvalidArgument;
    }
    OperatorCommand cmd{};
    double mode = 0.0;
    if (!f.read("ModeRequest", mode) || !f.read("SetpointNorth", cmd.north_m) ||
        !f.read("SetpointEast", cmd.east_m) || !f.read("SetpointHeading", cmd.heading_rad)) {
      return Status::kInvalidArgument;
    }
    if (mode > static_cast<double>(ModeRequest::kResetThrusters) + 0.5) {
      counters_.out_of_range.increment();  // an undefined mode request is refused whole
      return Status::kInvalidArgument;
    }
    cmd.mode = static_cast<ModeRequest>(static_cast<std::uint8_t>(mode));
    if (in.operator_command.fresh) {
      counters_.operator_commands_superseded.increment();
    }
    in.operator_command.set(cmd, t);
    return Status::kOk;
  }
  if (id == protocol::kIdAlertAcknowledge) {
    if (accept_e2e(ack_rx_, rx) != Status::kOk) {
      return Status::kInvalidArgument;
    }
    double scope = 0.0;
    double alert = 0.0;
    double unit = 0.0;
    if (!f.read("Scope", scope) || !f.read("AlertId", alert) || !f.read("Unit", unit)) {
      return Status::kInvalidArgument;
    }
    if (in.alert_ack_count >= in.alert_acks.size()) {
      counters_.alert_acks_dropped.increment();
      return Status::kInvalidArgument;
    }
    AlertAcknowledgement& a = in.alert_acks[in.alert_ack_count++];
    a.all = scope > 0.5;
    a.alarm_bit = static_cast<std::uint8_t>(alert);  // 0..255 by the signal's range
    a.unit = static_cast<std::uint8_t>(unit);
    return Status::kOk;
  }
  if (id >= protocol::kIdHeartbeatBase && id < protocol::kIdHeartbeatBase + 128U) {
    in.heartbeat[id - protocol::kIdHeartbeatBase].set(p[0], t);
    return Status::kOk;
  }
  if (config_.peer_state_id != 0U && id == config_.peer_state_id) {
    const Status st = decode_peer_state(f, rx, peer_rx_, in.peer);
    if (st == Status::kOk) {
      counters_.peer_states.increment();
    }
    return st;
  }
  if (config_.peer_state_id != 0U && id == protocol::kIdDpDatum) {
    if (accept_e2e(peer_datum_rx_, rx) != Status::kOk) {
      return Status::kInvalidArgument;
    }
    DatumSample d{};
    if (!f.read("Latitude", d.latitude_deg) || !f.read("Longitude", d.longitude_deg)) {
      return Status::kInvalidArgument;
    }
    in.peer_datum.set(d, t);
    return Status::kOk;
  }
  // Thruster commands and DP status are what this node sends; on a shared bus they come back.
  counters_.not_for_us.increment();
  return Status::kInvalidArgument;
}

Status FrameDecoder::decode_peer_state(FieldReader& f, const hal::CanRxFrame& rx,
                                       protocol::E2eReceiver& receiver,
                                       Slot<PeerState>& out) noexcept {
  if (accept_e2e(receiver, rx) != Status::kOk) {
    return Status::kInvalidArgument;
  }
  PeerState ps{};
  double role = 0.0;
  double health = 0.0;
  double engaged = 0.0;
  if (!f.read("Role", role) || !f.read("Health", health) || !f.read("Engaged", engaged) ||
      !f.read("SetpointNorth", ps.setpoint_north_m) ||
      !f.read("SetpointEast", ps.setpoint_east_m) ||
      !f.read("SetpointHeading", ps.setpoint_heading_rad)) {
    return Status::kInvalidArgument;
  }
  ps.role = static_cast<RedundancyRole>(static_cast<std::uint8_t>(role));  // 0..2 by its range
  ps.health = static_cast<RedundancyHealth>(static_cast<std::uint8_t>(health));  // 0..2
  ps.engaged = engaged > 0.5;
  out.set(ps, rx.timestamp_ns);
  return Status::kOk;
}

Status FrameDecoder::decode_peer_state_via_sensor(const hal::CanRxFrame& rx, Inputs& in) noexcept {
  if (!initialised_) {
    return Status::kNotInitialised;
  }
  counters_.frames.increment();
  const MessageSpec* m = protocol::match_frame(rx.frame.id, rx.frame.extended);
  if (config_.peer_state_id == 0U || rx.frame.extended || rx.frame.id != config_.peer_state_id ||
      m == nullptr) {
    counters_.not_for_us.increment();
    return Status::kInvalidArgument;
  }
  if (rx.frame.dlc != m->dlc) {
    counters_.wrong_length.increment();
    return Status::kInvalidArgument;
  }
  FieldReader f{*m, rx.frame.data, counters_};
  const Status st = decode_peer_state(f, rx, peer_sensor_rx_, in.peer_via_sensor);
  if (st == Status::kOk) {
    counters_.peer_states_via_sensor.increment();
  }
  return st;
}

}  // namespace dp::app
