#include "sim_host/can_node/plant_node.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "firmware/app/dp_node.hpp"
#include "firmware/protocol/fast_packet.hpp"
#include "firmware/protocol/gnss_position_data.hpp"
#include "firmware/protocol/signal_codec.hpp"
#include "firmware/vessel/default_vessel.hpp"
#include "sim_host/plant/core/types.hpp"
#include "sim_host/plant/sensors/flat_earth.hpp"

namespace dp::sim {

namespace {

using protocol::Bus;
using protocol::MessageSpec;
using protocol::Payload;

constexpr std::uint8_t kNodeOperational = 5U;
constexpr std::uint8_t kNodeStopped = 4U;

// Row of a per-sensor-kind table (sid_): the sensor kinds come first in faults::UnitKind.
constexpr std::size_t kind_index(faults::UnitKind k) {
  return static_cast<std::size_t>(k);
}
static_assert(kind_index(faults::UnitKind::kWind) == 4U, "sid_ has one row per sensor kind");

const MessageSpec& require_message(std::uint32_t pgn) {
  const MessageSpec* m = protocol::match_frame(protocol::make_nmea2000_id(2U, pgn, 0U), true);
  if (m == nullptr) {
    throw std::logic_error("message table has no PGN " + std::to_string(pgn));
  }
  return *m;
}

const protocol::SignalSpec& require_signal(const MessageSpec& m, const char* name) {
  const protocol::SignalSpec* s = m.signal(name);
  if (s == nullptr) {
    throw std::logic_error(std::string("message ") + m.name + " has no signal " + name);
  }
  return *s;
}

template <std::size_t N>
std::string duplicate_in(const std::array<std::uint8_t, N>& ids, const char* field) {
  for (std::size_t i = 0; i < N; ++i) {
    for (std::size_t j = i + 1; j < N; ++j) {
      if (ids[i] != app::kNoSource && ids[i] == ids[j]) {
        return std::string(field) + ": source address " + std::to_string(ids[i]) + " used twice";
      }
    }
  }
  return {};
}

double seconds(TimeNs ns) {
  return static_cast<double>(ns) * 1e-9;
}

}  // namespace

PlantNodeConfig plant_node_config_for(const app::DecoderConfig& decoder) {
  PlantNodeConfig cfg{};
  static_assert(app::kMaxPositionRefs == kMaxSensorsPerKind);
  static_assert(app::kMaxHeadingSensors == kMaxSensorsPerKind);
  cfg.gnss_sources = decoder.sources[app::kGnssDevice];
  cfg.gyro_sources = decoder.sources[app::kGyroDevice];
  cfg.mru_sources = decoder.sources[app::kMruDevice];
  cfg.wind_source = decoder.sources[app::kWindDevice][0];
  for (std::size_t d = 0U; d < cfg.names.size(); ++d) {
    cfg.names[d] = decoder.names[d];
  }
  // The drives check dpfw's command stream as dpfw checks their feedback (one E2E setting for
  // the bus, firmware/config/dpfw_defaults.json).
  cfg.e2e_max_delta = decoder.e2e_max_delta;
  cfg.e2e_sync_frames = decoder.e2e_sync_frames;
  cfg.rate_of_turn_source = app::kNoSource;
  for (const std::uint8_t g : decoder.sources[app::kGyroDevice]) {
    if (g != app::kNoSource) {
      cfg.rate_of_turn_source = g;
      break;
    }
  }
  return cfg;
}

const app::DecoderConfig& paper_decoder_config() {
  static const app::DecoderConfig decoder = [] {
    app::DpNodeConfig c{};
    if (vessel::default_vessel_node_config(c) != Status::kOk) {
      throw std::runtime_error("app::default vessel package failed");
    }
    return c.decoder;
  }();
  return decoder;
}

std::array<std::uint8_t, kMaxSensorsPerKind> default_gnss_sources() {
  return paper_decoder_config().sources[app::kGnssDevice];
}
std::array<std::uint8_t, kMaxSensorsPerKind> default_gyro_sources() {
  return paper_decoder_config().sources[app::kGyroDevice];
}
std::array<std::uint8_t, kMaxSensorsPerKind> default_mru_sources() {
  return paper_decoder_config().sources[app::kMruDevice];
}
std::uint8_t default_rate_of_turn_source() {
  for (const std::uint8_t g : paper_decoder_config().sources[app::kGyroDevice]) {
    if (g != app::kNoSource) {
      return g;
    }
  }
  return app::kNoSource;
}
std::uint8_t default_wind_source() {
  return paper_decoder_config().sources[app::kWindDevice][0];
}
std::array<protocol::IsoName, kMaxSensorsPerKind> default_sensor_names(std::size_t device) {
  return paper_decoder_config().names.at(device);
}

std::string validate(const PlantNodeConfig& cfg) {
  if (auto e = duplicate_in(cfg.gnss_sources, "gnss_sources"); !e.empty()) {
    return e;
  }
  if (auto e = duplicate_in(cfg.gyro_sources, "gyro_sources"); !e.empty()) {
    return e;
  }
  if (auto e = duplicate_in(cfg.mru_sources, "mru_sources"); !e.empty()) {
    return e;
  }
  if (cfg.feedback_period_ns <= 0) {
    return "feedback_period_ns: must be > 0";
  }
  if (cfg.heartbeat_period_ns <= 0) {
    return "heartbeat_period_ns: must be > 0";
  }
  if (cfg.tx_deadline_ns <= 0) {
    return "tx_deadline_ns: must be > 0";
  }
  if (!(cfg.command_timeout_s > 0.0) || !std::isfinite(cfg.command_timeout_s)) {
    return "command_timeout_s: must be a finite number > 0";
  }
  if (!(cfg.ramp_down_ratio_per_s > 0.0) || !std::isfinite(cfg.ramp_down_ratio_per_s)) {
    return "ramp_down_ratio_per_s: must be a finite number > 0";
  }
  if (cfg.e2e_max_delta < 1U || cfg.e2e_max_delta > 14U) {
    return "e2e_max_delta: must be 1..14";
  }
  if (cfg.e2e_sync_frames < 1U) {
    return "e2e_sync_frames: must be >= 1";
  }
  if (cfg.verifier.window_ms <= 0 || cfg.verifier.pair_timeout_ns <= 0) {
    return "verifier: window and pair timeout must be > 0";
  }
  if (!security::key_provisioned(cfg.dpfw_key)) {
    return "dpfw_key: no key (the drives verify dpfw's thruster commands; issue 16)";
  }
  return {};
}

PlantNode::PlantNode(plant::Plant& plant, const PlantNodeConfig& cfg, hal::CanBus& sensor_bus,
                     hal::CanBus& control_bus)
    : plant_{plant}, cfg_{cfg}, sensor_bus_{sensor_bus}, control_bus_{control_bus} {
  if (const std::string e = validate(cfg); !e.empty()) {
    throw std::invalid_argument("PlantNodeConfig: " + e);
  }
  if (plant.thruster_count() > dp::kMaxThrusters) {
    throw std::invalid_argument("plant has " + std::to_string(plant.thruster_count()) +
                                " thrusters; the control bus addresses at most 8");
  }
  address_[app::kGnssDevice] = cfg.gnss_sources;
  address_[app::kGyroDevice] = cfg.gyro_sources;
  address_[app::kMruDevice] = cfg.mru_sources;
  address_[app::kWindDevice] = {cfg.wind_source, app::kNoSource, app::kNoSource};
  for (auto& t : taken_) {
    t.fill(app::kNoSource);
  }
  position_ = &require_message(protocol::kPgnPositionRapid);
  heading_ = &require_message(protocol::kPgnVesselHeading);
  rate_ = &require_message(protocol::kPgnRateOfTurn);
  attitude_ = &require_message(protocol::kPgnAttitude);
  wind_ = &require_message(protocol::kPgnWindData);

  std::array<std::uint32_t, dp::kMaxThrusters> ids{};
  for (std::size_t k = 0; k < ids.size(); ++k) {
    ids[k] = protocol::kIdThrusterCommandBase + static_cast<std::uint32_t>(k);
  }
  if (auth_.init(cfg.dpfw_key, ids, cfg.verifier) != Status::kOk) {
    throw std::invalid_argument("PlantNodeConfig: the command verifier refused the key or window");
  }
  drives_.resize(plant.thruster_count());
  for (std::size_t k = 0; k < drives_.size(); ++k) {
    Drive& d = drives_[k];
    protocol::E2eReceiverConfig rc{};
    rc.data_id = static_cast<std::uint16_t>(protocol::kIdThrusterCommandBase + k);
    rc.expected_dlc = 8U;
    rc.max_delta = cfg.e2e_max_delta;
    rc.sync_frames = cfg.e2e_sync_frames;
    rc.timeout_ns = static_cast<TimeNs>(std::llround(cfg.command_timeout_s * 1e9));
    if (d.rx.init(rc) != Status::kOk) {
      throw std::invalid_argument("PlantNodeConfig: E2E receiver refused the configuration");
    }
    d.feedback_tx =
        protocol::E2eSender{static_cast<std::uint16_t>(protocol::kIdThrusterFeedbackBase + k)};
    const plant::ThrusterSpec& spec = plant.thruster(k).spec();
    if (!(spec.max_forward_thrust_N > 0.0)) {
      throw std::invalid_argument("thruster " + spec.id + ": rated thrust must be > 0");
    }
    d.rated_N = spec.max_forward_thrust_N;
    d.state.azimuth_rad = plant.thruster(k).azimuth_rad();
    d.state.commanded_azimuth_rad = d.state.azimuth_rad;
  }
  received_.reserve(64);
  published_.reserve(64);
}

void PlantNode::set_faults(const faults::FaultTimeline& timeline) {
  faults_ = faults::FaultInjector(timeline, plant_);
}

void PlantNode::advance_to(TimeNs now_ns) {
  received_.clear();
  published_.clear();
  if (!started_) {
    started_ = true;
    origin_ns_ = now_ns;
    last_ns_ = now_ns;
    next_feedback_ns_ = now_ns;
    next_heartbeat_ns_ = now_ns;
  }
  if (now_ns < last_ns_) {
    now_ns = last_ns_;  // time never goes backwards for the plant
  }
  receive_all(now_ns);
  faults_.apply_thrusters(seconds(now_ns - origin_ns_), plant_);
  if (cfg_.command_timing == CommandTiming::kApplyThenStep) {
    update_drives(now_ns);
    step_plant(now_ns);
  } else {
    step_plant(now_ns);
    update_drives(now_ns);
  }
  samples_ = plant_.sensor_samples();  // assignment keeps the vectors' capacity
  faults_.apply_sensors(samples_);
  claim_addresses(now_ns);
  release_delayed(now_ns);
  publish_sensors(now_ns);
  publish_drives(now_ns);
  last_ns_ = now_ns;
  (void)sensor_bus_.flush(now_ns);
  (void)control_bus_.flush(now_ns);
  if (far_bus_ != nullptr) {
    (void)far_bus_->flush(now_ns);
  }
}

void PlantNode::receive_all(TimeNs now_ns) {
  hal::CanRxFrame rx{};
  while (sensor_bus_.receive(rx) == Status::kOk) {
    if (observer_) {
      observer_(Bus::kSensor, rx.frame, rx.timestamp_ns, false);
    }
    // An ISO request for the address claim (to all, or to one of the sensors): every named
    // device answers (the sensors are one node here; a device asked alone answers the same).
    protocol::IsoRequest q{};
    if (protocol::decode_iso_request(rx.frame, q) == Status::kOk &&
        q.pgn == protocol::kPgnIsoAddressClaim) {
      counters_.claim_requests.increment();
      claims_due_ = true;
      continue;
    }
    counters_.sensor_rx_ignored.increment();
  }
  // Thruster commands act only with their verified authenticator (issue 16).
  const TimeNs fresh_ns = security::freshness_time(cfg_.freshness_clock, now_ns);
  receive_control(control_bus_, false, fresh_ns);
  if (far_bus_ != nullptr) {
    receive_control(*far_bus_, true, fresh_ns);
  }
  auth_.poll(now_ns);
}

void PlantNode::receive_control(hal::CanBus& bus, bool far, TimeNs fresh_ns) {
  hal::CanRxFrame rx{};
  while (bus.receive(rx) == Status::kOk) {
    counters_.control_rx_frames.increment();
    if (far) {
      counters_.far_rx_frames.increment();
    }
    if (observer_ && !far) {
      observer_(Bus::kControl, rx.frame, rx.timestamp_ns, false);
    }
    if (rx.after_overflow) {  // the drives' receive queue overflowed: a gap of unknown length
      for (Drive& d : drives_) {
        d.rx.resync();
      }
    }
    // A drive's command stream (the command and its authenticator) from its own segment only.
    const std::uint32_t id = rx.frame.id & ~protocol::kIdAuthOffset;
    if (!rx.frame.extended && id >= protocol::kIdThrusterCommandBase &&
        id < protocol::kIdThrusterCommandBase + dp::kMaxThrusters) {
      const std::uint32_t k = id - protocol::kIdThrusterCommandBase;
      if (((far_mask_ >> k) & 1U) != (far ? 1U : 0U)) {
        counters_.other_segment_commands.increment();
        continue;
      }
    } else if (far) {
      continue;  // the rest comes on the near segment too (or concerns no drive): counted above
    }
    if (auth_.admit(rx, fresh_ns)) {
      handle_control_frame(rx);  // held or rejected ones are counted by the verifier
    }
  }
}

bool PlantNode::send_control(std::size_t k, const hal::CanFrame& frame, TimeNs now_ns) {
  const bool far = far_bus_ != nullptr && ((far_mask_ >> k) & 1U) != 0U;
  return send_on(far ? *far_bus_ : control_bus_, Bus::kControl, frame, now_ns);
}

void PlantNode::handle_control_frame(const hal::CanRxFrame& rx) {
  const MessageSpec* m = protocol::match_frame(rx.frame.id, rx.frame.extended);
  if (m == nullptr || m->bus != Bus::kControl) {
    counters_.unknown_id.increment();
    return;
  }
  const std::uint32_t id = rx.frame.id;
  if (id < protocol::kIdThrusterCommandBase ||
      id >= protocol::kIdThrusterCommandBase + dp::kMaxThrusters) {
    counters_.not_for_us.increment();
    return;
  }
  const std::size_t k = id - protocol::kIdThrusterCommandBase;
  if (k >= drives_.size()) {
    counters_.unexpected_thruster.increment();
    return;
  }
  if (rx.frame.dlc != m->dlc) {
    counters_.wrong_length.increment();
    return;
  }
  Drive& d = drives_[k];
  ReceivedCommand rc{};
  rc.time_ns = rx.timestamp_ns;
  rc.thruster = k;
  const Payload& p = rx.frame.data;
  const protocol::DecodedSignal en = protocol::decode(require_signal(*m, "Enable"), p);
  const protocol::DecodedSignal ratio = protocol::decode(require_signal(*m, "DemandRatio"), p);
  const protocol::DecodedSignal az = protocol::decode(require_signal(*m, "Azimuth"), p);
  rc.enable = en.value > 0.5;
  rc.demand_ratio = ratio.value;
  rc.azimuth_rad = az.value;
  rc.e2e = d.rx.on_frame(p, rx.frame.dlc, rx.timestamp_ns);
  if (rc.e2e != protocol::E2eState::kOk) {
    counters_.e2e_rejected.increment();
  } else if (!d.rx.valid()) {
    counters_.e2e_not_yet_valid.increment();
  } else if (ratio.value < -1.0 || ratio.value > 1.0 || az.value < 0.0 ||
             az.value > require_signal(*m, "Azimuth").maximum || !std::isfinite(ratio.value) ||
             !std::isfinite(az.value)) {
    counters_.decode_errors.increment();
  } else {
    rc.accepted = true;
    counters_.commands_accepted.increment();
    d.state.command_ever = true;
    d.state.enable = rc.enable;
    d.state.commanded_ratio = rc.demand_ratio;
    d.state.commanded_azimuth_rad = rc.azimuth_rad;
    d.state.last_command_ns = rx.timestamp_ns;
  }
  received_.push_back(rc);
}

void PlantNode::update_drives(TimeNs now_ns) {
  const double dt = seconds(now_ns - last_ns_);
  const auto timeout_ns = static_cast<TimeNs>(std::llround(cfg_.command_timeout_s * 1e9));
  for (std::size_t k = 0; k < drives_.size(); ++k) {
    Drive& d = drives_[k];
    d.rx.poll(now_ns);
    DriveState& s = d.state;
    const bool fresh = s.command_ever && d.rx.valid() && now_ns - s.last_command_ns <= timeout_ns;
    if (s.command_fresh && !fresh) {
      counters_.command_timeouts.increment();
    }
    s.command_fresh = fresh;
    if (fresh && s.enable) {
      s.demand_ratio = s.commanded_ratio;
      s.azimuth_rad = s.commanded_azimuth_rad;
    } else {
      // Timed out, invalid source or disabled: ramp the demand to zero, hold the azimuth.
      const double step = cfg_.ramp_down_ratio_per_s * dt;
      s.demand_ratio = s.demand_ratio > 0.0 ? std::max(0.0, s.demand_ratio - step)
                                            : std::min(0.0, s.demand_ratio + step);
    }
    s.demand_N = s.demand_ratio * d.rated_N;
    // A fresh command with Enable = 0 is the controller's stop request (see ThrusterDemand).
    plant_.set_thruster_demand(
        k, plant::ThrusterDemand{s.demand_N, s.azimuth_rad, fresh && !s.enable});
  }
}

void PlantNode::step_plant(TimeNs now_ns) {
  if (!plant_error_.empty()) {
    return;
  }
  const double target_s = seconds(now_ns - origin_ns_);
  const double dt = target_s - plant_.time_s();
  if (dt <= 1e-9) {
    return;
  }
  const plant::StepResult r = plant_.step(dt);
  if (!r.ok) {
    plant_error_ = r.error;
    counters_.plant_errors.increment();
  }
}

bool PlantNode::send(Bus bus, const hal::CanFrame& frame, TimeNs now_ns) {
  return send_on(bus == Bus::kSensor ? sensor_bus_ : control_bus_, bus, frame, now_ns);
}

bool PlantNode::send_on(hal::CanBus& b, Bus bus, const hal::CanFrame& frame, TimeNs now_ns) {
  Status st = b.send(frame, now_ns + cfg_.tx_deadline_ns);
  if (st == Status::kCapacityExceeded) {
    // A burst (the plant caught up after an overrun): hand what is queued to the bus, retry.
    (void)b.flush(now_ns);
    st = b.send(frame, now_ns + cfg_.tx_deadline_ns);
  }
  if (st != Status::kOk) {
    counters_.send_failures.increment();
    return false;
  }
  (bus == Bus::kSensor ? counters_.sensor_frames_sent : counters_.control_frames_sent).increment();
  if (observer_) {
    observer_(bus, frame, now_ns, true);
  }
  return true;
}

bool PlantNode::send_gnss(std::size_t i, const hal::CanFrame& f, TimeNs now_ns, double t_s) {
  const double delay_s = faults_.gnss_latency_s(i, t_s);
  if (delay_s <= 0.0 && gnss_delayed_[i].empty()) {
    return send(Bus::kSensor, f, now_ns);
  }
  // Order kept: once delayed, frames leave in the order they were made.
  const TimeNs due = now_ns + static_cast<TimeNs>(std::llround(delay_s * 1e9));
  const TimeNs after_last = gnss_delayed_[i].empty() ? due : gnss_delayed_[i].back().first;
  gnss_delayed_[i].emplace_back(std::max(due, after_last), f);
  counters_.gnss_frames_delayed.increment();
  return true;
}

void PlantNode::release_delayed(TimeNs now_ns) {
  for (auto& q : gnss_delayed_) {
    while (!q.empty() && q.front().first <= now_ns) {
      (void)send(Bus::kSensor, q.front().second, now_ns);  // a refused frame is counted there
      q.pop_front();
    }
  }
}

bool PlantNode::send_nmea(const MessageSpec& m, std::uint8_t source, const Payload& p,
                          TimeNs now_ns) {
  return send(Bus::kSensor, nmea_frame(m, source, p), now_ns);
}

hal::CanFrame PlantNode::nmea_frame(const MessageSpec& m, std::uint8_t source, const Payload& p) {
  hal::CanFrame f{};
  const protocol::Nmea2000Id table_id = protocol::parse_nmea2000_id(m.id);
  f.id = protocol::make_nmea2000_id(table_id.priority, table_id.pgn, source);
  f.extended = true;
  f.dlc = m.dlc;
  f.data = p;
  return f;
}

namespace {

// Starts an NMEA 2000 payload: all bits 1 (reserved bits and unset fields read "not
// available"), then the SID.
Payload nmea_payload(const MessageSpec& m, std::uint8_t& sid) {
  Payload p{};
  p.fill(0xFFU);
  if (const protocol::SignalSpec* s = m.signal("Sid"); s != nullptr) {
    (void)protocol::encode(*s, static_cast<double>(sid), p);
    sid = static_cast<std::uint8_t>((sid + 1U) % 253U);
  }
  return p;
}

// Encodes a data field; on refusal (non-finite, out of range) writes "not available".
bool put_field(const MessageSpec& m, const char* name, double value, bool available, Payload& p) {
  const protocol::SignalSpec& s = require_signal(m, name);
  if (available && protocol::encode(s, value, p) == Status::kOk) {
    return true;
  }
  (void)protocol::encode_not_available(s, p);
  return !available;  // a refused value counts as an encode failure, a dropout does not
}

}  // namespace

TimeNs PlantNode::sample_time_ns(double t_s) const {
  return origin_ns_ + static_cast<TimeNs>(std::llround(t_s * 1e9));
}

void PlantNode::note_encode(bool ok_all, bool available) {
  if (!ok_all) {
    counters_.encode_failures.increment();
  }
  if (!available) {
    counters_.na_frames.increment();
  }
}

namespace {

constexpr std::array<faults::UnitKind, 4> kDeviceKinds{
    faults::UnitKind::kGnss, faults::UnitKind::kGyro, faults::UnitKind::kMru,
    faults::UnitKind::kWind};
static_assert(app::kGnssDevice == 0U && app::kGyroDevice == 1U && app::kMruDevice == 2U &&
              app::kWindDevice == 3U);

// The interloper of an address_taken fault: a device no package binds, whose NAME is lower
// than every arbitrary-address-capable one (bit 63 clear), so it wins the arbitration. A GNSS
// receiver of another system (class 60, function 145; manufacturer 2046, experimental).
const protocol::IsoName kInterloperName =
    protocol::pack_iso_name(protocol::IsoNameFields{1U, 2046U, 0U, 0U, 145U, 60U, 0U, 4U, false});

}  // namespace

void PlantNode::send_claim(protocol::IsoName name, std::uint8_t address, TimeNs now_ns) {
  hal::CanFrame f{};
  if (protocol::encode_address_claim(name, address, f) == Status::kOk &&
      send(Bus::kSensor, f, now_ns)) {
    counters_.claims_sent.increment();
  }
}

void PlantNode::send_all_claims(TimeNs now_ns) {
  for (std::size_t d = 0U; d < address_.size(); ++d) {
    for (std::size_t u = 0U; u < kMaxSensorsPerKind; ++u) {
      if (taken_[d][u] != app::kNoSource) {
        send_claim(kInterloperName, taken_[d][u], now_ns);
      }
      if (cfg_.names[d][u] != 0U && address_[d][u] != app::kNoSource) {
        send_claim(cfg_.names[d][u], address_[d][u], now_ns);
      }
    }
  }
}

void PlantNode::claim_addresses(TimeNs now_ns) {
  const double t_s = seconds(now_ns - origin_ns_);
  const std::array<std::array<std::uint8_t, kMaxSensorsPerKind>, 4> home{
      cfg_.gnss_sources,
      cfg_.gyro_sources,
      cfg_.mru_sources,
      {cfg_.wind_source, app::kNoSource, app::kNoSource}};
  for (std::size_t d = 0U; d < address_.size(); ++d) {
    for (std::size_t u = 0U; u < kMaxSensorsPerKind; ++u) {
      if (home[d][u] == app::kNoSource) {
        continue;
      }
      const faults::Fault* f = faults_.address_fault(kDeviceKinds[d], u, t_s);
      const faults::Fault* was = address_fault_[d][u];
      if (f == was) {
        continue;
      }
      address_fault_[d][u] = f;
      if (was != nullptr && was->kind == faults::FaultKind::kAddressChange) {
        address_[d][u] = home[d][u];  // the device goes back to its own address
        send_claim(cfg_.names[d][u], address_[d][u], now_ns);
      }
      taken_[d][u] = app::kNoSource;  // an interloper leaves the bus with its fault
      if (f == nullptr) {
        continue;
      }
      if (f->kind == faults::FaultKind::kAddressTaken) {
        taken_[d][u] = address_[d][u];
        send_claim(kInterloperName, taken_[d][u], now_ns);
      }
      address_[d][u] = f->address;
      send_claim(cfg_.names[d][u], address_[d][u], now_ns);
    }
  }
  if (claims_due_) {
    claims_due_ = false;
    send_all_claims(now_ns);
  }
}

// One publisher per PGN of the firmware's sensor registry, in publication order; the plant
// node test fails if a registered PGN has none.
const std::array<PlantNode::Publisher, 5>& PlantNode::publishers() {
  static const std::array<Publisher, 5> table{{
      {protocol::kPgnPositionRapid, &PlantNode::publish_position},
      {protocol::kPgnVesselHeading, &PlantNode::publish_heading},
      {protocol::kPgnRateOfTurn, &PlantNode::publish_rate_of_turn},
      {protocol::kPgnAttitude, &PlantNode::publish_attitude},
      {protocol::kPgnWindData, &PlantNode::publish_wind},
  }};
  return table;
}

bool PlantNode::has_publisher(std::uint32_t pgn) {
  for (const Publisher& p : publishers()) {
    if (p.pgn == pgn) {
      return true;
    }
  }
  return false;
}

void PlantNode::publish_sensors(TimeNs now_ns) {
  for (const Publisher& p : publishers()) {
    (this->*p.publish)(now_ns);
  }
}

void PlantNode::publish_position(TimeNs now_ns) {
  const plant::SensorSamples& ss = samples_;
  for (const plant::GnssSample& g : ss.gnss) {
    const auto i = static_cast<std::size_t>(g.receiver);
    if (i >= kMaxSensorsPerKind || address_[app::kGnssDevice][i] == app::kNoSource) {
      continue;
    }
    const bool avail = !faults_.dropped(faults::UnitKind::kGnss, i, g.time_s);
    Payload p = nmea_payload(*position_, sid_[kind_index(faults::UnitKind::kGnss)][i]);
    bool ok = put_field(*position_, "Latitude", g.latitude_deg, avail, p);
    ok = put_field(*position_, "Longitude", g.longitude_deg, avail, p) && ok;
    note_encode(ok, avail);
    const std::uint8_t src = address_[app::kGnssDevice][i];
    if (taken_[app::kGnssDevice][i] != app::kNoSource) {
      // The interloper at the receiver's old address: its own fix, 100 m north of the ship.
      Payload q = nmea_payload(*position_, interloper_sid_);
      const plant::LatLon x =
          plant::flat_earth_to_geodetic({g.latitude_deg, g.longitude_deg}, 100.0, 0.0);
      (void)put_field(*position_, "Latitude", x.latitude_deg, true, q);
      (void)put_field(*position_, "Longitude", x.longitude_deg, true, q);
      (void)send_nmea(*position_, taken_[app::kGnssDevice][i], q, now_ns);
    }
    if (!send_gnss(i, nmea_frame(*position_, src, p), now_ns, g.time_s)) {
      continue;
    }
    published_.push_back({sample_time_ns(g.time_s), faults::UnitKind::kGnss, i, src, avail && ok,
                          g.latitude_deg, g.longitude_deg});
    if (avail) {
      publish_gnss_quality(i, g, now_ns);  // a receiver in dropout says nothing
    }
  }
}

void PlantNode::publish_gnss_quality(std::size_t i, const plant::GnssSample& g, TimeNs now_ns) {
  if (cfg_.gnss_quality_period_ns <= 0 || now_ns < next_quality_ns_[i]) {
    return;
  }
  next_quality_ns_[i] = now_ns + cfg_.gnss_quality_period_ns;
  // PGN 129029 through the firmware's encoder (the layout the decoder reads): no reference
  // stations; altitude, PDOP and geoidal separation "not available".
  protocol::GnssPositionData q{};
  q.sid = quality_sid_[i];
  quality_sid_[i] = static_cast<std::uint8_t>((quality_sid_[i] + 1U) % 253U);
  q.position_valid = true;
  q.latitude_deg = g.latitude_deg;
  q.longitude_deg = g.longitude_deg;
  q.gnss_type = 0U;  // GPS
  q.method = static_cast<protocol::GnssMethod>(faults_.gnss_method(i, g.time_s, cfg_.gnss_method));
  q.integrity = 0U;  // no checking
  q.satellites_valid = true;
  q.satellites = cfg_.gnss_satellites;
  q.hdop_valid = true;
  q.hdop = faults_.gnss_hdop(i, g.time_s, cfg_.gnss_hdop);
  // When the fix was taken, in the receiver's GNSS time: the freshness clock every node shares
  // (CLOCK_REALTIME in dp-plant-node, UTC; the lock-step time in SIL), at the sample's time.
  const TimeNs taken_ns = security::freshness_time(cfg_.freshness_clock, now_ns) -
                          std::max<TimeNs>(0, now_ns - sample_time_ns(g.time_s));
  const TimeNs day_ns = 86'400 * kNsPerS;
  const TimeNs clamped_ns = std::max<TimeNs>(0, taken_ns);
  const protocol::GnssFixTime when{static_cast<std::uint16_t>(clamped_ns / day_ns),
                                   static_cast<double>(clamped_ns % day_ns) * 1e-9};
  std::array<std::uint8_t, protocol::kGnssPositionDataFixedBytes> d{};
  if (protocol::encode_gnss_position_data(q, when, d) != Status::kOk) {
    counters_.encode_failures.increment();
    return;
  }
  protocol::FastPacketFrames frames{};
  const std::size_t n =
      protocol::split_fast_packet(quality_sequence_[i], d.data(), d.size(), frames);
  quality_sequence_[i] = static_cast<std::uint8_t>((quality_sequence_[i] + 1U) & 7U);
  for (std::size_t k = 0U; k < n; ++k) {
    hal::CanFrame& f = frames[k];
    f.id = protocol::make_nmea2000_id(3U, protocol::kPgnGnssPositionData,
                                      address_[app::kGnssDevice][i]);
    f.extended = true;
    if (!send_gnss(i, f, now_ns, g.time_s)) {
      return;  // the rest of this packet would be dropped by any receiver
    }
  }
}

void PlantNode::publish_heading(TimeNs now_ns) {
  const plant::SensorSamples& ss = samples_;
  for (const plant::GyroSample& g : ss.gyro) {
    const auto i = static_cast<std::size_t>(g.gyro);
    if (i >= kMaxSensorsPerKind || address_[app::kGyroDevice][i] == app::kNoSource) {
      continue;
    }
    const bool avail = !faults_.dropped(faults::UnitKind::kGyro, i, g.time_s);
    Payload p = nmea_payload(*heading_, sid_[kind_index(faults::UnitKind::kGyro)][i]);
    const bool ok = put_field(*heading_, "Heading", dp::wrap_to_two_pi(g.heading_rad), avail, p);
    (void)protocol::encode_not_available(require_signal(*heading_, "Deviation"), p);
    (void)protocol::encode_not_available(require_signal(*heading_, "Variation"), p);
    (void)protocol::encode(require_signal(*heading_, "Reference"), 0.0, p);  // true heading
    note_encode(ok, avail);
    if (!send_nmea(*heading_, address_[app::kGyroDevice][i], p, now_ns)) {
      continue;
    }
    published_.push_back({sample_time_ns(g.time_s), faults::UnitKind::kGyro, i,
                          address_[app::kGyroDevice][i], avail && ok, g.heading_rad, 0.0});
  }
}

void PlantNode::publish_rate_of_turn(TimeNs now_ns) {
  const plant::SensorSamples& ss = samples_;
  // The rate of turn comes from the first gyro's device: it moves with that gyro's address.
  const std::uint8_t rot_src = cfg_.rate_of_turn_source == cfg_.gyro_sources[0]
                                   ? address_[app::kGyroDevice][0]
                                   : cfg_.rate_of_turn_source;
  if (rot_src != app::kNoSource) {
    for (const plant::RateOfTurnSample& r : ss.rate_of_turn) {
      const bool avail = !faults_.dropped(faults::UnitKind::kRateOfTurn, 0U, r.time_s);
      Payload p = nmea_payload(*rate_, sid_[kind_index(faults::UnitKind::kRateOfTurn)][0]);
      const bool ok = put_field(*rate_, "Rate", r.rate_rad_s, avail, p);
      note_encode(ok, avail);
      if (!send_nmea(*rate_, rot_src, p, now_ns)) {
        continue;
      }
      published_.push_back({sample_time_ns(r.time_s), faults::UnitKind::kRateOfTurn, 0U, rot_src,
                            avail && ok, r.rate_rad_s, 0.0});
    }
  }
}

void PlantNode::publish_attitude(TimeNs now_ns) {
  const plant::SensorSamples& ss = samples_;
  for (const plant::MruSample& s : ss.mru) {
    const auto i = static_cast<std::size_t>(s.mru);
    if (i >= kMaxSensorsPerKind || address_[app::kMruDevice][i] == app::kNoSource) {
      continue;
    }
    const bool avail = !faults_.dropped(faults::UnitKind::kMru, i, s.time_s);
    Payload p = nmea_payload(*attitude_, sid_[kind_index(faults::UnitKind::kMru)][i]);
    bool ok = put_field(*attitude_, "Roll", s.roll_rad, avail, p);
    ok = put_field(*attitude_, "Pitch", s.pitch_rad, avail, p) && ok;
    (void)protocol::encode_not_available(require_signal(*attitude_, "Yaw"), p);  // MRU: no yaw
    note_encode(ok, avail);
    if (!send_nmea(*attitude_, address_[app::kMruDevice][i], p, now_ns)) {
      continue;
    }
    published_.push_back({sample_time_ns(s.time_s), faults::UnitKind::kMru, i,
                          address_[app::kMruDevice][i], avail && ok, s.roll_rad, s.pitch_rad});
  }
}

void PlantNode::publish_wind(TimeNs now_ns) {
  const plant::SensorSamples& ss = samples_;
  const std::uint8_t wind_src = address_[app::kWindDevice][0];
  if (wind_src != app::kNoSource) {
    for (const plant::AnemometerSample& a : ss.anemometer) {
      const bool avail = !faults_.dropped(faults::UnitKind::kWind, 0U, a.time_s);
      Payload p = nmea_payload(*wind_, sid_[kind_index(faults::UnitKind::kWind)][0]);
      bool ok = put_field(*wind_, "WindSpeed", a.apparent_speed_m_s, avail, p);
      ok = put_field(*wind_, "WindAngle", dp::wrap_to_two_pi(a.apparent_angle_rad), avail, p) && ok;
      (void)protocol::encode(require_signal(*wind_, "Reference"), 2.0, p);  // apparent
      note_encode(ok, avail);
      if (!send_nmea(*wind_, wind_src, p, now_ns)) {
        continue;
      }
      published_.push_back({sample_time_ns(a.time_s), faults::UnitKind::kWind, 0U, wind_src,
                            avail && ok, a.apparent_speed_m_s, a.apparent_angle_rad});
    }
  }
}

void PlantNode::publish_drives(TimeNs now_ns) {
  const bool feedback_due = now_ns >= next_feedback_ns_;
  const bool heartbeat_due = now_ns >= next_heartbeat_ns_;
  while (next_feedback_ns_ <= now_ns) {
    next_feedback_ns_ += cfg_.feedback_period_ns;
  }
  while (next_heartbeat_ns_ <= now_ns) {
    next_heartbeat_ns_ += cfg_.heartbeat_period_ns;
  }
  for (std::size_t k = 0; k < drives_.size(); ++k) {
    Drive& d = drives_[k];
    const plant::Thruster& t = plant_.thruster(k);
    const plant::ThrusterFault fault = t.fault();
    // Only a trip is known to the drive; the other faults are silent (Ready, no Fault).
    const bool faulted = fault == plant::ThrusterFault::kTrip;
    if (feedback_due) {
      if (fault == plant::ThrusterFault::kFeedbackLoss) {
        counters_.feedback_suppressed.increment();
      } else {
        const MessageSpec* m = protocol::match_frame(
            protocol::kIdThrusterFeedbackBase + static_cast<std::uint32_t>(k), false);
        Payload p{};
        const plant::ThrusterFeedback fb = t.feedback();
        const double ratio = std::clamp(fb.thrust_N / d.rated_N, -1.0, 1.0);
        const protocol::SignalSpec& az = require_signal(*m, "Azimuth");
        const double azimuth = std::min(dp::wrap_to_two_pi(fb.azimuth_rad), az.maximum);
        (void)protocol::encode(require_signal(*m, "Ready"), faulted ? 0.0 : 1.0, p);
        (void)protocol::encode(require_signal(*m, "Fault"), faulted ? 1.0 : 0.0, p);
        if (protocol::encode(require_signal(*m, "ThrustRatio"), ratio, p) != Status::kOk ||
            protocol::encode(az, azimuth, p) != Status::kOk) {
          counters_.encode_failures.increment();
        }
        // The plant models thrust, not shaft speed: Speed is sent as 0 rpm.
        (void)protocol::encode(require_signal(*m, "Speed"), 0.0, p);
        (void)d.feedback_tx.protect(p, m->dlc);
        hal::CanFrame f{};
        f.id = m->id;
        f.extended = false;
        f.dlc = m->dlc;
        f.data = p;
        send_control(k, f, now_ns);
      }
    }
    if (heartbeat_due) {
      hal::CanFrame hb{};
      hb.id =
          protocol::kIdHeartbeatBase + protocol::kNodeThrusterBase + static_cast<std::uint32_t>(k);
      hb.extended = false;
      hb.dlc = 1U;
      hb.data[0] = faulted ? kNodeStopped : kNodeOperational;
      send_control(k, hb, now_ns);
    }
  }
}

}  // namespace dp::sim
