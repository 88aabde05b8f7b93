// PlantNode: the simulated vessel as CAN nodes on two buses (host code).
//
// Sensor bus: every sample the plant's sensor suite produces becomes one NMEA 2000 frame at the
// sample's own rate: PGN 129025 per GNSS receiver, 127250 per gyro, 127251 (the plant's rate of
// turn indicator), 127257 per MRU, 130306 (the masthead anemometer, apparent wind). Each sensor
// sends from its own source address; a sensor whose address is dp::app::kNoSource is not
// published. Fields are encoded with firmware/protocol's signal codec from the message table
// (the DBC's mirror); a sensor in dropout (a dropout fault of the fault timeline) or a sample
// that cannot be coded sends its data fields as NMEA 2000 "not available".
//
// Control bus: one drive per plant thruster k. ThrusterCommand<k> frames pass an E2E receiver
// (firmware/protocol/e2e.hpp); the demand is ratio x the unit's rated (max forward) thrust from
// the plant's ThrusterSpec, plus the azimuth. Like a real drive, one whose last usable command is
// older than command_timeout_s (commands stopped, or the E2E source went invalid), or whose
// command says enable = 0, ramps its demand to zero at ramp_down_ratio_per_s. Each drive
// publishes ThrusterFeedback<k> (E2E) and a CiA 301 heartbeat (0x700 + 0x30 + k). Everything
// received and not used is counted.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <vector>

#include "firmware/app/frame_decoder.hpp"
#include "firmware/protocol/e2e.hpp"
#include "firmware/protocol/iso_address_claim.hpp"
#include "firmware/protocol/message_spec.hpp"
#include "firmware/security/frame_auth.hpp"
#include "hal/base/event_counter.hpp"
#include "hal/base/time.hpp"
#include "hal/can/can_bus.hpp"
#include "hal/time/clock.hpp"
#include "sim_host/faults/fault_injector.hpp"
#include "sim_host/plant/plant.hpp"

namespace dp::sim {

inline constexpr std::size_t kMaxSensorsPerKind = 3U;

/// When received commands take effect relative to the plant step of advance_to().
enum class CommandTiming : std::uint8_t {
  /// Read commands, apply, then step to now (the contract's order; in lock-step SIL the
  /// commands were sent at the previous tick, so this is causal).
  kApplyThenStep,
  /// Step to now with the previous demands, then apply what arrived (causal on a real bus,
  /// where commands arrive between the plant's ticks: HIL).
  kStepThenApply,
};

/// The firmware's decoder configuration of the paper's vessel (vessel::default_vessel_node_config,
/// i.e. the package's sensors.json): the one source of the sensor addresses.
/// Throws std::runtime_error if the firmware refuses its own default.
[[nodiscard]] const app::DecoderConfig& paper_decoder_config();

/// Default source addresses: what paper_decoder_config() expects. Rate of turn goes out under
/// the first gyro's address; MRUs beyond the decoder's one are not published.
[[nodiscard]] std::array<std::uint8_t, kMaxSensorsPerKind> default_gnss_sources();
[[nodiscard]] std::array<std::uint8_t, kMaxSensorsPerKind> default_gyro_sources();
[[nodiscard]] std::array<std::uint8_t, kMaxSensorsPerKind> default_mru_sources();
[[nodiscard]] std::uint8_t default_rate_of_turn_source();
[[nodiscard]] std::uint8_t default_wind_source();
/// Default ISO NAMEs (PGN 60928): what paper_decoder_config() binds, per device row
/// (app::kGnssDevice, ...).
[[nodiscard]] std::array<protocol::IsoName, kMaxSensorsPerKind> default_sensor_names(
    std::size_t device);

struct PlantNodeConfig {
  /// Source address per plant GNSS / gyro / MRU index (app::kNoSource: not published).
  std::array<std::uint8_t, kMaxSensorsPerKind> gnss_sources{default_gnss_sources()};
  std::array<std::uint8_t, kMaxSensorsPerKind> gyro_sources{default_gyro_sources()};
  std::array<std::uint8_t, kMaxSensorsPerKind> mru_sources{default_mru_sources()};
  std::uint8_t rate_of_turn_source{default_rate_of_turn_source()};  ///< PGN 127251
  std::uint8_t wind_source{default_wind_source()};
  /// ISO NAME per sensor (0: the device claims no address), per device row of the firmware's
  /// sensor registry (app::kGnssDevice, kGyroDevice, kMruDevice, kWindDevice; wind: unit 0).
  /// A named device claims its address (PGN 60928) at the first advance_to() and whenever an
  /// ISO request (PGN 59904) asks for the claim; an address fault of the timeline moves it.
  std::array<std::array<protocol::IsoName, kMaxSensorsPerKind>, 4> names{
      default_sensor_names(0U), default_sensor_names(1U), default_sensor_names(2U),
      default_sensor_names(3U)};
  /// PGN 129029 GNSS Position Data (issue 14), a fast packet per GNSS receiver: its period
  /// (0: not sent), and the fix it states. The plant's receivers are DGNSS-grade (0.5 m, the
  /// sensor file): method 2, HDOP 0.9, 14 satellites (a typical open-sky DGNSS fix; design
  /// values). A fix_degraded fault of the timeline changes the method it states.
  TimeNs gnss_quality_period_ns{1 * kNsPerS};
  std::uint8_t gnss_method{2U};
  double gnss_hdop{0.9};
  std::uint8_t gnss_satellites{14U};

  TimeNs feedback_period_ns{100 * kNsPerMs};   ///< ThrusterFeedback<k> (DBC cycle time)
  TimeNs heartbeat_period_ns{100 * kNsPerMs};  ///< heartbeat per drive
  TimeNs tx_deadline_ns{100 * kNsPerMs};       ///< frames unsent after this are dropped
  double command_timeout_s{0.5};               ///< drive ramps to zero after this
  double ramp_down_ratio_per_s{0.5};           ///< demand ramp to zero, rated thrust per second
  std::uint8_t e2e_max_delta{2U};
  std::uint8_t e2e_sync_frames{2U};
  CommandTiming command_timing{CommandTiming::kApplyThenStep};
  /// dpfw's key (issue 16): a drive acts on a ThrusterCommand only with its verified
  /// authenticator, as a real drive would. Required (validate() refuses the all-zero key).
  security::AuthKey dpfw_key{};
  security::AuthVerifierConfig verifier{};
  /// The freshness clock shared with dpfw (CLOCK_REALTIME in dp-plant-node); nullptr: the
  /// node's own time (lock-step SIL, where dpfw's DpNode runs on the same clock).
  const hal::Clock* freshness_clock{nullptr};
};

/// The sensor source addresses the firmware decoder expects (one source of truth: the
/// firmware's DecoderConfig). Rate of turn goes out under the first configured gyro's address;
/// MRUs beyond the decoder's one are not published. Other fields keep their defaults.
[[nodiscard]] PlantNodeConfig plant_node_config_for(const app::DecoderConfig& decoder);

/// Checks a configuration: periods and timeout positive, no address used twice within a PGN,
/// and E2E parameters the receiver accepts. Empty string if valid, else a message naming the
/// field.
[[nodiscard]] std::string validate(const PlantNodeConfig& cfg);

struct PlantNodeCounters {
  EventCounter sensor_frames_sent;
  EventCounter control_frames_sent;
  EventCounter send_failures;        ///< send() refused (queue full, invalid)
  EventCounter na_frames;            ///< sensor frames sent with "not available" data (dropout)
  EventCounter encode_failures;      ///< a sample value the codec refused: sent as not available
  EventCounter gnss_frames_delayed;  ///< GNSS frames held back by a latency fault (sent later)
  EventCounter sensor_rx_ignored;    ///< sensor-bus frames not for the sensors (all but requests)
  EventCounter claim_requests;       ///< ISO requests for the address claim answered
  EventCounter claims_sent;          ///< address claims sent (the sensors' and an interloper's)
  EventCounter control_rx_frames;    ///< every frame received on the control bus
  EventCounter unknown_id;           ///< control bus: not in the DBC
  EventCounter wrong_length;         ///< known frame with the wrong DLC
  EventCounter unexpected_thruster;  ///< command for a thruster the plant does not have
  EventCounter e2e_rejected;         ///< command refused by its E2E receiver (CRC, sequence, ...)
  EventCounter e2e_not_yet_valid;    ///< E2E ok but the source still synchronising
  EventCounter decode_errors;        ///< command field out of range
  EventCounter not_for_us;           ///< valid frames meant for other nodes (status, feedback)
  EventCounter commands_accepted;
  EventCounter command_timeouts;     ///< drive transitions into "no usable command"
  EventCounter feedback_suppressed;  ///< feedback not sent (plant feedback-loss fault)
  /// A control bus of two segments (set_far_segment): frames received on the far segment's
  /// interface, and frames of a drive's command stream received on the other segment's (the
  /// same frame comes on both while can-gw joins them: each drive takes its own segment's).
  EventCounter far_rx_frames;
  EventCounter other_segment_commands;
  EventCounter plant_errors;  ///< plant.step() failures (the plant then stays stopped)
};

/// One drive as seen from outside.
struct DriveState {
  bool command_ever{false};
  bool command_fresh{false};    ///< usable command within command_timeout_s
  bool enable{false};           ///< of the last accepted command
  double commanded_ratio{0.0};  ///< last accepted demand ratio
  double commanded_azimuth_rad{0.0};
  TimeNs last_command_ns{-1};
  double demand_ratio{0.0};  ///< what the drive applies (after timeout/enable ramps)
  double demand_N{0.0};      ///< demand_ratio x rated thrust, as set on the plant
  double azimuth_rad{0.0};   ///< azimuth demand set on the plant
};

/// A received thruster command, with the verdict (for logs).
struct ReceivedCommand {
  TimeNs time_ns{0};
  std::size_t thruster{0};
  bool accepted{false};
  protocol::E2eState e2e{protocol::E2eState::kInitial};
  bool enable{false};
  double demand_ratio{0.0};
  double azimuth_rad{0.0};
};

/// A sensor frame sent in the last advance_to(), with the value it carries (for logs).
struct PublishedSample {
  TimeNs time_ns{0};
  /// A sensor kind of the fault timeline's vocabulary (never kThruster here).
  faults::UnitKind kind{faults::UnitKind::kGnss};
  std::size_t index{0};
  std::uint8_t source{0};
  bool available{true};
  double a{0.0};  ///< latitude_deg / heading_rad / rate_rad_s / roll_rad / wind_speed_m_s
  double b{0.0};  ///< longitude_deg / - / - / pitch_rad / wind_angle_rad
};

class PlantNode {
 public:
  /// Bus frame observer: (bus, frame, time, transmitted-by-this-node).
  using FrameObserver =
      std::function<void(protocol::Bus, const hal::CanFrame&, TimeNs, bool transmitted)>;

  /// Throws std::invalid_argument if validate(cfg) fails or the plant has more thrusters than
  /// the bus can address (8).
  PlantNode(plant::Plant& plant, const PlantNodeConfig& cfg, hal::CanBus& sensor_bus,
            hal::CanBus& control_bus);

  /// Reads pending thruster command frames (E2E-checked), applies them as plant demands (drive
  /// timeout -> ramp to zero), steps the plant to now_ns (plant time 0 = the first call's
  /// now_ns), publishes the sensor PGNs and thruster feedback that are due, flushes both buses.
  void advance_to(TimeNs now_ns);

  /// Injects a fault timeline (sim_host/faults): thruster faults before each plant step, sensor
  /// faults on the samples before they are encoded (a dropout fault sends its data fields as "not
  /// available"). Plant time is the timeline's clock. Throws std::invalid_argument if the
  /// plant lacks a unit the timeline names. Call before the first advance_to().
  void set_faults(const faults::FaultTimeline& timeline);
  [[nodiscard]] const faults::FaultInjector& faults() const noexcept { return faults_; }

  void set_frame_observer(FrameObserver observer) { observer_ = std::move(observer); }

  /// The control bus as two segments (HIL, a cut between drives; issue 13): the drives of
  /// `far_mask` (thruster indices) sit on `far_bus`, the others on the control bus. Each drive
  /// sends its feedback and heartbeat on its segment and takes its commands from there only.
  /// What this node sends on the far segment is observed as control bus frames; what it
  /// receives there is not (joined, the near segment has it too). Call before the first
  /// advance_to(); nullptr: one segment.
  void set_far_segment(hal::CanBus* far_bus, std::uint32_t far_mask) noexcept {
    far_bus_ = far_bus;
    far_mask_ = far_bus != nullptr ? far_mask : 0U;
  }

  [[nodiscard]] const PlantNodeCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const PlantNodeConfig& config() const noexcept { return cfg_; }
  [[nodiscard]] std::size_t thruster_count() const noexcept { return drives_.size(); }
  [[nodiscard]] const DriveState& drive(std::size_t k) const { return drives_.at(k).state; }
  [[nodiscard]] const protocol::E2eReceiver& command_e2e(std::size_t k) const {
    return drives_.at(k).rx;
  }
  /// The authentication of thruster commands: stream k = ThrusterCommand k.
  [[nodiscard]] const security::AuthVerifier& command_auth() const noexcept { return auth_; }
  /// Commands received and sensor frames sent (queued on the bus) during the last advance_to().
  [[nodiscard]] const std::vector<ReceivedCommand>& received_commands() const noexcept {
    return received_;
  }
  [[nodiscard]] const std::vector<PublishedSample>& published_samples() const noexcept {
    return published_;
  }
  [[nodiscard]] TimeNs origin_ns() const noexcept { return origin_ns_; }
  [[nodiscard]] const std::string& plant_error() const noexcept { return plant_error_; }
  [[nodiscard]] plant::Plant& plant() noexcept { return plant_; }
  /// True if the node publishes `pgn` (its publisher table). O(PGNs).
  [[nodiscard]] static bool has_publisher(std::uint32_t pgn);
  [[nodiscard]] const plant::Plant& plant() const noexcept { return plant_; }

 private:
  struct Drive {
    protocol::E2eReceiver rx{};
    protocol::E2eSender feedback_tx{0U};
    double rated_N{0.0};
    DriveState state{};
  };

  security::AuthVerifier auth_{};
  void receive_all(TimeNs now_ns);
  void handle_control_frame(const hal::CanRxFrame& rx);
  void update_drives(TimeNs now_ns);
  void step_plant(TimeNs now_ns);
  /// A sensor publisher: the frames of one PGN due in this step.
  struct Publisher {
    std::uint32_t pgn;
    void (PlantNode::*publish)(TimeNs now_ns);
  };
  static const std::array<Publisher, 5>& publishers();
  void publish_sensors(TimeNs now_ns);
  void publish_position(TimeNs now_ns);
  /// PGN 129029 of GNSS receiver i (7 frames) when its period is due. O(frames).
  void publish_gnss_quality(std::size_t i, const plant::GnssSample& g, TimeNs now_ns);
  void publish_heading(TimeNs now_ns);
  void publish_rate_of_turn(TimeNs now_ns);
  void publish_attitude(TimeNs now_ns);
  void publish_wind(TimeNs now_ns);
  /// Address claims: every named device's at the start and on request; an address fault's
  /// moves (and its interloper's claim) as the fault starts and clears. O(sensors x faults).
  void claim_addresses(TimeNs now_ns);
  void send_claim(protocol::IsoName name, std::uint8_t address, TimeNs now_ns);
  void send_all_claims(TimeNs now_ns);
  [[nodiscard]] TimeNs sample_time_ns(double t_s) const;
  void note_encode(bool ok_all, bool available);
  void publish_drives(TimeNs now_ns);
  bool send(protocol::Bus bus, const hal::CanFrame& frame, TimeNs now_ns);
  /// On interface `b`, which carries `bus` (queued, counted, observed). O(1).
  bool send_on(hal::CanBus& b, protocol::Bus bus, const hal::CanFrame& frame, TimeNs now_ns);
  /// On the control bus segment of drive k (the far one for a drive of far_mask_).
  bool send_control(std::size_t k, const hal::CanFrame& frame, TimeNs now_ns);
  /// Drains one control bus segment (far: the far one). O(frames).
  void receive_control(hal::CanBus& bus, bool far, TimeNs fresh_ns);
  /// GNSS receiver i's own frame: on the bus now, or, while a latency fault delays the
  /// receiver (or frames it delayed are still waiting), queued for later, in order.
  bool send_gnss(std::size_t i, const hal::CanFrame& f, TimeNs now_ns, double t_s);
  /// The delayed GNSS frames that are due. O(due frames).
  void release_delayed(TimeNs now_ns);
  /// The frame of message m from `source` with payload p (its priority and PGN from the table).
  static hal::CanFrame nmea_frame(const protocol::MessageSpec& m, std::uint8_t source,
                                  const protocol::Payload& p);
  bool send_nmea(const protocol::MessageSpec& m, std::uint8_t source, const protocol::Payload& p,
                 TimeNs now_ns);

  plant::Plant& plant_;
  PlantNodeConfig cfg_;
  hal::CanBus& sensor_bus_;
  hal::CanBus& control_bus_;
  hal::CanBus* far_bus_{nullptr};  ///< set_far_segment
  std::uint32_t far_mask_{0U};
  const protocol::MessageSpec* position_{nullptr};
  const protocol::MessageSpec* heading_{nullptr};
  const protocol::MessageSpec* rate_{nullptr};
  const protocol::MessageSpec* attitude_{nullptr};
  const protocol::MessageSpec* wind_{nullptr};
  std::vector<Drive> drives_;
  faults::FaultInjector faults_{};
  plant::SensorSamples samples_{};  ///< this step's samples after the faults
  std::array<std::array<std::uint8_t, kMaxSensorsPerKind>, 5> sid_{};
  /// The address each device sends from now (device row, unit): the configured one until an
  /// address fault moves it.
  std::array<std::array<std::uint8_t, kMaxSensorsPerKind>, 4> address_{};
  /// An address_taken fault in force per device unit: the address the interloper took
  /// (app::kNoSource: none); and the fault in force (nullptr: none) as last applied.
  std::array<std::array<std::uint8_t, kMaxSensorsPerKind>, 4> taken_{};
  std::array<std::array<const faults::Fault*, kMaxSensorsPerKind>, 4> address_fault_{};
  bool claims_due_{true};  ///< the start's claims (and a request's) not sent yet
  std::uint8_t interloper_sid_{0U};
  std::array<TimeNs, kMaxSensorsPerKind> next_quality_ns_{};         ///< PGN 129029 per receiver
  std::array<std::uint8_t, kMaxSensorsPerKind> quality_sequence_{};  ///< its fast-packet id
  std::array<std::uint8_t, kMaxSensorsPerKind> quality_sid_{};
  std::array<std::deque<std::pair<TimeNs, hal::CanFrame>>, kMaxSensorsPerKind> gnss_delayed_{};
  bool started_{false};
  TimeNs origin_ns_{0};
  TimeNs last_ns_{0};
  TimeNs next_feedback_ns_{0};
  TimeNs next_heartbeat_ns_{0};
  std::string plant_error_;
  std::vector<ReceivedCommand> received_;
  std::vector<PublishedSample> published_;
  FrameObserver observer_;
  PlantNodeCounters counters_{};
};

}  // namespace dp::sim
