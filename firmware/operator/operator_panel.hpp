// OperatorPanel: the operator station's side of the control bus. Encodes OperatorCommand (mode
// request, setpoint) with E2E protection and the operator heartbeat (CiA 301, node 0x20), and
// decodes DpStatus, the estimate frames and the cycle statistics (each E2E-checked) for
// display. Used by dpctl, the SIL runner and the HIL tests. No heap; O(frames) per cycle.
//
// Command policy: nothing is sent before the first request(). Then every run_cycle() sends one
// OperatorCommand with the latest setpoint; a mode request is sent in mode_repeat consecutive
// commands (tolerates a lost frame) and then kNoChange, so a DP request is never replayed after
// the controller has dropped to STANDBY by itself.
#pragma once

#include <cstdint>

#include "firmware/app/alert_manager.hpp"
#include "firmware/app/inputs.hpp"
#include "firmware/app/outputs.hpp"
#include "firmware/protocol/e2e.hpp"
#include "firmware/security/frame_auth.hpp"
#include "firmware/version/version_fields.hpp"
#include "hal/base/event_counter.hpp"
#include "hal/base/status.hpp"
#include "hal/base/time.hpp"
#include "hal/can/can_bus.hpp"
#include "hal/time/clock.hpp"

namespace dp::op {

using app::DpMode;
using app::ModeRequest;

struct OperatorPanelConfig {
  TimeNs heartbeat_period_ns{1 * kNsPerS};  ///< CiA 301 heartbeat of node 0x20
  TimeNs command_deadline_ns{100 * kNsPerMs};
  std::uint8_t mode_repeat{3U};        ///< commands carrying a new mode request, >= 1
  TimeNs e2e_timeout_ns{1 * kNsPerS};  ///< DpStatus & co. considered lost after this
  TimeNs dpfw_heartbeat_timeout_ns{3 * kNsPerS};
  std::size_t max_frames_per_cycle{256U};
  /// false: a monitor (dpctl status, alerts): it reads the bus and sends no heartbeat, so that
  /// watching the bus never hides a dead panel from dpfw (operator_heartbeat_lost). A request
  /// made on a monitor is still sent (one command is not a panel's presence).
  bool send_heartbeat{true};
  /// The panel's key (issue 16): every OperatorCommand and AlertAcknowledge is followed by its
  /// authenticator. All zero: a viewer, which reads the bus and sends no command (a request is
  /// counted in commands_unsigned and not sent).
  security::AuthKey operator_key{};
  /// The freshness clock, shared with dpfw (CLOCK_REALTIME in dpctl); nullptr: run_cycle's now
  /// (lock-step simulation).
  const hal::Clock* freshness_clock{nullptr};
};

struct DpStatusView {
  bool status_valid{false};  ///< a DpStatus accepted and its source still valid
  TimeNs status_received_ns{-1};
  app::DpStatus status{};
  bool estimate_valid{false};
  TimeNs estimate_received_ns{-1};
  app::EstimateReport estimate{};
  bool cycle_valid{false};
  app::CycleStatsReport cycle{};
  /// The setpoint dpfw holds (DpSetpoint, every cycle; issue 16's echo).
  bool setpoint_valid{false};
  TimeNs setpoint_received_ns{-1};
  app::SetpointReport setpoint{};
  /// Per thruster: dpfw's last command and the drive's last feedback as seen on the bus (each
  /// E2E-checked; a command is shown as sent, the panel cannot verify its authenticator).
  std::array<bool, dp::kMaxThrusters> thruster_command_seen{};
  std::array<app::ThrusterCommand, dp::kMaxThrusters> thruster_command{};
  std::array<bool, dp::kMaxThrusters> thruster_feedback_seen{};
  std::array<app::ThrusterFeedback, dp::kMaxThrusters> thruster_feedback{};
  /// The last DpCommandEcho (sent in each cycle in which dpfw took an operator command).
  bool echo_known{false};
  TimeNs echo_received_ns{-1};
  app::CommandEchoReport echo{};
  /// dpfw's version from DpVersion (once per second): valid while its source is (3 s timeout).
  bool version_valid{false};
  VersionFields version{};
  /// The observer's bias from DpEnvironment (once per second; 3 s timeout, as DpVersion).
  bool environment_valid{false};
  TimeNs environment_received_ns{-1};
  app::EnvironmentReport environment{};
  /// The datum every north/east above is measured from (DpDatum, 1 Hz; 3 s timeout).
  bool datum_valid{false};
  TimeNs datum_received_ns{-1};
  app::DatumReport datum{};
  bool dpfw_alive{false};
  std::uint8_t dpfw_node_state{0U};
  TimeNs dpfw_heartbeat_ns{-1};
};

/// The panel's copy of one alert, from DpAlertEvent frames (changes and repetitions).
struct AlertView {
  bool known{false};        ///< a frame about this alert arrived
  app::AlertChange last{};  ///< its latest state (sequence not on the bus: 0)
  bool repeated{false};     ///< the latest frame was a repetition (Repeat 1), not a change
  TimeNs received_ns{-1};
};

struct OperatorPanelCounters {
  EventCounter frames;  ///< every frame received
  EventCounter commands_sent;
  EventCounter heartbeats_sent;
  EventCounter send_failures;
  EventCounter e2e_rejected;  ///< status/estimate/cycle frames refused by their E2E receiver
  EventCounter wrong_length;
  EventCounter ignored;            ///< frames the panel does not display
  EventCounter alert_events;       ///< DpAlertEvent frames taken (changes and repetitions)
  EventCounter alert_unknown;      ///< DpAlertEvent naming no alert of the table (newer dpfw?)
  EventCounter acks_sent;          ///< AlertAcknowledge frames sent
  EventCounter commands_unsigned;  ///< commands and acks not sent: no key (a viewer)
};

class OperatorPanel {
 public:
  /// Default config. O(1).
  [[nodiscard]] Status init(hal::CanBus& control_bus) noexcept;
  /// kInvalidArgument for a zero period/timeout or mode_repeat 0. O(1).
  [[nodiscard]] Status init(hal::CanBus& control_bus, const OperatorPanelConfig& config) noexcept;

  /// The next command: mode request and setpoint (NED of the DP datum, heading clockwise from
  /// north in rad). O(1).
  void request(ModeRequest mode, double north_m, double east_m, double heading_rad) noexcept;
  /// Requests ResetThrusters (mode_repeat commands) with the setpoint of the last request. A
  /// panel that has made no request sends only those commands and then nothing: it has no
  /// setpoint, and a made-up one would move the ship. O(1).
  void request_reset_thrusters() noexcept;

  /// Sends one AlertAcknowledge at the next run_cycle: the alert (alarm bit, unit; unit 0xFF
  /// every unit of it), or with `all` every unacknowledged alert. A later call before that
  /// cycle replaces it. Sends no OperatorCommand and no setpoint. O(1).
  void request_acknowledge(std::uint8_t alarm_bit, std::uint8_t unit, bool all) noexcept;

  /// Sends the command (if any request was made) and the heartbeat when due, reads every
  /// pending frame, flushes. kNotInitialised before init(). O(frames).
  [[nodiscard]] Status run_cycle(TimeNs now_ns) noexcept;

  [[nodiscard]] const DpStatusView& status() const noexcept { return view_; }
  /// The alerts seen on the bus, by alert_index(). O(1).
  [[nodiscard]] const std::array<AlertView, app::kAlertInstances>& alerts() const noexcept {
    return alerts_;
  }
  [[nodiscard]] const OperatorPanelCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const protocol::E2eReceiver& status_e2e() const noexcept { return status_rx_; }
  /// True if the panel holds a key and may command. O(1).
  [[nodiscard]] bool can_command() const noexcept { return signing_; }
  /// True if `freshness` (DpCommandEcho.Freshness) is that of one of the last 16 commands this
  /// panel sent: the echo is about our command. O(16).
  [[nodiscard]] bool sent_command(std::uint32_t freshness) const noexcept;
  /// When the last OperatorCommand went out (-1: none yet). O(1).
  [[nodiscard]] TimeNs last_command_ns() const noexcept { return last_command_ns_; }

 private:
  void receive(TimeNs now_ns) noexcept;
  void send(TimeNs now_ns) noexcept;
  /// Sends a secured frame and its authenticator; false (counted) if either is refused.
  [[nodiscard]] bool send_signed(const hal::CanFrame& f, TimeNs now_ns) noexcept;
  [[nodiscard]] bool accept(protocol::E2eReceiver& rx, const hal::CanRxFrame& f) noexcept;

  hal::CanBus* bus_{nullptr};
  OperatorPanelConfig cfg_{};
  bool initialised_{false};
  bool have_request_{false};
  bool one_shot_{false};  ///< commands stop when the mode request is out (no setpoint of ours)
  ModeRequest mode_{ModeRequest::kNoChange};
  std::uint8_t mode_left_{0U};
  double north_m_{0.0};
  double east_m_{0.0};
  double heading_rad_{0.0};
  TimeNs next_heartbeat_ns_{0};
  protocol::E2eSender command_tx_{static_cast<std::uint16_t>(protocol::kIdOperatorCommand)};
  protocol::E2eReceiver status_rx_{};
  protocol::E2eReceiver position_rx_{};
  protocol::E2eReceiver motion_rx_{};
  protocol::E2eReceiver cycle_rx_{};
  protocol::E2eReceiver alert_rx_{};
  protocol::E2eReceiver version_rx_{};
  protocol::E2eReceiver environment_rx_{};
  protocol::E2eReceiver datum_rx_{};
  protocol::E2eReceiver setpoint_rx_{};
  protocol::E2eReceiver echo_rx_{};
  std::array<protocol::E2eReceiver, dp::kMaxThrusters> thr_cmd_rx_{};
  std::array<protocol::E2eReceiver, dp::kMaxThrusters> thr_fb_rx_{};
  void take_thruster(const protocol::MessageSpec& m, const hal::CanRxFrame& f) noexcept;
  std::array<std::uint32_t, 16> sent_freshness_{};
  std::size_t sent_count_{0U};
  TimeNs last_command_ns_{-1};
  protocol::E2eSender ack_tx_{static_cast<std::uint16_t>(protocol::kIdAlertAcknowledge)};
  security::AuthSigner signer_{};
  bool signing_{false};
  bool ack_pending_{false};
  app::AlertAcknowledgement ack_{};
  std::array<AlertView, app::kAlertInstances> alerts_{};
  void take_alert_event(const protocol::MessageSpec& m, const hal::CanRxFrame& f) noexcept;
  DpStatusView view_{};
  OperatorPanelCounters counters_{};
};

/// Encodes an OperatorCommand frame with E2E (shared by the panel and tests). O(signals).
[[nodiscard]] Status encode_operator_command(protocol::E2eSender& sender, ModeRequest mode,
                                             double north_m, double east_m, double heading_rad,
                                             hal::CanFrame& out) noexcept;

/// Encodes an AlertAcknowledge frame with E2E (shared by the panel and tests). O(signals).
[[nodiscard]] Status encode_alert_acknowledge(protocol::E2eSender& sender,
                                              const app::AlertAcknowledgement& ack,
                                              hal::CanFrame& out) noexcept;

}  // namespace dp::op
