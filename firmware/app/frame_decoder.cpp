#include "firmware/app/frame_decoder.hpp"

#include <cmath>
#include <numbers>

#include "firmware/math/angles.hpp"
#include "firmware/protocol/signal_codec.hpp"

namespace dp::app {

namespace {

using protocol::Bus;
using protocol::DecodedSignal;
using protocol::MessageSpec;
using protocol::Payload;
using protocol::SignalState;

// Reads a named signal. Not-available and error codes are counted and make the read fail.
bool read(const MessageSpec& m, const char* name, const Payload& p, DecoderCounters& c,
          double& out) noexcept {
  const protocol::SignalSpec* s = m.signal(name);
  if (s == nullptr) {
    return false;  // table and code disagree: caught by the unit tests, never expected here
  }
  const DecodedSignal d = protocol::decode(*s, p);
  if (d.state == SignalState::kNotAvailable) {
    c.not_available.increment();
    return false;
  }
  if (d.state == SignalState::kError) {
    c.field_error.increment();
    return false;
  }
  // Half a raw step of tolerance: the extreme raw values decode to the DBC limits only up to
  // rounding (32767 * 0.1 = 3276.7000000000003 > 3276.7).
  const double tol = 0.5 * std::fabs(s->factor);
  if (!std::isfinite(d.value) || d.value < s->minimum - tol || d.value > s->maximum + tol) {
    c.out_of_range.increment();
    return false;
  }
  out = d.value;
  return true;
}

// Optional field: absent (not available) is fine, error is counted.
double read_optional(const MessageSpec& m, const char* name, const Payload& p,
                     double fallback) noexcept {
  const protocol::SignalSpec* s = m.signal(name);
  if (s == nullptr) {
    return fallback;
  }
  const DecodedSignal d = protocol::decode(*s, p);
  return d.state == SignalState::kValid ? d.value : fallback;
}

template <std::size_t N>
int slot_of(const std::array<std::uint8_t, N>& sources, std::uint8_t src) noexcept {
  for (std::size_t i = 0U; i < N; ++i) {
    if (sources[i] != kNoSource && sources[i] == src) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

template <typename T>
void store(Slot<T>& slot, const T& value, TimeNs t) noexcept {
  slot.value = value;
  slot.received_ns = t;
  slot.fresh = true;
}

template <std::size_t N>
bool has_duplicates(const std::array<std::uint8_t, N>& ids) noexcept {
  for (std::size_t i = 0U; i < N; ++i) {
    for (std::size_t j = i + 1U; j < N; ++j) {
      if (ids[i] != kNoSource && ids[i] == ids[j]) {
        return true;
      }
    }
  }
  return false;
}

}  // namespace

Status FrameDecoder::init(const DecoderConfig& config) noexcept {
  initialised_ = false;
  if (config.thruster_count > dp::kMaxThrusters) {
    return Status::kInvalidArgument;
  }
  // A source address may serve one role only (a GNSS that also sends heading is configured
  // once as GNSS and once as gyro: those are different PGNs, so that is allowed).
  if (has_duplicates(config.gnss_sources) || has_duplicates(config.gyro_sources)) {
    return Status::kInvalidArgument;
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
  config_ = config;
  initialised_ = true;
  return Status::kOk;
}

void FrameDecoder::poll(TimeNs now_ns) noexcept {
  for (std::size_t k = 0U; k < config_.thruster_count; ++k) {
    thruster_rx_[k].poll(now_ns);
  }
  operator_rx_.poll(now_ns);
}

Status FrameDecoder::decode(const hal::CanRxFrame& rx, Bus bus, Inputs& inputs) noexcept {
  if (!initialised_) {
    return Status::kNotInitialised;
  }
  counters_.frames.increment();
  const MessageSpec* m = protocol::match_frame(rx.frame.id, rx.frame.extended);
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
  return bus == Bus::kSensor ? decode_sensor(*m, rx, inputs) : decode_control(*m, rx, inputs);
}

Status FrameDecoder::decode_sensor(const MessageSpec& m, const hal::CanRxFrame& rx,
                                   Inputs& in) noexcept {
  const Payload& p = rx.frame.data;
  const std::uint32_t pgn = protocol::parse_nmea2000_id(rx.frame.id).pgn;
  const auto src = static_cast<std::uint8_t>(rx.frame.id & 0xFFU);
  const TimeNs t = rx.timestamp_ns;
  auto unknown = [this]() noexcept {
    counters_.unknown_source.increment();
    return Status::kInvalidArgument;
  };
  auto reject = []() noexcept { return Status::kInvalidArgument; };

  if (pgn == protocol::kPgnPositionRapid) {
    const int slot = slot_of(config_.gnss_sources, src);
    if (slot < 0) {
      return unknown();
    }
    PositionSample fix{};
    if (!read(m, "Latitude", p, counters_, fix.latitude_deg) ||
        !read(m, "Longitude", p, counters_, fix.longitude_deg)) {
      return reject();
    }
    store(in.position[static_cast<std::size_t>(slot)], fix, t);
    return Status::kOk;
  }
  if (pgn == protocol::kPgnVesselHeading) {
    const int slot = slot_of(config_.gyro_sources, src);
    if (slot < 0) {
      return unknown();
    }
    HeadingSample h{};
    double ref = 0.0;
    if (!read(m, "Heading", p, counters_, h.heading_rad) ||
        !read(m, "Reference", p, counters_, ref) || h.heading_rad >= dp::kTwoPi) {
      return reject();
    }
    h.magnetic = ref > 0.5;
    store(in.heading[static_cast<std::size_t>(slot)], h, t);
    return Status::kOk;
  }
  if (pgn == protocol::kPgnRateOfTurn) {
    const int slot = slot_of(config_.gyro_sources, src);
    if (slot < 0) {
      return unknown();
    }
    RateOfTurnSample r{};
    if (!read(m, "Rate", p, counters_, r.rate_rad_s)) {
      return reject();
    }
    store(in.rate_of_turn[static_cast<std::size_t>(slot)], r, t);
    return Status::kOk;
  }
  if (pgn == protocol::kPgnAttitude) {
    if (src != config_.mru_source || src == kNoSource) {
      return unknown();
    }
    AttitudeSample a{};
    if (!read(m, "Roll", p, counters_, a.roll_rad) ||
        !read(m, "Pitch", p, counters_, a.pitch_rad)) {
      return reject();
    }
    a.yaw_rad = read_optional(m, "Yaw", p, 0.0);  // the firmware takes heading from the gyros
    store(in.attitude, a, t);
    return Status::kOk;
  }
  if (pgn == protocol::kPgnWindData) {
    if (src != config_.wind_source || src == kNoSource) {
      return unknown();
    }
    WindSample w{};
    double ref = 0.0;
    if (!read(m, "WindSpeed", p, counters_, w.speed_m_s) ||
        !read(m, "WindAngle", p, counters_, w.angle_rad) ||
        !read(m, "Reference", p, counters_, ref)) {
      return reject();
    }
    w.reference = static_cast<WindReference>(static_cast<std::uint8_t>(ref));
    store(in.wind, w, t);
    return Status::kOk;
  }
  counters_.not_for_us.increment();
  return Status::kInvalidArgument;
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
    if (!read(m, "Ready", p, counters_, ready) || !read(m, "Fault", p, counters_, fault) ||
        !read(m, "ThrustRatio", p, counters_, fb.thrust_ratio) ||
        !read(m, "Azimuth", p, counters_, fb.azimuth_rad) ||
        !read(m, "Speed", p, counters_, fb.speed_rpm)) {
      return Status::kInvalidArgument;
    }
    fb.ready = ready > 0.5;
    fb.fault = fault > 0.5;
    store(in.thruster[k], fb, t);
    return Status::kOk;
  }
  if (id == protocol::kIdOperatorCommand) {
    if (accept_e2e(operator_rx_, rx) != Status::kOk) {
      return Status::kInvalidArgument;
    }
    OperatorCommand cmd{};
    double mode = 0.0;
    if (!read(m, "ModeRequest", p, counters_, mode) ||
        !read(m, "SetpointNorth", p, counters_, cmd.north_m) ||
        !read(m, "SetpointEast", p, counters_, cmd.east_m) ||
        !read(m, "SetpointHeading", p, counters_, cmd.heading_rad)) {
      return Status::kInvalidArgument;
    }
    if (mode > 2.5) {
      counters_.out_of_range.increment();  // an undefined mode request is refused whole
      return Status::kInvalidArgument;
    }
    cmd.mode = static_cast<ModeRequest>(static_cast<std::uint8_t>(mode));
    store(in.operator_command, cmd, t);
    return Status::kOk;
  }
  if (id >= protocol::kIdHeartbeatBase && id < protocol::kIdHeartbeatBase + 128U) {
    store(in.heartbeat[id - protocol::kIdHeartbeatBase], p[0], t);
    return Status::kOk;
  }
  // Thruster commands and DP status are what this node sends; on a shared bus they come back.
  counters_.not_for_us.increment();
  return Status::kInvalidArgument;
}

}  // namespace dp::app
