// DpNode: the whole firmware cycle over two abstract buses, no I/O of its own, no heap.
//
// run_cycle(now): drain both buses (FrameDecoder), map Inputs to the estimator, estimate,
// operator commands / modes / setpoint reference, control (the built-in controller chosen at init
// from controller_registry.hpp's table, or an external controller), thrust allocation, encode
// (FrameEncoder) and send with deadline now + period, flush. Modes and the reaction to each loss:
// firmware/app/README.md. Alarm bits: alarms.hpp.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/allocation/allocator.hpp"
#include "firmware/app/alarm_delay.hpp"
#include "firmware/app/alarms.hpp"
#include "firmware/app/alert_manager.hpp"
#include "firmware/app/attitude_check.hpp"
#include "firmware/app/bus_load.hpp"
#include "firmware/app/controller_registry.hpp"
#include "firmware/app/frame_decoder.hpp"
#include "firmware/app/frame_encoder.hpp"
#include "firmware/app/frame_loss_check.hpp"
#include "firmware/app/inputs.hpp"
#include "firmware/app/mode_logic.hpp"
#include "firmware/app/outputs.hpp"
#include "firmware/app/redundancy.hpp"
#include "firmware/app/setpoint_reference.hpp"
#include "firmware/app/thruster_monitor.hpp"
#include "firmware/app/wind_check.hpp"
#include "firmware/control/controller.hpp"
#include "firmware/control/nmpc_controller.hpp"
#include "firmware/control/pid_controller.hpp"
#include "firmware/estimation/estimator.hpp"
#include "firmware/security/frame_auth.hpp"
#include "firmware/version/version_fields.hpp"
#include "hal/base/event_counter.hpp"
#include "hal/base/status.hpp"
#include "hal/base/time.hpp"
#include "hal/can/can_bus.hpp"
#include "hal/time/clock.hpp"

namespace dp::app {

/// Loss timeouts (HAL clock, ns). Sources of the defaults: firmware/config/dpfw_defaults.json.
struct LossTimeouts {
  TimeNs operator_heartbeat_ns{3 * kNsPerS};    ///< operator panel heartbeat (1 s nominal)
  TimeNs thruster_feedback_ns{1 * kNsPerS};     ///< thruster feedback slot age
  TimeNs rate_of_turn_ns{1 * kNsPerS};          ///< rate-of-turn sample age
  TimeNs attitude_ns{3 * kNsPerS};              ///< MRU roll/pitch age (1 s nominal)
  TimeNs wind_ns{3 * kNsPerS};                  ///< apparent wind age
  TimeNs no_thruster_grace_ns{2 * kNsPerS};     ///< DP without any thruster before STANDBY
  TimeNs setpoint_alarm_hold_ns{10 * kNsPerS};  ///< how long kSetpointRefused stays raised
  /// dpfw after a restart (firmware/programs/resume_state.hpp): state persisted at most this
  /// long ago resumes DP at its setpoint; older, or 0: start in STANDBY. >= 0.
  TimeNs resume_window_ns{30 * kNsPerS};
  /// How long a resume waits for a valid estimate before giving up (STANDBY). > 0.
  TimeNs resume_timeout_ns{10 * kNsPerS};
};

/// Alert settings. Delays (IEC 62923-1 alert delay): how long a condition that can flicker at
/// noise level must hold without a break before its alarm rises. Sources of the defaults:
/// firmware/config/dpfw_defaults.json.
struct AlarmSettings {
  /// kSaturation: a thrust limit active or the allocation short of the demand. A transient
  /// shortfall (the drives' rate limits behind a changing demand) is normal operation.
  TimeNs saturation_ns{5 * kNsPerS};
  /// kPositionRefRejected / kHeadingRefRejected: one reference failing its checks (a single
  /// noisy fix outside a gate is counted by the estimator, not alarmed).
  TimeNs reference_rejected_ns{3 * kNsPerS};
  /// Their off-delay: raised, they stay until the reference has passed for this long.
  TimeNs reference_rejected_hold_ns{10 * kNsPerS};
  /// kConsequence: the single-failure analysis finds a case unattainable. Near the capability
  /// limit the verdict of the round-robin sweep toggles with the gusts.
  TimeNs consequence_ns{10 * kNsPerS};
  /// kStandbyControllerDegraded: a redundant pair's standby reports a lower health than the
  /// active one (its own references lost while the active one has them).
  TimeNs standby_degraded_ns{5 * kNsPerS};
  /// The allocation counts as short of the demand (kSaturation) when it misses some axis by
  /// more than this fraction of that axis' limit; smaller misses (an azimuth still slewing
  /// towards a small demand) are not a limit. (0, 1].
  double saturation_shortfall_ratio{0.05};
  /// kCycleOverruns: this many overruns (CycleStatsReport::overruns, the program's loop timer)
  /// within overrun_window_ns; the alarm stays for overrun_window_ns after the last one. >= 1,
  /// <= kMaxOverrunCount; window > 0.
  std::uint32_t overrun_count{3U};
  TimeNs overrun_window_ns{10 * kNsPerS};
  /// kFrameAuthRejected's off-delay: raised at the first rejected frame, it stays until the
  /// identifier has been quiet for this long (one alert per attack, not one per frame). >= 0.
  TimeNs frame_auth_rejected_hold_ns{10 * kNsPerS};
  /// kSensorAddressConflict's off-delay: raised when a sensor loses its address to a device of
  /// another NAME (or cannot claim one), it stays until the unit has had its address back for
  /// this long. >= 0.
  TimeNs address_conflict_hold_ns{10 * kNsPerS};
  /// One fault, one alert (AlertManager::reset): a cause counts as holding this long after it
  /// cleared, so the consequences that clear on the first frames after a bus came back are not
  /// raised. >= 0.
  TimeNs cause_hold_ns{5 * kNsPerS};
  /// Off-delay of sensor_bus_down and control_bus_down: raised, they stay until the bus has
  /// been up for this long (an interface coming and going is one alert). >= 0.
  TimeNs bus_down_hold_ns{2 * kNsPerS};
  /// On-delay of sensor_bus_error_passive and control_bus_error_passive: an error passive on
  /// its way to bus-off is part of the bus-off (one alert, *_bus_down); one that stays this
  /// long is a degraded bus of its own. >= 0.
  TimeNs bus_error_passive_ns{1 * kNsPerS};
};

/// The authenticated control bus (issue 16; firmware/security/frame_auth.hpp): what this node
/// verifies and signs. Both keys and the clock are required (init refuses without them).
struct BusSecurityConfig {
  security::AuthKey operator_key{};  ///< the panel's key: OperatorCommand, AlertAcknowledge
  security::AuthKey dpfw_key{};      ///< this node's key: ThrusterCommand0..7 (drives verify)
  security::AuthVerifierConfig verifier{};
  /// The clock freshness values are read on, one every node of the bus shares: CLOCK_REALTIME
  /// (kept by NTP or the GNSS time) in dpfw. nullptr: the cycle's own time (run_cycle's now),
  /// which is the shared clock only in lock-step simulation, where every node runs on it.
  const hal::Clock* freshness_clock{nullptr};
};

inline constexpr std::uint32_t kMaxOverrunCount = 16U;

struct DpNodeConfig {
  /// The control period, its one source. DpNode::init sets the modules' own period fields
  /// (allocator.period_s, estimator.observer.period_s, estimator.memory.period_s) from it
  /// (apply_control_period()): what a caller leaves in those is overwritten. > 0.
  TimeNs period_ns{100 * kNsPerMs};
  DecoderConfig decoder{};
  /// The built-in controller (a row of kControllerTable, controller_registry.hpp); its row
  /// reads the model, the limits and its own params below.
  ControllerKind controller_kind{builtin_controller("nmpc_paper")};
  control::NmpcParams nmpc{};  ///< the nmpc_* rows' tuning; mode is set by the row
  control::PidParams pid{};    ///< the pid row's tuning
  dp::Matrix3 model_mass{dp::Matrix3::Identity()};  ///< control model M (Table 2)
  dp::Matrix3 model_damping{dp::Matrix3::Zero()};   ///< control model D (Table 2)
  control::ThrustLimits limits{};                   ///< Table 3
  estimation::EstimatorConfig estimator{};
  allocation::AllocatorConfig allocator{};
  SetpointConfig setpoint{};
  WindCheckConfig wind_check{};          ///< anemometer plausibility (spike, freeze)
  AttitudeCheckConfig attitude_check{};  ///< MRU plausibility (roll/pitch spike)
  /// Command versus feedback per thruster (stuck, drive-off, azimuth stuck, frozen feedback).
  ThrusterMonitorConfig thruster_monitor{};
  LossTimeouts timeouts{};
  AlarmSettings alarm_settings{};
  /// First-order low-pass per axis (surge, sway, yaw) between the controller and the
  /// allocation, s; 0 = none. >= 0, finite.
  dp::Vector3 demand_filter_time_constant_s{dp::Vector3::Zero()};
  /// Optional clock to time the controller step (telemetry().controller_compute_ns); nullptr:
  /// not timed (0).
  const hal::Clock* compute_clock{nullptr};
  std::size_t max_frames_per_bus_per_cycle{256U};  ///< drain bound per cycle (rest next cycle)
  BusSecurityConfig security{};
  /// A redundant pair of controllers (redundancy.hpp); disabled: a single instance.
  RedundancyConfig redundancy{};
  /// A node flooding an identifier (bus_load.hpp; judged on set_bus_load()'s reports).
  BabblerCheckConfig babbler{};
  /// A bus that loses frames (frame_loss_check.hpp; both buses, on the decoder's sequences).
  FrameLossCheckConfig frame_loss{};
  /// Frame age: a GNSS receiver whose stated fix time (PGN 129029) lags the freshest other
  /// receiver's by more than this when received is late and ruled out as a reference
  /// (mark_late_fixes). 0: no check. >= 0.
  TimeNs gnss_fix_max_lag_ns{500 * kNsPerMs};
};

/// cfg.period_ns in s, as the estimator, the allocator, the reference model and the controller
/// step get it. O(1).
[[nodiscard]] constexpr double control_period_s(const DpNodeConfig& cfg) noexcept {
  return static_cast<double>(cfg.period_ns) * 1e-9;
}

/// Sets the modules' period fields in cfg (allocator.period_s, estimator.observer.period_s,
/// estimator.memory.period_s) to control_period_s(cfg); DpNode::init does this to its copy, so
/// the periods cannot disagree. O(1).
void apply_control_period(DpNodeConfig& cfg) noexcept;

/// The settings that do not depend on the vessel (firmware/config/dpfw_defaults.json, compiled
/// in: period, E2E, reference model, timeouts, sensor checks, thruster monitor, alarm delays).
/// The vessel-specific parts stay at their empty defaults (no thrusters: init() refuses) until a
/// vessel package fills them (dp::vessel::load_vessel_package, firmware/vessel/). O(1).
[[nodiscard]] Status default_node_settings(DpNodeConfig& out) noexcept;

/// Checks what init() checks, without touching a node, except the keys (security: a vessel
/// package is checked without them); the name of the first offending field goes to *field
/// (static string). O(thrusters).
[[nodiscard]] Status validate_node_config(const DpNodeConfig& cfg, const char** field) noexcept;

struct DpNodeCounters {
  EventCounter cycles;
  EventCounter rx_sensor_frames;
  EventCounter rx_control_frames;
  EventCounter rx_drain_limit;    ///< cycles that left frames in a queue (drain bound hit)
  EventCounter tx_send_failures;  ///< send() refused a frame (queue full / down)
  EventCounter setpoints_accepted;
  EventCounter setpoints_refused;  ///< non-finite or too far (distinct refused setpoints)
  EventCounter magnetic_headings;  ///< heading samples ignored: magnetic reference
  EventCounter wind_unsupported;   ///< wind samples ignored: reference other than apparent
  EventCounter estimator_failures;
  EventCounter controller_failures;
  EventCounter allocation_failures;
  EventCounter alarm_raises;          ///< rising edges of any alarm bit
  EventCounter thruster_unavailable;  ///< available -> unavailable transitions
  EventCounter thruster_resets;       ///< operator ResetThrusters that cleared a latch
  EventCounter alert_events_sent;     ///< DpAlertEvent frames of changes (Repeat 0)
  EventCounter alert_repeats_sent;    ///< DpAlertEvent frames repeating a standing alert
  /// Alert changes overwritten in the manager's ring before a DpAlertEvent carried them (the
  /// repetition still shows their present state).
  EventCounter alert_events_lost;
  /// Frames on an identifier only this node sends (ThrusterCommand k or its authenticator):
  /// another node is using dpfw's identity (frame_auth_rejected, unit 2).
  EventCounter impostor_frames;
  EventCounter auth_sign_failures;  ///< thruster commands not signed (then not sent)
  /// ISO requests for the address claim sent (one at start when a sensor is bound by NAME).
  EventCounter claim_requests_sent;
  /// A redundant pair's standby: frames of the active peer on the identifiers only the active
  /// one sends (their alive counters followed, so a takeover continues each stream in sequence).
  EventCounter peer_frames_followed;
  /// the peer's thruster commands whose authenticator verified (a pair; redundancy.hpp)
  EventCounter peer_commands_verified;
  /// A pair's second path: this instance's state (or its authenticator) not sent on the sensor
  /// bus (refused: queue full, interface down).
  EventCounter pair_sensor_tx_failures;
  /// thrusters whose last command from the other instance this node's allocation continued
  /// from at its takeover
  EventCounter peer_commands_taken;
  /// times the control bus fell silent while its interface was up (a failed receive path)
  EventCounter control_bus_silences;
  /// A standby took the active peer's datum, engage state or setpoint, which differed from its
  /// own (it had not seen the operator's command, or started later).
  EventCounter peer_resyncs;
  /// Cycles in which this node, not commanding, sent only its DpRedundancy state.
  EventCounter standby_cycles;
  /// Alert changes of a standby not sent as DpAlertEvent (they are in its log; the active one's
  /// are the panel's).
  EventCounter alert_events_standby;
  /// Cycles in which a GNSS receiver's fixes lagged the others' (gnss_fix_max_lag): its fix
  /// ruled out (position_ref_rejected after the reference delay).
  EventCounter gnss_late_cycles;
  /// Cycles that came more than kStallGapPeriods periods after the previous one (SIGSTOP, a
  /// CPU stall): the start-up alert window was restarted.
  EventCounter stalls;
};

/// DpAlertEvent frames of changes per cycle (the rest go in the next cycles, in order).
inline constexpr std::size_t kAlertEventsPerCycle = 4U;

struct DpNodeTelemetry {
  TimeNs time_ns{0};
  DpMode mode{DpMode::kStandby};
  AlarmMask active_alarms{0U};
  /// Per alarm, the units it concerns (bit k = unit k, alarm_unit_kind()); 0 for alarms of
  /// no unit.
  std::array<std::uint32_t, kAlarmCount> alarm_units{};
  dp::Vector3 setpoint_raw{dp::Vector3::Zero()};  ///< operator setpoint [m, m, rad]
  double datum_lat_deg{0.0};  ///< the datum of every position here (Estimator::frame())
  double datum_lon_deg{0.0};
  dp::Vector3 setpoint_ref{dp::Vector3::Zero()};  ///< reference-model output
  dp::Vector3 eta{dp::Vector3::Zero()};           ///< estimate NED [m, m, rad]
  dp::Vector3 nu{dp::Vector3::Zero()};            ///< estimate body [m/s, m/s, rad/s]
  dp::Vector3 tau_env_hat{dp::Vector3::Zero()};
  dp::Vector3 mu_hat{dp::Vector3::Zero()};
  dp::Vector3 u_law{dp::Vector3::Zero()};
  dp::Vector3 tau_cmd{dp::Vector3::Zero()};        ///< controller output, body
  dp::Vector3 tau_allocated{dp::Vector3::Zero()};  ///< achieved by allocation
  bool saturated_surge{false};
  bool saturated_sway{false};
  bool saturated_yaw{false};
  ConsequenceState consequence{ConsequenceState::kNotEvaluated};
  std::array<ThrusterCommand, dp::kMaxThrusters> thruster{};
  std::array<bool, dp::kMaxThrusters> thruster_available{};
  std::size_t thruster_count{0U};
  bool estimate_valid{false};
  bool external_controller{false};
  TimeNs controller_compute_ns{0};
  std::uint64_t cycle{0U};
  std::uint32_t frames_sent{0U};  ///< this cycle
  /// A redundant pair: this node's role this cycle (kActive for a single instance): only the
  /// active one commanded the drives this cycle.
  RedundancyRole role{RedundancyRole::kActive};
  /// ... and the health it published (DpRedundancy Health; kUnable for a single instance).
  RedundancyHealth health{RedundancyHealth::kUnable};
  bool peer_alive{false};
};

class DpNode {
 public:
  DpNode() noexcept = default;
  DpNode(const DpNode&) = delete;
  DpNode& operator=(const DpNode&) = delete;
  DpNode(DpNode&&) = delete;
  DpNode& operator=(DpNode&&) = delete;
  ~DpNode() = default;

  /// Validates and applies the config (decoder, estimator, controllers, allocator, reference
  /// model), with cfg.period_ns pushed into every module (apply_control_period(); config()
  /// returns the result); the node starts in STANDBY. kInvalidArgument on any inconsistency (the
  /// node then refuses to run and sets kConfigFault). O(thrusters + estimator init).
  [[nodiscard]] Status init(const DpNodeConfig& cfg, hal::CanBus& sensor_bus,
                            hal::CanBus& control_bus) noexcept;

  /// Host peers (IPOPT NMPC) replace the built-in controller; nullptr restores it. O(1).
  void set_external_controller(control::Controller* controller) noexcept;

  /// One cycle at now_ns: drain both buses, decode+validate, estimate, modes/setpoint,
  /// control, allocate, encode, send (deadline = now + period), flush. kNotInitialised before
  /// init(); otherwise kOk (failures are alarms and counters). O(frames + thrusters + the
  /// controller and allocator steps).
  [[nodiscard]] Status run_cycle(TimeNs now_ns) noexcept;

  /// The software version DpVersion carries (once per second; dpfw sets its build's, a
  /// simulation leaves it invalid: "0.0.0+unknown"). O(1).
  void set_version(const VersionFields& v) noexcept { version_ = v; }

  /// Loop statistics that the program (LoopTimer) reports in DpCycleStats. O(1).
  void set_cycle_stats(const CycleStatsReport& stats) noexcept { cycle_stats_ = stats; }
  /// The latest window of a bus's monitor (every frame of the bus, bus_load.hpp), made at
  /// `report_time_ns` (this node's clock); judged by the babbler check each cycle. O(1).
  void set_bus_load(protocol::Bus bus, const BusLoadReport& report,
                    TimeNs report_time_ns) noexcept {
    const auto b = static_cast<std::size_t>(bus);
    bus_load_[b] = report;
    bus_load_ns_[b] = report_time_ns;
  }
  /// The babbler check of a bus (its counters, the last identifier above the limit). O(1).
  [[nodiscard]] const BabblerCheck& babbler(protocol::Bus bus) const noexcept {
    return babbler_[static_cast<std::size_t>(bus)];
  }

  /// The frame-loss check of a bus (its last and peak loss ratio, its counters). O(1).
  [[nodiscard]] const FrameLossCheck& frame_loss(protocol::Bus bus) const noexcept {
    return frame_loss_[static_cast<std::size_t>(bus)];
  }

  /// What the last cycle put on the bus (status, estimate, setpoint, environment, ...). O(1).
  [[nodiscard]] const Outputs& outputs() const noexcept { return outputs_; }
  [[nodiscard]] const DpNodeTelemetry& telemetry() const noexcept { return telemetry_; }
  [[nodiscard]] const DpNodeCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const DecoderCounters& decoder_counters() const noexcept {
    return decoder_.counters();
  }
  [[nodiscard]] const FrameDecoder& decoder() const noexcept { return decoder_; }
  /// The panel's authenticated frames (OperatorCommand stream 0, AlertAcknowledge stream 1).
  [[nodiscard]] const security::AuthVerifier& operator_auth() const noexcept {
    return operator_auth_;
  }
  [[nodiscard]] const security::AuthSigner& thruster_signer() const noexcept {
    return dpfw_signer_;
  }
  [[nodiscard]] const EncoderCounters& encoder_counters() const noexcept {
    return encoder_.counters();
  }
  [[nodiscard]] const ModeCounters& mode_counters() const noexcept { return modes_.counters(); }
  [[nodiscard]] const ThrusterMonitor& thruster_monitor() const noexcept { return monitor_; }
  /// The redundant pair's arbitration (its role, counters). O(1).
  [[nodiscard]] const RedundancyArbiter& redundancy() const noexcept { return arbiter_; }
  /// The peer's authenticated DpRedundancy frames (a pair only). O(1).
  [[nodiscard]] const security::AuthVerifier& peer_auth() const noexcept { return peer_auth_; }
  /// The verifier of the peer's state on the second path (the sensor bus). O(1).
  [[nodiscard]] const security::AuthVerifier& peer_sensor_auth() const noexcept {
    return peer_sensor_auth_;
  }
  /// The alerts: states, priorities, the change ring (dpfw's log follows it). O(1).
  [[nodiscard]] const AlertManager& alerts() const noexcept { return alerts_; }
  [[nodiscard]] const WindCheck& wind_check() const noexcept { return wind_check_; }
  [[nodiscard]] const AttitudeCheck& attitude_check() const noexcept { return attitude_check_; }
  [[nodiscard]] const estimation::Estimator& estimator() const noexcept { return estimator_; }
  [[nodiscard]] const allocation::ThrustAllocator& allocator() const noexcept { return allocator_; }
  [[nodiscard]] const DpNodeConfig& config() const noexcept { return cfg_; }
  /// After init() refused: the field or the part that refused (static string); nullptr after a
  /// successful init(). O(1).
  [[nodiscard]] const char* refused_part() const noexcept { return refused_part_; }
  [[nodiscard]] DpMode mode() const noexcept { return modes_.mode(); }
  /// After a restart (dpfw's persisted state, firmware/programs/resume_state.hpp): engage DP at
  /// `setpoint` (NED of the datum, rad) as soon as the estimate is valid and the mode logic
  /// allows, until `until_ns`; then alarm resumed_after_restart for setpoint_alarm_hold. The
  /// setpoint must pass the operator's checks (finite, within setpoint.max_distance_m of the
  /// estimate). Not resumed by `until_ns`, or refused: STANDBY and engage_refused. An operator
  /// mode request meanwhile cancels it. kNotInitialised before init(). O(1).
  [[nodiscard]] Status request_resume(const dp::Vector3& setpoint, TimeNs until_ns) noexcept;
  /// The datum a resumed setpoint is measured from (the persisted state's), set before
  /// request_resume(): the estimator's origin moves there (the held positions with it).
  /// kInvalidArgument beyond +-89 deg of latitude or when DP is engaged; kNotInitialised
  /// before init(). O(1).
  [[nodiscard]] Status set_datum(double lat_rad, double lon_rad) noexcept;
  /// After a restart: the thrusters whose mismatch was latched before it (bit k = thruster k)
  /// stay out of the allocation, stopped, until the operator's reset (thruster_mismatch). O(1).
  void restore_thruster_latches(std::uint32_t mask) noexcept;
  /// The latched thruster mismatches as a mask (bit k = thruster k), for the persisted state.
  /// O(thrusters).
  [[nodiscard]] std::uint32_t thruster_latches() const noexcept;
  /// Alarm raise count per bit (rising edges). O(1).
  [[nodiscard]] const EventCounter& alarm_raises(Alarm a) const noexcept {
    return alarm_raises_[static_cast<std::size_t>(a)];
  }

 private:
  // run_cycle() as typed stages, each a function of the previous one's output (issue 19):
  // snapshot (frames in, decode) -> estimate -> health -> operator and modes -> demand (control,
  // allocation) -> alerts (every alarm bit, in one place) -> commands (outputs, frames out).
  /// What the estimate stage produced.
  struct EstimateStage {
    bool valid{false};  ///< the estimator stepped and every output is finite
  };
  /// The bus states the health stage saw (the alerts read the same ones).
  struct BusStage {
    bool sensor_error_passive{false};
    bool control_error_passive{false};
  };
  /// The demand stage's verdicts and saturation (the status bits and the alerts read these).
  struct DemandStage {
    bool controller_ok{true};
    bool allocation_ok{true};
    bool saturated_surge{false};
    bool saturated_sway{false};
    bool saturated_yaw{false};
    bool allocation_short{false};  ///< allocation misses the demand by more than the ratio
    ConsequenceState consequence{ConsequenceState::kNotEvaluated};
  };
  void drain(hal::CanBus& bus, protocol::Bus which, EventCounter& counter) noexcept;
  [[nodiscard]] bool authenticate(hal::CanRxFrame& rx) noexcept;
  void take_snapshot(TimeNs now_ns) noexcept;
  void build_estimator_input(TimeNs now_ns) noexcept;
  void mark_late_fixes(TimeNs now_ns) noexcept;
  [[nodiscard]] bool feedback_fresh(std::size_t k, TimeNs now_ns) const noexcept;
  [[nodiscard]] dp::Vector3 measured_thrust() const noexcept;
  [[nodiscard]] EstimateStage estimate() noexcept;
  [[nodiscard]] BusStage assess_health(TimeNs now_ns, const EstimateStage& est) noexcept;
  void update_thrusters(TimeNs now_ns) noexcept;
  void handle_operator(TimeNs now_ns) noexcept;
  void update_modes(TimeNs now_ns) noexcept;
  /// A redundant pair: this cycle's role from the arbiter; a standby takes the active peer's
  /// datum, engage state and setpoint. O(1).
  void arbitrate(TimeNs now_ns, const EstimateStage& est) noexcept;
  void follow_peer(TimeNs now_ns) noexcept;
  /// The control bus is cut between this node and the peer (RedundancyArbiter::step): the peer
  /// talks on the sensor bus (the second path) but not on the control bus, and this node hears
  /// some drives but not all; without a live second path, drives this node heard fell silent
  /// with the peer while others are still heard. O(thrusters).
  [[nodiscard]] bool drives_cut_with_peer(TimeNs now_ns) const noexcept;
  /// A pair: a frame on an identifier only the active one sends. true: handled (the counter
  /// followed while this node is not commanding, or an impostor); false: not such a frame.
  [[nodiscard]] bool take_peer_output(const hal::CanRxFrame& rx) noexcept;
  /// A sensor bus frame on the peer's DpRedundancy identifier (or its authenticator): verified
  /// and decoded into Inputs::peer_via_sensor. true: the frame was the pair's (taken or counted).
  /// O(pending x dlc).
  [[nodiscard]] bool take_peer_state_via_sensor(const hal::CanRxFrame& rx) noexcept;
  void take_peer_command(const hal::CanFrame& frame, TimeNs received_ns) noexcept;
  [[nodiscard]] bool setpoint_acceptable(const OperatorCommand& cmd) const noexcept;
  [[nodiscard]] DemandStage demand(TimeNs now_ns) noexcept;
  [[nodiscard]] AlarmMask evaluate_alerts(TimeNs now_ns, const EstimateStage& est,
                                          const BusStage& buses, const DemandStage& dem) noexcept;
  void count_alarm_edges(AlarmMask alarms) noexcept;
  /// The alert stage: this cycle's alarm levels into the alert manager, then the operator's
  /// acknowledgements received this cycle. O(alert instances).
  void manage_alerts(AlarmMask alarms, TimeNs now_ns) noexcept;
  [[nodiscard]] bool send_control(Status encoded, const hal::CanFrame& f, TimeNs deadline,
                                  std::uint32_t& sent) noexcept;
  void send_alert_events(hal::CanFrame& f, TimeNs deadline, std::uint32_t& sent) noexcept;
  void make_outputs(const DemandStage& dem, AlarmMask alarms) noexcept;
  void write_telemetry(TimeNs now_ns, const EstimateStage& est) noexcept;
  void send_outputs(TimeNs now_ns) noexcept;
  /// The ISO request for the address claims, in the first cycle only. O(1).
  void send_claim_request(TimeNs deadline) noexcept;
  /// The external controller if one is set, else the built-in one. O(1).
  [[nodiscard]] control::Controller& active_controller() noexcept;

  DpNodeConfig cfg_{};
  hal::CanBus* sensor_bus_{nullptr};
  hal::CanBus* control_bus_{nullptr};
  control::Controller* external_{nullptr};
  bool initialised_{false};
  const char* refused_part_{nullptr};

  FrameDecoder decoder_{};
  FrameEncoder encoder_{};
  security::AuthVerifier operator_auth_{};
  security::AuthSigner dpfw_signer_{};
  TimeNs freshness_now_ns_{0};  ///< the freshness clock, read once per cycle (take_snapshot)
  /// Secured streams (protocol::secured_identifier numbering) rejected this cycle.
  std::uint32_t auth_rejected_units_{0U};
  std::array<AlarmDelay, protocol::kSecuredStreams> auth_rejected_delay_{};
  Inputs inputs_{};
  Outputs outputs_{};
  estimation::Estimator estimator_{};
  estimation::EstimatorInput est_in_{};
  estimation::EstimatorOutput est_out_{};
  control::ControlModel model_{};
  ControllerSet controllers_{};            ///< storage of the built-in controllers
  control::Controller* builtin_{nullptr};  ///< the one of cfg.controller_kind, set by init
  control::ControllerOutput ctrl_out_{};
  dp::Vector3 demand_filtered_{dp::Vector3::Zero()};
  dp::Vector3 tau_law_{dp::Vector3::Zero()};  ///< controller output before the filter
  allocation::ThrustAllocator allocator_{};
  allocation::AllocationOutput alloc_out_{};
  ModeLogic modes_{};
  SetpointReference reference_{};
  WindCheck wind_check_{};
  AttitudeCheck attitude_check_{};
  ThrusterMonitor monitor_{};
  /// What send_outputs() sent to each thruster last cycle: the drives follow it now, and the
  /// monitor compares their feedback with the response it expects to it.
  std::array<ThrusterCommand, dp::kMaxThrusters> sent_thruster_{};
  bool wind_received_{false};  ///< apparent wind within its timeout (before the checks)
  Health health_{};
  CycleStatsReport cycle_stats_{};
  /// Times of the last overruns seen in cycle_stats_ (ring, newest at overrun_next_ - 1).
  std::array<TimeNs, kMaxOverrunCount> overrun_ns_{};
  std::uint32_t overrun_seen_{0U};
  std::size_t overrun_next_{0U};
  std::size_t overrun_stored_{0U};
  [[nodiscard]] bool overruns_repeated(TimeNs now_ns) noexcept;

  dp::Vector3 setpoint_raw_{dp::Vector3::Zero()};
  dp::Vector3 last_refused_{dp::Vector3::Constant(1.0e300)};
  /// The echo of the operator command taken this cycle (DpCommandEcho).
  bool command_taken_{false};
  CommandEchoReport command_echo_{};
  TimeNs setpoint_refused_ns_{-1};
  TimeNs engage_refused_ns_{-1};
  bool resume_pending_{false};
  dp::Vector3 resume_setpoint_{dp::Vector3::Zero()};
  TimeNs resume_until_ns_{-1};
  TimeNs resumed_ns_{-1};
  void try_resume(TimeNs now_ns) noexcept;
  std::array<bool, dp::kMaxThrusters> available_{};
  std::array<bool, dp::kMaxThrusters> thruster_fault_{};
  std::array<bool, dp::kMaxThrusters> feedback_lost_{};
  /// Per thruster, this cycle: control bus up, E2E source valid, feedback within its timeout
  /// (the snapshot stage decides it once; the estimator's thrust and the health read it).
  std::array<bool, dp::kMaxThrusters> feedback_ok_{};
  /// The previous cycle's demand stage: the modes are decided before this cycle's control.
  bool controller_ok_{true};
  bool allocation_ok_{true};
  bool estimator_ok_{false};
  AlarmDelay saturation_delay_{};
  AlarmDelay standby_degraded_delay_{};
  AlarmDelay sensor_bus_down_delay_{};
  AlarmDelay control_bus_down_delay_{};
  AlarmDelay sensor_error_passive_delay_{};
  AlarmDelay control_error_passive_delay_{};
  AlarmDelay consequence_delay_{};
  std::array<AlarmDelay, kMaxPositionRefs> position_rejected_delay_{};
  std::array<AlarmDelay, kMaxHeadingSensors> heading_rejected_delay_{};
  std::array<AlarmDelay, kMaxHeadingSensors> heading_timeout_delay_{};
  AlarmMask previous_alarms_{0U};
  std::array<EventCounter, kAlarmCount> alarm_raises_{};
  std::array<std::uint32_t, kAlarmCount> alarm_units_{};
  AlertManager alerts_{};
  std::uint32_t alert_tx_cursor_{0U};    ///< last change sent as a DpAlertEvent
  std::size_t alert_repeat_cursor_{0U};  ///< round robin of the standing alerts
  VersionFields version_{};              ///< sent in DpVersion once per second
  std::uint32_t version_countdown_{0U};  ///< cycles to the next DpVersion (0: this one)
  std::uint64_t datum_moves_seen_{0U};   ///< the estimator's datum_moves at the last cycle
  bool claim_request_pending_{false};
  std::array<AlarmDelay, kMaxSensorUnitBits>
      address_conflict_delay_{};  ///< the ISO request for address claims not sent yet

  std::array<BusLoadReport, 2> bus_load_{};
  std::array<TimeNs, 2> bus_load_ns_{};
  std::array<BabblerCheck, 2> babbler_{};
  std::array<FrameLossCheck, 2> frame_loss_{};
  RedundancyArbiter arbiter_{};
  security::AuthVerifier peer_auth_{};  ///< the peer's DpRedundancy (a pair only)
  /// The peer's DpRedundancy on the sensor bus: its own freshness window (a copy is no replay).
  security::AuthVerifier peer_sensor_auth_{};
  /// This node sent the drives' commands in the previous cycle (always, for a single instance).
  bool commanding_{true};
  /// Consecutive cycles a standby found its own datum, engage state or setpoint other than the
  /// active peer's (it takes the peer's after kPeerMismatchCycles: a command both receive is
  /// taken by each in its own cycle, one peer frame apart).
  std::uint32_t peer_mismatch_cycles_{0U};
  TimeNs peer_command_ns_{-1};  ///< the peer's last verified thruster command (-1: none)
  /// A drive whose last frame came within this many periods of the peer's last fell silent
  /// with it (drives_cut_with_peer): the cut's frames stop in one cycle; 2 more for jitter.
  static constexpr TimeNs kSplitWindowPeriods = 2;
  bool drives_cut_{false};  ///< drives_cut_with_peer() of this cycle (arbitrate(), a pair only)
  /// The active peer's latest verified command per thruster, for this standby's allocator.
  struct PeerCommand {
    TimeNs received_ns{-1};  ///< -1: none
    double thrust_N{0.0};
    double angle_rad{0.0};
  };
  std::array<PeerCommand, dp::kMaxThrusters> peer_commands_{};
  FieldCounters peer_command_fields_{};  ///< the peer commands' unusable fields
  TimeNs control_rx_ns_{-1};             ///< the last cycle that received a control-bus frame
  TimeNs control_silent_ns_{0};          ///< nothing received this long: the control bus is down
  bool control_silent_{false};
  TimeNs takeover_alarm_for_ns_{-1};  ///< the takeover the controller_takeover alarm is for
  bool takeover_alarm_on_{false};     ///< it has held without a break since that takeover
  static constexpr std::uint32_t kPeerMismatchCycles = 3U;
  TimeNs last_cycle_ns_{-1};
  TimeNs stall_ns_{-1};          ///< the cycle after the last stall (-1: none)
  TimeNs startup_window_ns_{0};  ///< the longest loss timeout: the start-up alert window
  /// A gap of this many periods is a stall: more than the 0.5 s E2E timeout of the feedback.
  static constexpr TimeNs kStallGapPeriods = 5;

  DpNodeTelemetry telemetry_{};
  DpNodeCounters counters_{};
};

}  // namespace dp::app
